#include "multiarm/io/plan_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/coverage.hpp"

namespace multiarm::io {
namespace {

std::vector<double> toStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// JSON has no infinity: a clearance with nothing to measure is written as null.
nlohmann::json finiteOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

// An unsolved plan has no trajectories: its robots are written with names and no points.
void checkNames(const planning::types::PlanResult& result, const std::vector<std::vector<std::string>>& joint_names) {
  if (result.trajectories.empty()) return;
  if (joint_names.size() != result.trajectories.size()) {
    throw Error("plan output: " + std::to_string(joint_names.size()) + " joint-name lists for " +
                std::to_string(result.trajectories.size()) + " trajectories");
  }
  for (size_t r = 0; r < joint_names.size(); ++r) {
    if (static_cast<int>(joint_names[r].size()) != result.trajectories[r].dof()) {
      throw Error("plan output: robot " + std::to_string(r) + " has " + std::to_string(joint_names[r].size()) +
                  " joint names for " + std::to_string(result.trajectories[r].dof()) + " joints");
    }
  }
}

// The exact trajectory (issue #19, defect 20): the shared knots and, per joint (joint_names
// order), each segment's coefficients in ascending powers of the time since the segment's start
// (PiecewisePolynomial). nlohmann writes doubles in their shortest round-trip form, so reading
// them back gives the same polynomials bit for bit.
nlohmann::json polynomialToJson(const trajectory::JointTrajectory& trajectory) {
  nlohmann::json joints = nlohmann::json::array();
  for (int j = 0; j < trajectory.dof(); ++j) {
    const trajectory::PiecewisePolynomial& p = trajectory.joint(j);
    nlohmann::json segments = nlohmann::json::array();
    for (int s = 0; s < p.segmentCount(); ++s) segments.push_back(toStd(p.coefficients(s)));
    joints.push_back(std::move(segments));
  }
  return {{"knots", trajectory.knots()}, {"coefficients", std::move(joints)}};
}

}  // namespace

nlohmann::json reportToJson(const planning::types::PlanReport& report) {
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& p : report.phases) phases[p.phase] = p.seconds;
  nlohmann::json queries = nlohmann::json::object();
  for (const auto& q : report.statistics.distance_queries) queries[q.phase] = q.queries;
  const nlohmann::json statistics = {{"fixed_path_builds", report.statistics.fixed_path_builds},
                                     {"collision_models_built", report.statistics.collision_models_built},
                                     {"time_adjustment_runs", report.statistics.time_adjustment_runs},
                                     {"distance_queries", queries}};
  nlohmann::json out = {
      {"strategy", report.strategy},
      {"method", report.method},
      {"profile_used", report.profile_used},
      {"planning_time_s", report.planning_time_s},
      {"phases_s", phases},
      {"collision_checks", report.collision_checks},
      {"makespan_s", report.makespan_s},
      {"min_clearance_m", finiteOrNull(report.min_clearance_m)},
      {"certified", report.certified},
      {"start_delays_s", report.start_delays_s},
      {"joint_path_length", report.joint_path_length},
      {"tip_path_length_m", report.tip_path_length_m},
      {"peak_velocity_fraction", report.peak_velocity_fraction},
      {"peak_acceleration_fraction", report.peak_acceleration_fraction},
      {"integrated_squared_jerk", report.integrated_squared_jerk},
      {"peak_jerk_fraction", report.peak_jerk_fraction},
      {"interior_stops", report.interior_stops},
      {"worst_tilt_deg", report.worst_tilt_deg},
      {"worst_yaw_deg", report.worst_yaw_deg},
      {"statistics", statistics},
  };
  if (!report.profile_fallback_reason.empty()) out["profile_fallback_reason"] = report.profile_fallback_reason;
  return out;
}

