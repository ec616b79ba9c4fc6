#pragma once
/// @file
/// A robot's motion given as tool waypoints (thesis sec. 3.3.1): straight lines between the
/// waypoints with quaternion orientation and constant-acceleration blends (CartesianPath,
/// eqs. 3.61–3.72) at a constant tool speed, started from and brought back to rest by smooth
/// ramps of the path's clock, and followed through resolved rate (eqs. 5.3–5.5,
/// cartesianToJoint) into a joint trajectory that starts and ends at rest.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/trajectory/cartesian_to_joint.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::trajectory {

/// Defaults of ToolPathRequest.
inline constexpr double kDefaultToolSpeed = 0.1;         ///< [m/s]
inline constexpr double kDefaultToolAngularSpeed = 0.5;  ///< [rad/s]
inline constexpr double kDefaultToolPathStep = 0.01;     ///< [s]
inline constexpr double kDefaultBlendFraction = 0.25;    ///< of the shortest line, when no blend is given

/// What to follow. Poses are tool frames in the chain's root (base) frame.
struct ToolPathRequest {
  std::vector<Eigen::Isometry3d> waypoints;  ///< ≥ 2 tool poses F_0..F_m
  double speed = kDefaultToolSpeed;          ///< tool speed along each line [m/s], > 0
  /// Rotation rate along a line [rad/s], > 0: a line lasts max(length / speed, angle / angular_speed).
  double angular_speed = kDefaultToolAngularSpeed;
  /// Blend length at every interior waypoint [m] (the blend starts blend / speed seconds before
  /// the waypoint, eqs. 3.65–3.72); unset: kDefaultBlendFraction of the shortest line. Needs
  /// blend ≤ first and last line lengths and 2 blend ≤ every interior line's; > 0 with interior
  /// waypoints (a corner without a blend needs an infinite acceleration).
  std::optional<double> blend;
  double dt = kDefaultToolPathStep;  ///< resolved-rate step [s]
  /// Start and stop ramp of the path's clock [s] (its rate rises 0 → 1 as 3u² − 2u³, u = t / ramp,
  /// and falls back at the end, so the tool leaves and reaches rest with zero acceleration);
  /// unset: 1.8 speed / (the smallest prismatic acceleration limit), at least 0.5 s, at most the path's
  /// duration; given: ≤ the path's duration.
  std::optional<double> ramp;
  /// Start configuration seed of the inverse kinematics of F_0 (unset: the middle of the limits).
  std::optional<Eigen::VectorXd> seed;
  /// Acceleration limits [m/s² or rad/s²], chain.dof(); unset: not checked. Position and velocity
  /// limits are the chain's (URDF).
  std::optional<Eigen::VectorXd> acceleration_limits;
  kinematics::ResolvedRateRequest rate;
  /// Frame of the waypoint positions in error messages (a scene's: the robot's base in the world).
  Eigen::Isometry3d report_frame = Eigen::Isometry3d::Identity();
};

/// The followed path.
struct ToolPathResult {
  Eigen::VectorXd start;           ///< joint position at F_0 (inverse kinematics) [m or rad]
  Eigen::VectorXd goal;            ///< joint position at the end [m or rad]
  double ramp = 0.0;               ///< ramp used [s]
  double blend = 0.0;              ///< blend length used [m]
  CartesianToJointResult samples;  ///< tip states and resolved-rate joints every dt
  /// The C2 cubic spline through the positions integrated (trapezoid rule, the second-order form
  /// of eq. 5.4) from the resolved-rate velocities θ̇(k) of eq. 5.3, θ̇ = 0 at both ends; starts
  /// at t = 0 at rest with zero acceleration and ends so.
  JointTrajectory joints;
  double max_tip_error = 0.0;  ///< max over samples of |FK(joints(t)) − p(t)| [m]
};

/// Follows @p request's waypoints with @p chain.
/// @throws multiarm::Error naming the waypoint index (and value) when a waypoint is unreachable
/// (outside the joint limits or the workspace), when the path passes a singular pose (the
/// resolved rate had to damp), leaves a position limit, exceeds a velocity or acceleration
/// limit, or drifts more than 1 mm from the tool path; and on bad speeds, blends or counts.
ToolPathResult followToolPath(const kinematics::Chain& chain, const ToolPathRequest& request);

}  // namespace multiarm::trajectory
