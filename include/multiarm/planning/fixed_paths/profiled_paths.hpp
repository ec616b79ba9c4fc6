#pragma once
/// @file
/// The profiled paths: each robot's problem knots joined by a joint profile and time-scaled to
/// its limits, the default fixed path of every strategy (fixed_paths.hpp).

#include <string>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::scene {
class Scene;
struct Problem;
}  // namespace multiarm::scene

namespace multiarm::planning::fixed_paths {

/// Each robot's fixed trajectory for @p problem: its knots (start, [lift-off, set-down,] goal)
/// joined by @p profile (434 / 353 / five-cubic need the four knots; with two knots, or for
/// the spline, a cubic spline through the knots, which through interior knots also starts and
/// ends with zero acceleration: ProfileRequest::spline_end_accelerations), with the problem's
/// segment durations when it gives them, then uniformly time-scaled to the robot's velocity and
/// acceleration limits (stretched only: given durations that respect the limits are kept;
/// without given durations, sped up to the limits). The profile passes through lift-off and
/// set-down without stopping; through knots with θ1 = θ2 (a level transfer) it swings past them
/// (about v T/4 for a 4-3-4, v the knot velocity, T the middle duration; 3-5-3 and five-cubic
/// reach the knot at 3 Δ / t1 and swing ~3× further), so a scene's knots must leave room for the
/// swing. When the profiled trajectory leaves the robot's position limits, or starts or ends with
/// a non-zero acceleration (a clamped spline through two knots does: the robot would jerk out
/// of its rest), the robot rests at every knot instead (a quintic smoothstep per knot segment,
/// straight in joint space, no shorter than the given durations), and the reason is reported
/// (profiledTrajectory's fallback_reason; PlanReport::profile_fallback_reason). All start
/// at t = 0. The time-optimal profile (ProfileType::TimeOptimal) is instead the time-optimal,
/// jerk-limited motion (trajectory/time_optimal.hpp) along the knots' polyline blended within
/// 2 cm / 0.02 rad at the interior knots, under the robot's velocity, acceleration and jerk
/// limits; given durations are not kept (it is the fastest motion along that path).
/// @throws multiarm::Error when the problem does not match the scene.
trajectory::RobotTrajectories profiledTrajectories(const scene::Scene& scene, const scene::Problem& problem,
                                                   trajectory::ProfileType profile);

/// Robot @p robot's trajectory of profiledTrajectories(); @p fallback_reason (when given) is set
/// to why it fell back to resting at every knot ("the 434 profile through 4 knots: z_axis reaches
/// -0.923 at t = 14 s, outside its limits [0, 1]"), or cleared when it did not.
/// @throws multiarm::Error when the problem does not match the scene or robot is out of range.
trajectory::JointTrajectory profiledTrajectory(const scene::Scene& scene, const scene::Problem& problem, int robot,
                                               trajectory::ProfileType profile, std::string* fallback_reason = nullptr);

}  // namespace multiarm::planning::fixed_paths
