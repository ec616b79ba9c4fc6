#pragma once
/// @file
/// Reading a trajectory JSON file (DESIGN.md: MoveIt's JointTrajectory shape, `t` in seconds)
/// back into samples, checked against the scene it claims to belong to.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::io {

/// What a plan file holds, per robot of the scene.
struct PlanFile {
  std::optional<std::string> problem;  ///< `problem`, when present and not empty (a problem of the scene)
  std::string status;                  ///< `status`, empty when absent
  std::string profile;                 ///< `profile`, empty when absent
  /// One per robot of the scene, scene order, vectors reordered to the robot's joint order.
  std::vector<planning::certification::SampledTrajectory> trajectories;
  /// The exact trajectories (`robots[i].piecewise_polynomial`, plan_json.hpp), one per robot,
  /// scene order, joints in the robot's order, bit for bit what was written; empty when the
  /// file has none (sample-only files, written before issue #19, still check on their samples).
  trajectory::RobotTrajectories exact;
};

/// Most coefficients a segment of a piecewise polynomial in a plan file may have (degree 63):
/// the planners' compositions stay far below (a retimed 4-3-4 leg: 21).
inline constexpr std::size_t kMaxPlanPolynomialCoefficients = 64;

/// Reads @p file: every scene robot exactly once (`robots[i].name`), `joint_names` a permutation
/// of the robot's joints, every point with a finite `t` and `positions`, `velocities`,
/// `accelerations` of one number per joint.
/// @throws multiarm::Error naming the file, the key path (e.g. `robots[1].points[3].positions`)
/// and the value: unreadable file, invalid JSON, missing or mistyped fields, an unknown or
/// repeated robot or joint, a robot of the scene without trajectory, a problem not of the
/// scene, empty points (naming the plan's status when it is not "solved"); a
/// `piecewise_polynomial` on some robots only, with knots that are not finite, increasing and
/// within the motion horizon, with a segment count or coefficient count that does not match, or
/// more than kMaxPlanPolynomialCoefficients coefficients in a segment.
PlanFile readPlanJson(const std::string& file, const scene::Scene& scene);

/// The same checks on a document already parsed (e.g. io::planToJson of a plan in memory, as
/// the Python module's check() does); @p file names it in the messages.
PlanFile readPlanJson(const nlohmann::json& root, const std::string& file, const scene::Scene& scene);

}  // namespace multiarm::io
