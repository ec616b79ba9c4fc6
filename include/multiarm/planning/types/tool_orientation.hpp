#pragma once
/// @file
/// Tool orientation of a robot (issue #15, "antennas held"): the tilt of the tool's z axis from
/// the world's z axis and its heading about the vertical, and a dense check of trajectories
/// against the robots' `tool_orientation_tolerance_deg` / `tool_yaw_tolerance_deg`.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::scene {
struct Robot;
struct Problem;
class Scene;
}  // namespace multiarm::scene

namespace multiarm::planning::types {

/// Orientation of a robot's tool (the chain's tip frame, in the world).
struct ToolOrientation {
  double tilt = 0.0;     ///< angle between the tool's z axis and the world's z axis [rad], in [0, π]
  double heading = 0.0;  ///< angle about the world's z axis of the tool's x axis (projected) [rad], in (-π, π]
};

/// Tool orientation of @p robot at joint vector @p q (robot.dof() entries).
ToolOrientation toolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q);
/// Same with a forward-kinematics workspace of the robot's chain (makeForwardKinematicsResult), without allocating.
ToolOrientation toolOrientation(const scene::Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                kinematics::ForwardKinematicsResult& fk);

/// Signed turn from heading @p from to @p to, wrapped into (-π, π] [rad].
double headingChange(double from, double to);

/// A configuration's violation of the robot's tolerances: "" when within them, else the robot,
/// what (tilt / yaw) and the angle in degrees. @p start_heading is the heading yaw is measured from.
std::string toolOrientationViolation(const scene::Robot& robot, const ToolOrientation& at, double start_heading);

/// The first robot whose start, knots or goal in @p problem already break its tool tolerances
/// (yaw measured from its start heading): "" when none does, else the robot, the knot and the
/// angle. A plan of such a problem is `no_solution`.
/// @throws multiarm::Error when the problem does not match the scene.
std::string problemToolOrientationViolation(const scene::Scene& scene, const scene::Problem& problem);

/// Worst tool orientation of one robot over a trajectory.
struct ToolOrientationStats {
  double worst_tilt = 0.0;       ///< [rad]
  double worst_tilt_time = 0.0;  ///< [s]
  double worst_yaw = 0.0;        ///< largest |turn| from the start heading [rad]
  double worst_yaw_time = 0.0;   ///< [s]
};

/// What checkToolOrientation() found.
struct ToolOrientationCheck {
  bool ok = true;                            ///< no robot broke its tolerances at a sample
  std::vector<ToolOrientationStats> robots;  ///< scene order
  /// First violation (robot, time, angle), "" when ok; first_violation_time_s its time [s].
  std::string violation;
  double first_violation_time_s = 0.0;
};

/// Steps through @p trajectories (one per robot of @p scene) from each trajectory's start to the
/// latest end and compares every robot's tool orientation with its tolerances (heading from its
/// trajectory's start). The tool turns no faster than ω, the sum of the revolute joints' exact
/// peak speeds, so for a robot with a tolerance each step is as long as its margins last at that
/// rate (tilt margin / ω, yaw margin · cos(tilt) / ω; at most 0.25 s): a held wrist (ω = 0) takes
/// 0.25 s steps, and between steps the tolerance provably holds. Steps are never shorter than
/// @p step_s (a margin that needs less is checked only at step_s). Robots without a tolerance
/// (the worst tilt and yaw of the report) are sampled every @p step_s. Only the robots in the
/// @p robots mask (bit r) are checked, to the latest end of theirs; the others' trajectories are
/// not read and their stats stay at the defaults.
/// @throws multiarm::Error when the count or a dof does not match the scene, or step_s <= 0.
ToolOrientationCheck checkToolOrientation(const scene::Scene& scene, const trajectory::RobotTrajectories& trajectories,
                                          double step_s = 1e-3, std::uint64_t robots = ~std::uint64_t{0});

}  // namespace multiarm::planning::types
