#pragma once
/// @file
/// A PlanResult as the trajectory JSON of DESIGN.md (MoveIt's JointTrajectory shape, `t` in
/// seconds from the start, at planning::planSampleTimes()) and as CSV (one row per sample: `t`,
/// then `robot/joint` columns).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::io {

/// `{"scene","problem","strategy","profile","status","reason","collision_type",
///   "robots":[{"name","joint_names","points":[{"t","positions","velocities","accelerations"}],
///              "piecewise_polynomial":{"knots":[...],"coefficients":[[[c0,c1,...],...],...]}}],
///   "report":{...}}`; robots' points are sampled every @p dt seconds [s]. piecewise_polynomial
/// is the exact trajectory (when there is one): the knots [s] and, per joint in joint_names
/// order, per segment, the coefficients in ascending powers of the time since the segment's
/// start (trajectory::PiecewisePolynomial), written so that they read back bit for bit.
/// @param joint_names per robot (scene order), the names written in "joint_names".
nlohmann::json planToJson(const planning::types::PlanResult& result,
                          const std::vector<std::vector<std::string>>& joint_names, double dt);

/// planToJson() with the scene's joint names, plus what plots and the viewer read from the
/// scene: `report.joint_limits` ({robot: {lower, upper, velocity, acceleration}} in joint_names
/// order), `report.safety_distance_m`, and `report.min_distance_series` ({t, distance_m, pairs}:
/// the robot–robot minimum distance and its closest link pair at every sample time) when planning
/// recorded it (PlanResult::distance_series, PlanOptions::distance_series_dt_s): io only writes it.
/// @throws multiarm::Error when the plan is not of this scene.
nlohmann::json planToJson(const planning::types::PlanResult& result, const scene::Scene& scene, double dt);

/// What the scene's certificates leave out (scene/coverage.hpp), per robot:
/// `[{"robot", "visual_only": [{"link", "reason"}], "allowed_pairs": [{"a", "b", "reason"}]}]`.
/// planToJson(result, scene, dt) writes it as `report.not_checked`; `multiarm check` prints it.
nlohmann::json coverageToJson(const scene::Scene& scene);

/// Each robot's joint names, scene order.
std::vector<std::vector<std::string>> sceneJointNames(const scene::Scene& scene);

/// The report part alone (planning_time_s, makespan_s, min_clearance_m, collision_checks, ...).
nlohmann::json reportToJson(const planning::types::PlanReport& report);

/// @p text as one RFC 4180 CSV field: quoted (and its quotes doubled) when it holds a comma, a
/// quote, CR or LF; as is otherwise.
std::string csvField(const std::string& text);

/// CSV text: header `t,<robot>/<joint>,...` (each name an RFC 4180 field, csvField) then one row
/// per sample time.
std::string planToCsv(const planning::types::PlanResult& result,
                      const std::vector<std::vector<std::string>>& joint_names, double dt);

}  // namespace multiarm::io