nlohmann::json planToJson(const planning::types::PlanResult& result,
                          const std::vector<std::vector<std::string>>& joint_names, double dt) {
  checkNames(result, joint_names);
  const std::vector<double> times = planning::types::planSampleTimes(result, dt);
  nlohmann::json robots = nlohmann::json::array();
  for (size_t r = 0; r < joint_names.size(); ++r) {
    nlohmann::json points = nlohmann::json::array();
    trajectory::JointState state;
    for (double t : r < result.trajectories.size() ? times : std::vector<double>{}) {
      result.trajectories[r].evaluate(t, state);
      points.push_back({{"t", t},
                        {"positions", toStd(state.positions)},
                        {"velocities", toStd(state.velocities)},
                        {"accelerations", toStd(state.accelerations)}});
    }
    const std::string name = r < result.robot_names.size() ? result.robot_names[r] : "robot" + std::to_string(r);
    nlohmann::json robot = {{"name", name}, {"joint_names", joint_names[r]}, {"points", std::move(points)}};
    if (r < result.trajectories.size()) robot["piecewise_polynomial"] = polynomialToJson(result.trajectories[r]);
    robots.push_back(std::move(robot));
  }
  return {{"scene", result.scene},
          {"problem", result.problem},
          {"strategy", result.report.strategy},
          {"profile", result.profile},
          {"status", planning::types::toString(result.status)},
          {"reason", result.reason},
          {"collision_type", collision::toString(result.collision_type)},
          {"robots", std::move(robots)},
          {"report", reportToJson(result.report)}};
}

std::vector<std::vector<std::string>> sceneJointNames(const scene::Scene& scene) {
  std::vector<std::vector<std::string>> names;
  for (const auto& robot : scene.robots()) names.push_back(robot.jointNames());
  return names;
}

nlohmann::json coverageToJson(const scene::Scene& scene) {
  nlohmann::json out = nlohmann::json::array();
  for (const scene::RobotCoverage& c : scene::certificateCoverage(scene)) {
    nlohmann::json links = nlohmann::json::array(), pairs = nlohmann::json::array();
    for (const auto& v : c.visual_only) links.push_back({{"link", v.link}, {"reason", v.reason}});
    for (const auto& p : c.allowed_pairs) pairs.push_back({{"a", p.a}, {"b", p.b}, {"reason", p.reason}});
    out.push_back({{"robot", c.robot}, {"visual_only", std::move(links)}, {"allowed_pairs", std::move(pairs)}});
  }
  return out;
}

nlohmann::json planToJson(const planning::types::PlanResult& result, const scene::Scene& scene, double dt) {
  if (!result.trajectories.empty() && result.trajectories.size() != scene.robots().size()) {
    throw Error(scene.source() + ": plan has " + std::to_string(result.trajectories.size()) + " trajectories for " +
                std::to_string(scene.robots().size()) + " robots");
  }
  nlohmann::json j = planToJson(result, sceneJointNames(scene), dt);
  nlohmann::json limits = nlohmann::json::object();
  for (const auto& robot : scene.robots()) {
    limits[robot.name] = {{"lower", toStd(robot.lower)},
                          {"upper", toStd(robot.upper)},
                          {"velocity", toStd(robot.velocity)},
                          {"acceleration", toStd(robot.acceleration)}};
  }
  j["report"]["joint_limits"] = std::move(limits);
  j["report"]["safety_distance_m"] = scene.safetyDistance();
  j["report"]["not_checked"] = coverageToJson(scene);
  if (result.trajectories.empty() || scene.robotCount() < 2) return j;

  const planning::types::DistanceSeries& series = result.distance_series;
  // Asked for but cut at the call's deadline: say so, or it would read as "not asked for".
  if (series.timed_out) j["report"]["min_distance_series_timed_out"] = true;
  if (series.empty()) return j;
  nlohmann::json ds = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (double d : series.distance_m) ds.push_back(finiteOrNull(d));
  for (const auto& p : series.pairs) pairs.push_back({p.first, p.second});
  j["report"]["min_distance_series"] = {{"t", series.t}, {"distance_m", std::move(ds)}, {"pairs", std::move(pairs)}};
  return j;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';  // RFC 4180: a quote inside a quoted field is doubled
    quoted += c;
  }
  return quoted + '"';
}

std::string planToCsv(const planning::types::PlanResult& result,
                      const std::vector<std::vector<std::string>>& joint_names, double dt) {
  checkNames(result, joint_names);
  std::ostringstream out;
  out.precision(12);
  out << "t";
  for (size_t r = 0; r < joint_names.size(); ++r) {
    const std::string name = r < result.robot_names.size() ? result.robot_names[r] : "robot" + std::to_string(r);
    for (const auto& j : joint_names[r]) out << "," << csvField(name + "/" + j);
  }
  out << "\n";
  trajectory::JointState state;
  for (double t : planning::types::planSampleTimes(result, dt)) {
    out << t;
    for (const auto& traj : result.trajectories) {
      traj.evaluate(t, state);
      for (Eigen::Index j = 0; j < state.positions.size(); ++j) out << "," << state.positions[j];
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace multiarm::io
