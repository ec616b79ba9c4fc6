#pragma once
/// @file
/// Reading a trajectory JSON file (DESIGN.md: MoveIt's JointTrajectory shape, `t` in seconds)
/// back into samples, checked against the scene it claims to belong to.

#include <optional>
#include <string>
#include <vector>

#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::io {

/// What a plan file holds, per robot of the scene.
struct PlanFile {
  std::optional<std::string> problem;  ///< `problem`, when present and not empty (a problem of the scene)
  std::string status;                  ///< `status`, empty when absent
  /// One per robot of the scene, scene order, vectors reordered to the robot's joint order.
  std::vector<planning::SampledTrajectory> trajectories;
};

/// Reads @p file: every scene robot exactly once (`robots[i].name`), `joint_names` a permutation
/// of the robot's joints, every point with a finite `t` and `positions`, `velocities`,
/// `accelerations` of one number per joint.
/// @throws multiarm::Error naming the file, the key path (e.g. `robots[1].points[3].positions`)
/// and the value: unreadable file, invalid JSON, missing or mistyped fields, an unknown or
/// repeated robot or joint, a robot of the scene without trajectory, a problem not of the
/// scene, empty points (naming the plan's status when it is not "solved").
PlanFile readPlanJson(const std::string& file, const scene::Scene& scene);

}  // namespace multiarm::io
