#include "multiarm/planning/ompl_planners/path_modification_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

#include <algorithm>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/state_conversion.hpp"

namespace multiarm::planning::ompl_planners {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

/// Two composite vectors equal to round-off.
bool same(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a - b).cwiseAbs().maxCoeff() <= 1e-9;
}

}  // namespace

PathModificationPlanner::PathModificationPlanner(const ob::SpaceInformationPtr& si,
                                                 std::optional<repair::SynchronousPath> fixed,
                                                 repair::PathModificationOptions options, std::string inner_planner)
    : ob::Planner(si, "PathModification"), fixed_(std::move(fixed)), options_(options) {
  setInnerPlanner(inner_planner);
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  params().declareParam<std::string>(
      "planner", [this](const std::string& n) { setInnerPlanner(n); }, [this]() { return inner_planner_; });
  params().declareParam<int>(
      "path_samples", [this](int v) { options_.path_samples = v; }, [this]() { return options_.path_samples; });
  params().declareParam<int>(
      "max_widenings", [this](int v) { options_.max_widenings = v; }, [this]() { return options_.max_widenings; });
  params().declareParam<int>(
      "widen_step", [this](int v) { options_.widen_step = v; }, [this]() { return options_.widen_step; });
  params().declareParam<double>(
      "attempt_time", [this](double v) { options_.attempt_time_s = v; }, [this]() { return options_.attempt_time_s; });
  params().declareParam<bool>(
      "simplify", [this](bool v) { options_.simplify = v; }, [this]() { return options_.simplify; });
  params().declareParam<unsigned int>(
      "seed", [this](unsigned int v) { seed_ = v; }, [this]() { return static_cast<unsigned int>(seed_); });
}

void PathModificationPlanner::setInnerPlanner(const std::string& name) {
  const auto& names = ompl::plannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) (void)ompl::makePlanner(si_, name);  // throws
  inner_planner_ = name;
}

void PathModificationPlanner::setup() { ob::Planner::setup(); }

void PathModificationPlanner::clear() {
  ob::Planner::clear();
  last_ = repair::PathModificationResult();
  solution_.reset();
}

ob::PlannerStatus PathModificationPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ob::State* start_state = pis_.nextStart();
  if (!start_state) return ob::PlannerStatus::INVALID_START;
  const ob::GoalPtr& goal = pdef_->getGoal();
  Eigen::VectorXd goal_q;
  if (auto gs = std::dynamic_pointer_cast<ob::GoalState>(goal)) {
    goal_q = ompl::stateVector(*si_->getStateSpace(), gs->getState());
  } else if (auto region = std::dynamic_pointer_cast<ob::GoalSampleableRegion>(goal)) {
    const ob::State* g = pis_.nextGoal(ptc);
    if (!g) return ob::PlannerStatus::INVALID_GOAL;
    goal_q = ompl::stateVector(*si_->getStateSpace(), g);
  } else {
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const Eigen::VectorXd start_q = ompl::stateVector(*si_->getStateSpace(), start_state);

  std::optional<ompl::OmplSeedScope> seed;
  if (seed_ != 0) seed.emplace(seed_);

  repair::SynchronousPath path;
  if (fixed_ && same(fixed_->states.front(), start_q) && same(fixed_->states.back(), goal_q)) {
    path = *fixed_;
  } else {
    const int n = std::max(2, options_.straight_line_samples);
    for (int k = 0; k < n; ++k) {
      const double s = static_cast<double>(k) / (n - 1);
      path.times.push_back(s);
      path.states.push_back((1.0 - s) * start_q + s * goal_q);
    }
  }
  last_ = repair::modifyPath(si_, path, inner_planner_, ptc, options_);
  if (!last_.solved) return ptc() ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;

  auto solution = std::make_shared<og::PathGeometric>(si_);
  ob::State* s = si_->allocState();
  for (const Eigen::VectorXd& q : last_.waypoints) {
    ompl::setStateVector(*si_->getStateSpace(), s, q);
    solution->append(s);
  }
  si_->freeState(s);
  solution_ = solution;
  pdef_->addSolutionPath(solution, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void PathModificationPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!solution_) return;
  // PlannerData keeps the state pointers: they are the solution's, owned by this planner.
  const std::size_t n = solution_->getStateCount();
  for (std::size_t i = 0; i < n; ++i) {
    const ob::State* s = solution_->getState(i);
    unsigned int index = 0;
    if (i == 0) {
      index = data.addStartVertex(ob::PlannerDataVertex(s));
    } else if (i + 1 == n) {
      index = data.addGoalVertex(ob::PlannerDataVertex(s));
    } else {
      index = data.addVertex(ob::PlannerDataVertex(s));
    }
    if (i > 0) data.addEdge(index - 1, index);
  }
}

}  // namespace multiarm::planning::ompl_planners
