#pragma once
/// @file
/// Limits so small that a problem's motion would outlast any plan are bad input (issue #19,
/// defect 5: `velocity_limits: 1e-300` made planning loop for ever, 1e-5 ran out of memory).

#include "multiarm/scene/problem.hpp"
#include "multiarm/scene/robot.hpp"

namespace multiarm::scene {

class Scene;

/// The default horizon [s]: one hour, the length of a whole survey. A single problem whose
/// motion cannot be done within it at the robots' limits is taken as a units mistake.
inline constexpr double kDefaultMotionHorizon_s = 3600.0;
/// The shortest segment duration a problem may give [s]: below it the profiles' boundary-condition
/// systems are numerically singular (1e-12 s was; 1e-8 s still plans, the durations being stretched).
inline constexpr double kMinSegmentDuration_s = 1e-6;

/// The shortest duration [s] any trajectory through the task's knots can have within the robot's
/// limits: per joint, the path length over the knots at the velocity limit, and the net
/// displacement from rest to rest at the acceleration limit (2·sqrt(|Δq|/a)); the largest over
/// the joints. `limiting_joint` (if not null) receives the joint index that sets it (-1: none moves).
double minimumMotionDuration(const Robot& robot, const ArmTask& task, int* limiting_joint = nullptr);

/// Throws multiarm::Error naming the scene file, the problem, the robot, the joint and its limit
/// when a problem's minimumMotionDuration() or its given segment durations exceed horizon_s.
void checkMotionHorizon(const Scene& scene, double horizon_s = kDefaultMotionHorizon_s);

}  // namespace multiarm::scene
