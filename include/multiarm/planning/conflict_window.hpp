#pragma once
/// @file
/// Conflict windows of the synchronous execution of fixed per-robot paths (thesis ch. 4,
/// "trajectory modification methods which modify the given geometric path"): the parts of
/// the motion where robots collide or break Scene::safetyDistance() when every robot follows
/// its own profiled trajectory at once. Path modification replans only those parts.
///
/// The synchronous execution is represented by composite samples at common times; two
/// consecutive samples are joined by the straight composite segment, and a segment is free
/// when the space information's motion validator (the certified one for multiarm plans)
/// accepts it. A window is a maximal run of rejected segments, bounded by two accepted
/// samples: the last free composite state before it (entry) and the first free one after it
/// (exit).

#include <Eigen/Core>
#include <ompl/base/SpaceInformation.h>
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
/// at t = 0.
/// @throws multiarm::Error when the problem does not match the scene.
std::vector<trajectory::JointTrajectory> profiledTrajectories(const scene::Scene& scene, const scene::Problem& problem,
                                                              trajectory::ProfileType profile);

/// Robot @p robot's trajectory of profiledTrajectories(); @p rest_at_knots (when given) is set
/// to whether it fell back to resting at every knot.
/// @throws multiarm::Error when the problem does not match the scene or robot is out of range.
trajectory::JointTrajectory profiledTrajectory(const scene::Scene& scene, const scene::Problem& problem, int robot,
                                               trajectory::ProfileType profile, bool* rest_at_knots = nullptr);

/// The synchronous execution sampled at common times.
struct SynchronousPath {
  std::vector<double> times;            ///< sample times [s], increasing, first 0, last the makespan
  std::vector<Eigen::VectorXd> states;  ///< composite joint vector at each time
};

/// Samples @p trajectories (one per robot, scene order) at @p samples equal time steps over
/// [0, longest end time]; a robot that has finished stays at its goal.
/// @throws multiarm::Error when samples < 2 or the trajectories do not match the scene.
SynchronousPath sampleSynchronous(const scene::Scene& scene, const std::vector<trajectory::JointTrajectory>& trajectories,
                                  int samples);

/// One conflict window: samples entry < exit, both free; some segment between them is not.
struct ConflictWindow {
  int entry = 0;  ///< index of the last free sample before the conflict
  int exit = 0;   ///< index of the first free sample after it
};

/// Result of findConflictWindows().
struct ConflictWindowResult {
  std::vector<ConflictWindow> windows;  ///< in order, disjoint (a window's exit <= the next's entry)
  bool start_valid = true;              ///< the first sample is a valid state
  bool goal_valid = true;               ///< the last sample is a valid state
  std::vector<char> segment_free;       ///< per segment k (samples k, k+1): accepted by the validator
};

/// Finds the conflict windows of @p path with @p si's state validity checker and motion
/// validator. When the first or last sample is invalid there is no window that could be
/// repaired locally at that end: the flags say so and the windows cover what can be.
ConflictWindowResult findConflictWindows(const ompl::base::SpaceInformation& si, const SynchronousPath& path);

}  // namespace multiarm::planning
