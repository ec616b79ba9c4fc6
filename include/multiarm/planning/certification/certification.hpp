#pragma once
/// @file
/// Continuous-time certification of a set of time-parameterized robot trajectories: the
/// check every strategy runs before it calls a plan solved.
///
/// Collision: at time t the world is posed at q(t) and the clearance c(t) is measured (the
/// robot–robot distance minus Scene::safetyDistance(), and the robot–obstacle and self
/// distances). No point of robot r moves faster than the motion bound (motion_bound.hpp,
/// robotDisplacementBound) of its joint speeds, so two bodies of different robots close by at
/// most the sum of both robots' point speeds. Two speed bounds are used, on the knot grid of
/// all robots' segments: (a) the motion bound C_r of the peak joint speeds max |q̇_rj| of the
/// segments the step spans (upper bounds, see Limits), and (b) because velocities are
/// continuous, A_r + B_r (τ - t), with A_r the motion bound of |q̇_r(t)| and B_r that of the
/// segments' peak accelerations max |q̈_rj|. A margin m then lasts for any h with min(C h, A h + B h²/2)
/// <= m (summed over the two robots of a pair); the certifier steps by the largest such h
/// (clamped to [min_time_step_s, max_time_step_s]; a step clamped up from a smaller value is a
/// violation), which proves the motion free in continuous time, not only at samples. Near a
/// rest (q̇ ≈ 0) the acceleration bound allows far longer steps than the peak speed would.
///
/// Limits: per joint and segment, q, q̇ and q̈ (and q⃛ with CertificationSettings::check_jerk) against the robot's
/// position, velocity and acceleration limits, and C2 continuity at every knot. A segment is first enclosed without
/// root finding (16 samples, widened by ½ max|d''| h² with h half the sample spacing and
/// max|d''| bounded by Bernstein coefficients: an interior extremum has d' = 0, so the nearest
/// sample is that close to it); only where the enclosure reaches a limit are the exact extrema
/// computed (polynomial roots), and a violation is always reported with the exact value. The
/// enclosures (or exact peaks) are also the speed bounds of the collision check.
///
/// Tool orientation: robots with a finite tool_orientation / tool_yaw tolerance are sampled
/// (tool_orientation.hpp); a violation names the robot, the time and the angle.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/planning/types/certification_settings.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::certification {

/// What the certifier found.
struct CertificationResult {
  bool certified = false;       ///< collision_free && within_limits && continuous && orientation_held
  bool collision_free = false;  ///< c(t) > 0 on the whole motion (proved, see above)
  bool within_limits = false;   ///< positions, velocities, accelerations within the robots' limits
  bool continuous = false;      ///< positions, velocities, accelerations continuous at every knot
  /// Every robot's tool within its tool_orientation / tool_yaw tolerances (sampled every
  /// CertificationSettings::orientation_step_s); true when no robot has a finite tolerance.
  bool orientation_held = false;
  /// Minimum of c(t) over the evaluated times [m]. Between evaluations c cannot drop below the
  /// value at the last evaluation minus what the step allowed, so this is the motion's minimum
  /// clearance to within that step's margin (exact at the violation when not collision_free).
  /// Distances so large that they allow the largest step are only measured as lower bounds
  /// (DistanceRequest::cap), so a motion that stays far from everything reports such a bound.
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double min_clearance_time_s = 0.0;  ///< where it was found [s]
  /// First time a check failed [s]; NaN when certified.
  double first_violation_time_s = std::numeric_limits<double>::quiet_NaN();
  std::string violation;      ///< human-readable first failure, empty when certified
  long distance_queries = 0;  ///< CollisionWorld::distance calls made
  int time_steps = 0;         ///< evaluations of c(t)
  /// CertificationSettings::deadline passed before the motion was certified to its end: not
  /// certified (nothing was proved past first_violation_time_s), not a collision.
  bool timed_out = false;
};

/// The first discontinuity of @p p at an interior knot — position beyond @p position_tolerance,
/// velocity or acceleration beyond @p relative_tolerance × max(1, |left value|) + 1e-9 — as
/// "velocity jumps by X at t = T s" with @p at = T; "" when continuous.
std::string continuityViolation(const trajectory::PiecewisePolynomial& p, double position_tolerance,
                                double relative_tolerance, double& at);

/// Certifies @p trajectories (one per robot of world.scene(), scene order, all on [0, T]) on
/// [0, max end time]. Only the robots of settings.robots are certified (posed, checked against
/// each other, themselves and the obstacles; the others' trajectories are not read). Only the
/// world's internal workspace is modified.
/// @throws multiarm::Error when the count or a certified trajectory's dof does not match the scene.
CertificationResult certifyTrajectories(collision::CollisionWorld& world,
                                        const trajectory::RobotTrajectories& trajectories,
                                        const types::CertificationSettings& settings = {});

/// Certifies robot @p robot of world.scene() alone on @p trajectory against the obstacles and
/// itself, in the world of the whole scene (the other robots are not posed): certifyTrajectories
/// with settings.robots = that robot only, so no one-robot world is built for it.
/// @throws multiarm::Error on a robot index out of range or a dof mismatch.
CertificationResult certifyRobotTrajectory(collision::CollisionWorld& world, int robot,
                                           const trajectory::JointTrajectory& trajectory,
                                           types::CertificationSettings settings = {});

}  // namespace multiarm::planning::certification
