#include "multiarm/planning/ompl/composite_space.hpp"

#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::ompl {

namespace {

/// Seed of the default projection's own generator (any fixed value: the projection is the same in
/// every process and every thread).
constexpr std::uint32_t kProjectionSeed = 20261223;

/// A linear projection of the joint box whose bounds and cell sizes come from the box's exact image
/// (a twentieth of each projected extent, OMPL's PROJECTION_DIMENSION_SPLITS): OMPL's own linear
/// projections infer them in setup() by sampling states, from a sampler whose generator is seeded by
/// the process-wide seed generator.
class BoxProjection : public ::ompl::base::ProjectionEvaluator {
 public:
  BoxProjection(const ::ompl::base::StateSpace* space, Eigen::MatrixXd matrix, Eigen::VectorXd lower,
                Eigen::VectorXd upper)
      : ::ompl::base::ProjectionEvaluator(space),
        matrix_(std::move(matrix)),
        lower_(std::move(lower)),
        upper_(std::move(upper)) {}

  unsigned int getDimension() const override { return static_cast<unsigned int>(matrix_.rows()); }

  void defaultCellSizes() override {
    const unsigned int dim = getDimension();
    bounds_.resize(dim);
    cellSizes_.assign(dim, 1.0);
    for (unsigned int i = 0; i < dim; ++i) {
      const Eigen::ArrayXd a = matrix_.row(i).transpose().array() * lower_.array();
      const Eigen::ArrayXd b = matrix_.row(i).transpose().array() * upper_.array();
      bounds_.low[i] = a.min(b).sum();
      bounds_.high[i] = a.max(b).sum();
      const double size = (bounds_.high[i] - bounds_.low[i]) / 20.0;
      if (size > std::numeric_limits<double>::epsilon()) cellSizes_[i] = size;
    }
  }

  void project(const ::ompl::base::State* state, Eigen::Ref<Eigen::VectorXd> projection) const override {
    const double* q = state->as<::ompl::base::RealVectorStateSpace::StateType>()->values;
    projection = matrix_ * Eigen::Map<const Eigen::VectorXd>(q, matrix_.cols());
  }

 private:
  Eigen::MatrixXd matrix_;
  Eigen::VectorXd lower_, upper_;
};

std::vector<ArmBlock> validated(std::vector<ArmBlock> arms) {
  if (arms.empty()) throw Error("composite space: no robot (the scene must name at least one)");
  std::set<std::string> names;
  int offset = 0;
  for (std::size_t i = 0; i < arms.size(); ++i) {
    ArmBlock& a = arms[i];
    const std::string where = "composite space: robot '" + a.name + "'";
    if (a.name.empty()) throw Error("composite space: robots[" + std::to_string(i) + "] has an empty name");
    if (!names.insert(a.name).second) throw Error(where + " appears twice");
    if (a.joint_names.empty()) throw Error(where + " has no actuated joint");
    if (a.lower.size() != a.dof() || a.upper.size() != a.dof()) {
      throw Error(where + ": " + std::to_string(a.dof()) + " joints but " + std::to_string(a.lower.size()) +
                  " lower and " + std::to_string(a.upper.size()) + " upper limits");
    }
    for (int j = 0; j < a.dof(); ++j) {
      const double lo = a.lower[j], hi = a.upper[j];
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) {
        throw Error(where + ": joint '" + a.joint_names[static_cast<std::size_t>(j)] +
                    "' needs finite limits with lower <= upper to bound the planning space, got [" + formatValue(lo) +
                    ", " + formatValue(hi) + "]");
      }
    }
    a.offset = offset;
    offset += a.dof();
  }
  return arms;
}

std::vector<ArmBlock> blocksOf(const scene::Scene& scene) {
  std::vector<ArmBlock> arms;
  for (const scene::Robot& r : scene.robots()) {
    ArmBlock b;
    b.name = r.name;
    b.joint_names = r.jointNames();
    b.lower = r.lower;
    b.upper = r.upper;
    arms.push_back(std::move(b));
  }
  return arms;
}

}  // namespace

CompositeSpace::CompositeSpace(const scene::Scene& scene) : CompositeSpace(blocksOf(scene)) {}

