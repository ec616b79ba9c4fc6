#pragma once
/// @file
/// The profiled paths: each robot's problem knots joined by a joint profile and time-scaled to
/// its limits, the default fixed path of every strategy (fixed_paths.hpp).

#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::scene {
class Scene;
struct Problem;
}  // namespace multiarm::scene

namespace multiarm::planning {

/// Each robot's fixed trajectory for @p problem: its knots (start, [lift-off, set-down,] goal)
/// joined by @p profile (434 / 353 / five-cubic need the four knots; with two knots, or for
/// the spline, a clamped cubic spline through the knots), with the problem's segment durations
/// when it gives them, then uniformly time-scaled to the robot's velocity and acceleration
/// limits (stretched only: given durations that respect the limits are kept; without given
/// durations, sped up to the limits). A profile through knots with θ1 = θ2 (a level transfer)
/// can swing far past them (the sand pool's crossing: a 4-3-4 with 4/16/4 s segments takes the
/// mast 0.7 m past its end stop); when the profiled trajectory leaves the robot's position
/// limits, or starts or ends with a non-zero acceleration (a clamped spline does: the robot
/// would jerk out of its rest), the robot rests at every knot instead (a quintic smoothstep
/// per knot segment, straight in joint space, no shorter than the given durations). All start
/// at t = 0. The time-optimal profile (ProfileType::TimeOptimal) is instead the time-optimal,
/// jerk-limited motion (trajectory/time_optimal.hpp) along the knots' polyline blended within
/// 2 cm / 0.02 rad at the interior knots, under the robot's velocity, acceleration and jerk
/// limits; given durations are not kept (it is the fastest motion along that path).
/// @throws multiarm::Error when the problem does not match the scene.
std::vector<trajectory::JointTrajectory> profiledTrajectories(const scene::Scene& scene, const scene::Problem& problem,
                                                              trajectory::ProfileType profile);

/// Robot @p robot's trajectory of profiledTrajectories(); @p rest_at_knots (when given) is set
/// to whether it fell back to resting at every knot.
/// @throws multiarm::Error when the problem does not match the scene or robot is out of range.
trajectory::JointTrajectory profiledTrajectory(const scene::Scene& scene, const scene::Problem& problem, int robot,
                                               trajectory::ProfileType profile, bool* rest_at_knots = nullptr);

}  // namespace multiarm::planning
