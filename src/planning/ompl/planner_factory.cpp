#include "multiarm/planning/ompl/planner_factory.hpp"

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/state_conversion.hpp"

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/est/ProjEST.h>
#include <ompl/geometric/planners/fmt/BFMT.h>
#include <ompl/geometric/planners/fmt/FMT.h>
#include <ompl/geometric/planners/informedtrees/ABITstar.h>
#include <ompl/geometric/planners/informedtrees/AITstar.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/pdst/PDST.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/LBTRRT.h>
#include <ompl/geometric/planners/rrt/LazyRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/rrt/SORRTstar.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <cmath>
#include <functional>
#include <map>

namespace multiarm::planning::ompl {
namespace {

namespace og = ::ompl::geometric;
namespace ob = ::ompl::base;

using Factory = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

struct Entry {
  Factory make;
  bool needs_projection;
};

template <typename P>
Entry entry(bool needs_projection = false) {
  return {[](const ob::SpaceInformationPtr& si) { return std::make_shared<P>(si); }, needs_projection};
}

const std::map<std::string, Entry>& registry() {
  static const std::map<std::string, Entry> table = {
      {"RRTConnect", entry<og::RRTConnect>()},
      {"RRT", entry<og::RRT>()},
      {"RRTstar", entry<og::RRTstar>()},
      {"InformedRRTstar", entry<og::InformedRRTstar>()},
      {"SORRTstar", entry<og::SORRTstar>()},
      {"RRTsharp", entry<og::RRTsharp>()},
      {"LazyRRT", entry<og::LazyRRT>()},
      {"TRRT", entry<og::TRRT>()},
      {"BiTRRT", entry<og::BiTRRT>()},
      {"LBTRRT", entry<og::LBTRRT>()},
      {"PRM", entry<og::PRM>()},
      {"PRMstar", entry<og::PRMstar>()},
      {"LazyPRM", entry<og::LazyPRM>()},
      {"LazyPRMstar", entry<og::LazyPRMstar>()},
      {"BITstar", entry<og::BITstar>()},
      {"ABITstar", entry<og::ABITstar>()},
      {"AITstar", entry<og::AITstar>()},
      {"FMT", entry<og::FMT>()},
      {"BFMT", entry<og::BFMT>()},
      {"EST", entry<og::EST>()},
      {"BiEST", entry<og::BiEST>()},
      {"ProjEST", entry<og::ProjEST>(true)},
      {"SBL", entry<og::SBL>(true)},
      {"KPIECE1", entry<og::KPIECE1>(true)},
      {"BKPIECE1", entry<og::BKPIECE1>(true)},
      {"LBKPIECE1", entry<og::LBKPIECE1>(true)},
      {"PDST", entry<og::PDST>(true)},
      {"STRIDE", entry<og::STRIDE>(true)},
  };
  return table;
}

/// Random linear projection of a state's real coordinates (OMPL's choice for real vector spaces).
class RealCoordinatesProjection : public ob::ProjectionEvaluator {
 public:
  explicit RealCoordinatesProjection(const ob::StateSpace* space)
      : ob::ProjectionEvaluator(space), space_(space), dim_(space->getDimension()) {
    const unsigned int to =
        std::max(2u, static_cast<unsigned int>(std::ceil(std::log(static_cast<double>(std::max(dim_, 1u))))));
    projection_.mat = ob::ProjectionMatrix::ComputeRandom(dim_, to);
  }

  unsigned int getDimension() const override { return static_cast<unsigned int>(projection_.mat.rows()); }

  void defaultCellSizes() override {
    // A twentieth of the projected extent, as OMPL's real vector projections do.
    cellSizes_.assign(getDimension(), space_->getMaximumExtent() / 20.0);
  }

  void project(const ob::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const Eigen::VectorXd q = stateVector(*space_, state);
    projection_.project(q.data(), projection);
  }

 private:
  const ob::StateSpace* space_;
  unsigned int dim_;
  ob::ProjectionMatrix projection_;
};

std::recursive_mutex& seedMutex() {
  static std::recursive_mutex m;
  return m;
}

}  // namespace

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& kv : registry()) v.push_back(kv.first);
    return v;
  }();
  return names;
}

void ensureDefaultProjection(const ob::SpaceInformationPtr& si) {
  const ob::StateSpacePtr& space = si->getStateSpace();
  if (!space->hasDefaultProjection()) {
    space->registerDefaultProjection(std::make_shared<RealCoordinatesProjection>(space.get()));
  }
}

void checkPlannerName(const std::string& name, const std::string& what) {
  if (registry().count(name)) return;
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw Error(what + ": unknown OMPL planner '" + name + "' (known: " + known + ")");
}

ob::PlannerPtr makePlanner(const ob::SpaceInformationPtr& si, const std::string& name) {
  if (!si) throw Error("makePlanner: planner '" + name + "': the space information is null");
  checkPlannerName(name);
  const auto it = registry().find(name);
  if (it->second.needs_projection) ensureDefaultProjection(si);
  return it->second.make(si);
}

OmplSeedScope::OmplSeedScope(std::uint32_t seed) : lock_(seedMutex()) {
  // OMPL reports re-seeding after RNGs exist as an error; here re-seeding is the point.
  const ::ompl::msg::LogLevel level = ::ompl::msg::getLogLevel();
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  ::ompl::RNG::setSeed(seed == 0 ? 1u : seed);
  ::ompl::msg::setLogLevel(level);
}

}  // namespace multiarm::planning::ompl
