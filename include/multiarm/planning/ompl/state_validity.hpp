#pragma once
/// @file
/// OMPL state validity checker of the composite space, backed by the FCL collision world:
/// a state is valid when it is within the joint limits, no non-allowed pair of bodies touches,
/// and links of different robots keep the safety distance. clearance() gives OMPL's
/// optimization objectives (e.g. ompl::base::MaximizeMinClearanceObjective) the margin to
/// the nearest of those limits (thesis eq. 4.3 minus the safety distance for robot pairs).

#include <ompl/base/StateValidityChecker.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"

namespace multiarm::planning::ompl {

/// What a state must satisfy.
struct ValidityOptions {
  /// Distance links of different robots must keep [m]; unset: the scene's safety_distance.
  std::optional<double> safety_distance;
};

/// Validity and clearance of composite states. Owns a copy of the collision world; calls
/// from several threads are serialized (OMPL requires checkers to be thread-safe).
/// The scene of the world must outlive the checker.
class CompositeValidityChecker : public ::ompl::base::StateValidityChecker {
 public:
  /// @p si's state space must be a CompositeSpace of @p world's scene.
  /// @throws multiarm::Error when it is not, or on a negative or non-finite safety distance.
  CompositeValidityChecker(const ::ompl::base::SpaceInformationPtr& si, const collision::CollisionWorld& world,
                           const ValidityOptions& options = {});

  /// Within the bounds, collision free, robots at least the safety distance apart.
  bool isValid(const ::ompl::base::State* state) const override;
  /// min(robot–robot distance − safety distance, same-robot distance, robot–obstacle distance) [m];
  /// <= 0 for an invalid state (0 at contact: FCL reports no penetration depth).
  double clearance(const ::ompl::base::State* state) const override;

  /// The same two queries on a composite joint vector (no bounds check in isValid(q)).
  bool isValid(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  double clearance(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// The full collision answer for q (first offending pair), with this checker's safety distance.
  collision::CollisionResult collide(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  double safetyDistance() const { return safety_distance_; }
  /// Number of isValid() calls so far.
  std::uint64_t checkCount() const { return checks_.load(std::memory_order_relaxed); }

 private:
  const CompositeSpace* space_;
  double safety_distance_;
  bool scene_safety_;  ///< the safety distance is the scene's: the world enforces it in one query
  mutable collision::CollisionWorld world_;
  mutable std::mutex mutex_;
  mutable std::atomic<std::uint64_t> checks_{0};
};

}  // namespace multiarm::planning::ompl
