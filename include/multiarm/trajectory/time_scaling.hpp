#pragma once
/// @file
/// Time scaling to joint velocity and acceleration limits: the thesis's section 1.3
/// check ("checked last for joint acceleration limits") turned into a guarantee.
/// Peaks are computed exactly (segment extrema from polynomial roots), not sampled.

#include <Eigen/Core>
#include <string>

#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::trajectory {

/// Joint limits for time scaling.
struct TimeScalingRequest {
  Eigen::VectorXd max_velocity;      ///< per joint, > 0 [m/s or rad/s]; one entry: all joints
  Eigen::VectorXd max_acceleration;  ///< per joint, > 0 [m/s² or rad/s²]; one entry: all joints
  /// When false (default) durations are only ever stretched (factor ≥ 1): a profile that
  /// already respects the limits is returned unchanged. When true a too-slow profile is
  /// sped up to the limits.
  bool allow_speed_up = false;
  /// Per-segment scaling: maximum number of re-solve iterations.
  int max_iterations = 40;
};

enum class TimeScalingStatus {
  Ok,          ///< the returned trajectory respects every limit
  Infeasible,  ///< no stretch can satisfy the limits (e.g. a boundary velocity above the limit)
};

struct TimeScalingResult {
  TimeScalingStatus status = TimeScalingStatus::Ok;
  std::string reason;                 ///< why, when Infeasible
  JointTrajectory trajectory;         ///< the scaled trajectory (the unscaled one when Infeasible)
  double factor = 1.0;                ///< uniform: k; per segment: total duration ratio
  Eigen::VectorXd segment_factors;    ///< new / old duration of each segment
  Eigen::VectorXd durations;          ///< segment durations after scaling [s]
  Eigen::VectorXd peak_velocity;      ///< per joint, after scaling [unit/s]
  Eigen::VectorXd peak_acceleration;  ///< per joint, after scaling [unit/s²]
};

/// The scaling factor k ≥ 0 such that a uniform slow-down by k puts the trajectory exactly
/// on its tightest limit: k = max_j max(v̂_j / vmax_j, sqrt(â_j / amax_j)) (velocity scales
/// as 1/k, acceleration as 1/k²). @throws multiarm::Error on bad limit sizes or values.
double requiredUniformFactor(const JointTrajectory& trajectory, const TimeScalingRequest& limits);

/// Uniform time scaling: the reparametrization θ(τ_0 + (τ − τ_0)/k) with the smallest k
/// (k ≥ 1 unless allow_speed_up) that respects every limit. A reparametrization also
/// scales non-zero boundary velocities/accelerations (v0/k, a0/k²); to keep them, use
/// scalePerSegment() on the request. Always Ok.
TimeScalingResult scaleUniformly(const JointTrajectory& trajectory, const TimeScalingRequest& limits);

/// Per-segment time scaling: re-solves the profile with each segment stretched by its own
/// factor (iterating, since re-solving changes the neighbours), keeping the shortest
/// feasible candidate. Starts from the uniformly scaled durations, so the result is never
/// longer than the uniform one. Boundary conditions of the request are kept as given, so
/// re-solving is not a reparametrization and peaks need not fall with the stretch: each
/// candidate is made feasible by the exact uniform step, else by a geometric scan and a
/// bisection of the stretch factor. Infeasible when the boundary values alone break a limit
/// or no uniform stretch (up to 10⁴) satisfies the limits.
TimeScalingResult scalePerSegment(const ProfileRequest& request, const TimeScalingRequest& limits);

}  // namespace multiarm::trajectory