void CompositeSpace::registerProjections() {
  const unsigned int n = getDimension();
  if (n == 0) return;
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
  if (n > 2) {
    const unsigned int to = std::max(2u, static_cast<unsigned int>(std::ceil(std::log(static_cast<double>(n)))));
    ::ompl::RNG rng(kProjectionSeed);  // a local seed: nothing is drawn from OMPL's seed generator
    m.resize(to, n);
    for (unsigned int i = 0; i < to; ++i)
      for (unsigned int j = 0; j < n; ++j) m(i, j) = rng.gaussian01();
    for (unsigned int i = 0; i < to; ++i) {  // orthonormal rows (Gram–Schmidt), as ProjectionMatrix::ComputeRandom
      for (unsigned int k = 0; k < i; ++k) m.row(i) -= m.row(i).dot(m.row(k)) * m.row(k);
      m.row(i).normalize();
    }
  }
  registerDefaultProjection(std::make_shared<BoxProjection>(this, std::move(m), lower_, upper_));
}

std::shared_ptr<CompositeSpace> CompositeSpace::fromScene(const scene::Scene& scene) {
  return std::make_shared<CompositeSpace>(scene);
}

CompositeSpace::CompositeSpace(std::vector<ArmBlock> arms) : arms_(validated(std::move(arms))) {
  for (const ArmBlock& a : arms_) dof_ += a.dof();
  lower_.resize(dof_);
  upper_.resize(dof_);
  std::string name = "Composite";
  for (const ArmBlock& a : arms_) {
    name += "_" + a.name;
    for (int j = 0; j < a.dof(); ++j) {
      lower_[a.offset + j] = a.lower[j];
      upper_[a.offset + j] = a.upper[j];
      addDimension(a.name + "/" + a.joint_names[static_cast<std::size_t>(j)], a.lower[j], a.upper[j]);
    }
  }
  setName(name);
}

int CompositeSpace::armIndex(const std::string& name) const {
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    if (arms_[i].name == name) return static_cast<int>(i);
  }
  std::string known;
  for (const ArmBlock& a : arms_) known += (known.empty() ? "" : ", ") + a.name;
  throw Error("robot '" + name + "' is not in the scene (robots: " + known + ")");
}

void CompositeSpace::checkSize(Eigen::Index size, const char* what) const {
  if (size != dof_) {
    throw Error(std::string(what) + ": composite joint vector has " + std::to_string(size) + " entries, expected " +
                std::to_string(dof_));
  }
}

Eigen::Ref<const Eigen::VectorXd> CompositeSpace::armSegment(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                             int arm) const {
  checkSize(q.size(), "armSegment");
  const ArmBlock& b = arms_.at(static_cast<std::size_t>(arm));
  return q.segment(b.offset, b.dof());
}

void CompositeSpace::fromVector(const Eigen::Ref<const Eigen::VectorXd>& q, ::ompl::base::State* state) const {
  checkSize(q.size(), "fromVector");
  view(state) = q;
}

Eigen::VectorXd CompositeSpace::compose(const std::vector<Eigen::VectorXd>& per_arm) const {
  if (per_arm.size() != arms_.size()) {
    throw Error("compose: " + std::to_string(per_arm.size()) + " joint vectors for " + std::to_string(arms_.size()) +
                " robots");
  }
  Eigen::VectorXd q(dof_);
  for (std::size_t i = 0; i < arms_.size(); ++i) {
    const ArmBlock& b = arms_[i];
    if (per_arm[i].size() != b.dof()) {
      throw Error("compose: robot '" + b.name + "' has " + std::to_string(b.dof()) + " joints, got a vector of " +
                  std::to_string(per_arm[i].size()));
    }
    q.segment(b.offset, b.dof()) = per_arm[i];
  }
  return q;
}

std::vector<Eigen::VectorXd> CompositeSpace::split(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  checkSize(q.size(), "split");
  std::vector<Eigen::VectorXd> out;
  out.reserve(arms_.size());
  for (const ArmBlock& b : arms_) out.emplace_back(q.segment(b.offset, b.dof()));
  return out;
}

bool CompositeSpace::withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  checkSize(q.size(), "withinLimits");
  return (q.array() >= lower_.array()).all() && (q.array() <= upper_.array()).all();
}

}  // namespace multiarm::planning::ompl
