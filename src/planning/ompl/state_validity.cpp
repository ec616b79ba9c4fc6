#include "multiarm/planning/ompl/state_validity.hpp"

#include <ompl/base/SpaceInformation.h>

#include <algorithm>
#include <cmath>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::ompl {

namespace {

const CompositeSpace* requireComposite(const ::ompl::base::SpaceInformationPtr& si, const scene::Scene& scene,
                                       const char* who) {
  const auto* space = si ? dynamic_cast<const CompositeSpace*>(si->getStateSpace().get()) : nullptr;
  if (space == nullptr) throw Error(std::string(who) + ": the state space is not a multiarm CompositeSpace");
  if (space->dof() != scene.totalDof() || space->armCount() != scene.robotCount()) {
    throw Error(std::string(who) + ": the composite space has " + std::to_string(space->dof()) + " joints, scene '" +
                scene.name() + "' has " + std::to_string(scene.totalDof()));
  }
  return space;
}

}  // namespace

CompositeValidityChecker::CompositeValidityChecker(const ::ompl::base::SpaceInformationPtr& si,
                                                   const collision::CollisionWorld& world,
                                                   const ValidityOptions& options)
    : ::ompl::base::StateValidityChecker(si),
      space_(requireComposite(si, world.scene(), "CompositeValidityChecker")),
      safety_distance_(options.safety_distance.value_or(world.scene().safetyDistance())),
      scene_safety_(!options.safety_distance || *options.safety_distance == world.scene().safetyDistance()),
      world_(world) {
  if (!(safety_distance_ >= 0.0) || !std::isfinite(safety_distance_)) {
    throw Error("validity checker: safety_distance must be >= 0 and finite, got " + formatValue(safety_distance_));
  }
  specs_.clearanceComputationType = ::ompl::base::StateValidityCheckerSpecs::EXACT;
}

collision::CollisionResult CompositeValidityChecker::collide(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  std::lock_guard<std::mutex> lock(mutex_);
  collision::CollisionRequest request;
  request.enforce_safety_distance = scene_safety_;
  collision::CollisionResult result = world_.collide(q, request);
  if (result.in_collision || scene_safety_ || safety_distance_ <= 0.0 || world_.scene().robotCount() < 2) {
    return result;
  }
  // A safety distance other than the scene's: measure robot–robot distances up to it.
  collision::DistanceRequest dr;
  dr.self = false;
  dr.obstacles = false;
  dr.cap = safety_distance_;
  const collision::DistanceResult d = world_.distance(q, dr);
  if (d.robot_robot.distance < safety_distance_) {
    result.safety_violation = true;
    result.first_a = d.robot_robot.a;
    result.first_b = d.robot_robot.b;
  }
  result.narrow_phase_checks += d.narrow_phase_checks;
  return result;
}

bool CompositeValidityChecker::isValid(const Eigen::Ref<const Eigen::VectorXd>& q) const { return collide(q).valid(); }

bool CompositeValidityChecker::isValid(const ::ompl::base::State* state) const {
  checks_.fetch_add(1, std::memory_order_relaxed);
  if (!si_->satisfiesBounds(state)) return false;
  return isValid(space_->view(state));
}

double CompositeValidityChecker::clearance(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const collision::DistanceResult d = world_.distance(q);
  return std::min({d.robot_robot.distance - safety_distance_, d.self.distance, d.obstacle.distance});
}

double CompositeValidityChecker::clearance(const ::ompl::base::State* state) const {
  return clearance(space_->view(state));
}

}  // namespace multiarm::planning::ompl
