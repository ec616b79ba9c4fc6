#include "multiarm/io/trajectory_check.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include "multiarm/io/plan_file.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/survey_json.hpp"
#include "multiarm/planning/certification/verify_exact.hpp"
#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "multiarm/planning/survey/survey_check.hpp"

namespace multiarm::io {
namespace {

using nlohmann::ordered_json;

ordered_json distanceJson(double d) { return std::isfinite(d) ? ordered_json(d) : ordered_json(nullptr); }

ordered_json violationJson(const planning::certification::Violation& v) {
  ordered_json j;
  if (!v.robot.empty()) j["robot"] = v.robot;
  if (!v.joint.empty()) j["joint"] = v.joint;
  j["t"] = v.t;
  j["what"] = v.what;
  if (v.value) j["value"] = *v.value;
  if (v.limit) j["limit"] = *v.limit;
  if (v.pair) j["pair"] = *v.pair;
  if (v.segment_t) j["segment_t"] = *v.segment_t;
  return j;
}

ordered_json checkJson(const planning::certification::CheckOutcome& c) {
  ordered_json j;
  j["ok"] = c.ok();
  j["violations"] = c.violations;
  if (c.first) j["first"] = violationJson(*c.first);
  return j;
}

ordered_json collisionJson(const planning::certification::CollisionVerification& c) {
  if (!c.skipped.empty()) return {{"ok", false}, {"skipped", c.skipped}};
  ordered_json j = checkJson(c);
  j["samples"] = c.samples;
  j["segments_certified"] = c.segments_certified;
  j["distance_queries"] = c.distance_queries;
  j["min_robot_distance_m"] = distanceJson(c.min_robot_distance_m);
  j["min_self_distance_m"] = distanceJson(c.min_self_distance_m);
  j["min_obstacle_distance_m"] = distanceJson(c.min_obstacle_distance_m);
  if (std::isfinite(c.min_clearance_m)) j["min_clearance_m"] = c.min_clearance_m;
  return j;
}

}  // namespace

ordered_json trajectoryCheckJson(const scene::Scene& scene, const nlohmann::json& root, const std::string& file) {
  const PlanFile plan = readPlanJson(root, file, scene);
  planning::certification::VerificationSettings settings;
  settings.problem = plan.problem;
  // The exact trajectory when the file has it (what plan certified); the samples otherwise.
  const bool exact = !plan.exact.empty();
  const planning::certification::TrajectoryVerification v =
      exact ? planning::certification::verifyExactTrajectories(scene, plan.exact, settings,
                                                               plan.profile == "time-optimal", &plan.trajectories)
            : planning::certification::verifyTrajectories(scene, plan.trajectories, settings);
  ordered_json out;
  out["scene"] = scene.name();
  out["trajectory"] = file;
  out["problem"] = plan.problem ? ordered_json(*plan.problem) : ordered_json(nullptr);
  out["certified_from"] = exact ? "piecewise_polynomial" : "samples";
  out["ok"] = true;  // set below, once every check ran
  out["duration_s"] = v.duration_s;
  ordered_json checks;
  checks["position_limits"] = checkJson(v.position_limits);
  checks["velocity_limits"] = checkJson(v.velocity_limits);
  checks["acceleration_limits"] = checkJson(v.acceleration_limits);
  if (v.jerk_checked) checks["jerk_limits"] = checkJson(v.jerk_limits);
  checks["continuity"] = checkJson(v.continuity);
  if (v.endpoints_checked) checks["endpoints"] = checkJson(v.endpoints);
  checks["collision"] = collisionJson(v.collision);
  checks["tool_orientation"] = checkJson(v.tool_orientation);
  checks["tool_orientation"]["worst_tilt_deg"] = v.worst_tilt_deg;
  checks["tool_orientation"]["worst_yaw_deg"] = v.worst_yaw_deg;
  if (v.samples_checked) checks["samples_match"] = checkJson(v.samples_match);
  bool ok = v.ok;
  if (root.contains("survey")) {
    // A survey plan: its stations too (positions, heights, tilt, speed at the triggers).
    const SurveySection section = readSurveySection(root, file, scene);
    const planning::survey::SurveyCheck s = planning::survey::checkSurveyStations(
        scene, section.name, section.from_line, section.trigger_times, plan.trajectories);
    ordered_json j;
    j["ok"] = s.ok;
    j["survey"] = section.name;
    j["stations"] = s.stations;
    j["worst_station_error_m"] = s.accuracy.station_error_m;
    j["worst_height_error_m"] = s.accuracy.height_error_m;
    j["worst_speed_deviation"] = s.accuracy.speed_deviation;
    j["worst_tilt_deg"] = s.accuracy.tilt_deg;
    j["violation"] = s.violation.empty() ? ordered_json(nullptr) : ordered_json(s.violation);
    checks["survey_stations"] = j;
    ok = ok && s.ok;
  }
  out["checks"] = checks;
  out["ok"] = ok;
  out["not_checked"] = coverageToJson(scene);
  return out;
}

}  // namespace multiarm::io
