#include "multiarm/io/plan_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/scene/motion_horizon.hpp"

namespace multiarm::io {
namespace {

using nlohmann::json;

/// Field access that names the file, the key path and the value on failure.
class JsonReader {
 public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw Error(file_ + ": " + path + ": " + what);
  }
  static std::string shown(const json& j) {
    std::string s = j.dump();
    return s.size() > 40 ? s.substr(0, 37) + "..." : s;
  }
  const json& member(const json& object, const std::string& key, const std::string& path) const {
    if (!object.is_object()) fail(path, "expected an object, got " + shown(object));
    auto it = object.find(key);
    if (it == object.end()) fail(path + (path.empty() ? "" : ".") + key, "missing");
    return *it;
  }
  const std::string& string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, "expected a string, got " + shown(j));
    return j.get_ref<const std::string&>();
  }
  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "expected a number, got " + shown(j));
    const double x = j.get<double>();
    if (!std::isfinite(x)) fail(path, "expected a finite number, got " + formatValue(x));
    return x;
  }
  /// A vector of `to_robot.size()` numbers in the file's joint order, returned in robot order.
  Eigen::VectorXd vector(const json& j, const std::string& path, const std::vector<int>& to_robot) const {
    if (!j.is_array()) fail(path, "expected an array of numbers, got " + shown(j));
    if (j.size() != to_robot.size()) {
      fail(path,
           "expected " + std::to_string(to_robot.size()) + " numbers (one per joint), got " + std::to_string(j.size()));
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(to_robot.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v[to_robot[i]] = number(j[i], path + "[" + std::to_string(i) + "]");
    return v;
  }

 private:
  std::string file_;
};

/// joint_names: a permutation of the robot's joints; returns file index -> robot joint index.
std::vector<int> jointOrder(const JsonReader& r, const json& names, const scene::Robot& robot, const std::string& rp) {
  if (!names.is_array() || names.size() != static_cast<std::size_t>(robot.dof())) {
    r.fail(rp + ".joint_names", "expected the " + std::to_string(robot.dof()) + " joint names of robot '" + robot.name +
                                    "', got " + JsonReader::shown(names));
  }
  std::vector<int> to_robot(names.size(), -1);
  std::vector<bool> seen(names.size(), false);
  const auto& joints = robot.jointNames();
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string np = rp + ".joint_names[" + std::to_string(k) + "]";
    const std::string& name = r.string(names[k], np);
    const auto it = std::find(joints.begin(), joints.end(), name);
    if (it == joints.end()) r.fail(np, "'" + name + "' is not a joint of robot '" + robot.name + "'");
    const auto j = static_cast<std::size_t>(it - joints.begin());
    if (seen[j]) r.fail(np, "joint '" + *it + "' appears twice");
    seen[j] = true;
    to_robot[k] = static_cast<int>(j);
  }
  return to_robot;
}

/// `piecewise_polynomial` of one robot: knots and per-joint segment coefficients (file joint order),
/// returned with the joints in the robot's order.
trajectory::JointTrajectory readPolynomial(const JsonReader& r, const json& pp, const std::vector<int>& to_robot,
                                           const std::string& path) {
  const json& knots_json = r.member(pp, "knots", path);
  if (!knots_json.is_array() || knots_json.size() < 2) {
    r.fail(path + ".knots", "expected an array of at least 2 times, got " + JsonReader::shown(knots_json));
  }
  std::vector<double> knots;
  knots.reserve(knots_json.size());
  for (std::size_t k = 0; k < knots_json.size(); ++k) {
    const std::string kp = path + ".knots[" + std::to_string(k) + "]";
    const double t = r.number(knots_json[k], kp);
    if (std::abs(t) > scene::kDefaultMotionHorizon_s) {
      r.fail(kp, formatValue(t) + " s is beyond the motion horizon of " + formatValue(scene::kDefaultMotionHorizon_s) +
                     " s");
    }
    if (!knots.empty() && !(t > knots.back())) {
      r.fail(kp, formatValue(t) + " s does not follow " + formatValue(knots.back()) + " s (knots must increase)");
    }
    knots.push_back(t);
  }
  const std::size_t segments = knots.size() - 1;
  const json& joints = r.member(pp, "coefficients", path);
  if (!joints.is_array() || joints.size() != to_robot.size()) {
    r.fail(path + ".coefficients",
           "expected " + std::to_string(to_robot.size()) + " arrays (one per joint), got " + JsonReader::shown(joints));
  }
  std::vector<std::optional<trajectory::PiecewisePolynomial>> by_joint(to_robot.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const std::string jp = path + ".coefficients[" + std::to_string(j) + "]";
    if (!joints[j].is_array() || joints[j].size() != segments) {
      r.fail(jp, "expected " + std::to_string(segments) + " segments (one per knot interval), got " +
                     JsonReader::shown(joints[j]));
    }
    std::vector<Eigen::VectorXd> coefficients;
    coefficients.reserve(segments);
    for (std::size_t s = 0; s < segments; ++s) {
      const std::string sp = jp + "[" + std::to_string(s) + "]";
      const json& c = joints[j][s];
      if (!c.is_array() || c.empty() || c.size() > kMaxPlanPolynomialCoefficients) {
        r.fail(sp, "expected 1 to " + std::to_string(kMaxPlanPolynomialCoefficients) + " coefficients, got " +
                       JsonReader::shown(c));
      }
      Eigen::VectorXd v(static_cast<Eigen::Index>(c.size()));
      for (std::size_t k = 0; k < c.size(); ++k)
        v[static_cast<Eigen::Index>(k)] = r.number(c[k], sp + "[" + std::to_string(k) + "]");
      coefficients.push_back(std::move(v));
    }
    by_joint[static_cast<std::size_t>(to_robot[j])].emplace(knots, std::move(coefficients));
  }
  std::vector<trajectory::PiecewisePolynomial> ordered;
  ordered.reserve(by_joint.size());
  for (auto& p : by_joint) ordered.push_back(std::move(*p));
  return trajectory::JointTrajectory(std::move(ordered));
}

}  // namespace

PlanFile readPlanJson(const std::string& file, const scene::Scene& scene) {
  // Size, depth and duplicate keys are checked before the document is built (json_guard.hpp).
  return readPlanJson(readAndParseJson(file), file, scene);
}

PlanFile readPlanJson(const json& root, const std::string& file, const scene::Scene& scene) {
  const JsonReader r(file);
  if (!root.is_object()) r.fail("(root)", "expected an object, got " + JsonReader::shown(root));
  PlanFile out;
  // A plan made for another scene cannot be checked against this one (its problem names, robots
  // and obstacles may match by accident). The scene's name or its file's stem is accepted.
  if (auto it = root.find("scene"); it != root.end() && !it->is_null()) {
    const std::string& name = r.string(*it, "scene");
    const std::string stem = std::filesystem::path(scene.source()).stem().string();
    if (name != scene.name() && name != stem) {
      r.fail("scene", "the plan was made for scene '" + name + "', not for scene '" + scene.name() + "' (" +
                          scene.source() + ")");
    }
  }
  if (auto it = root.find("problem"); it != root.end() && !it->is_null()) {
    const std::string& problem = r.string(*it, "problem");
    if (!problem.empty()) out.problem = problem;
    if (out.problem && scene.problemIndex(*out.problem) < 0) {
      r.fail("problem",
             "'" + *out.problem + "' is not a problem of scene '" + scene.name() + "' (" + scene.source() + ")");
    }
  }
  if (auto it = root.find("status"); it != root.end() && it->is_string()) out.status = it->get<std::string>();
  if (auto it = root.find("profile"); it != root.end() && it->is_string()) out.profile = it->get<std::string>();
  const json& robots = r.member(root, "robots", "");
  if (!robots.is_array()) r.fail("robots", "expected an array, got " + JsonReader::shown(robots));
  out.trajectories.resize(static_cast<std::size_t>(scene.robotCount()));
  std::vector<bool> present(out.trajectories.size(), false);
  std::vector<std::optional<trajectory::JointTrajectory>> exact(out.trajectories.size());
  std::size_t with_polynomial = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string rp = "robots[" + std::to_string(i) + "]";
    const std::string& name = r.string(r.member(robots[i], "name", rp), rp + ".name");
    const int index = scene.robotIndex(name);
    if (index < 0) r.fail(rp + ".name", "robot '" + name + "' is not in scene '" + scene.name() + "'");
    if (present[static_cast<std::size_t>(index)]) r.fail(rp + ".name", "robot '" + name + "' appears twice");
    present[static_cast<std::size_t>(index)] = true;
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(index)];
    const std::vector<int> to_robot = jointOrder(r, r.member(robots[i], "joint_names", rp), robot, rp);

    const json& points = r.member(robots[i], "points", rp);
    if (points.is_array() && points.empty() && !out.status.empty() && out.status != "solved") {
      r.fail(rp + ".points", "empty: the plan's status is '" + out.status + "', there is no trajectory to check");
    }
    if (!points.is_array() || points.empty()) {
      r.fail(rp + ".points", "expected a non-empty array, got " + JsonReader::shown(points));
    }
    planning::certification::SampledTrajectory& s = out.trajectories[static_cast<std::size_t>(index)];
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::string pp = rp + ".points[" + std::to_string(k) + "]";
      const double t = r.number(r.member(points[k], "t", pp), pp + ".t");
      // A plan lasts at most the scene's motion horizon (scene/motion_horizon.hpp): 1e308 would
      // overflow the certification's bounds.
      if (std::abs(t) > scene::kDefaultMotionHorizon_s) {
        r.fail(pp + ".t", formatValue(t) + " s is beyond the motion horizon of " +
                              formatValue(scene::kDefaultMotionHorizon_s) + " s");
      }
      s.t.push_back(t);
      s.positions.push_back(r.vector(r.member(points[k], "positions", pp), pp + ".positions", to_robot));
      s.velocities.push_back(r.vector(r.member(points[k], "velocities", pp), pp + ".velocities", to_robot));
      s.accelerations.push_back(r.vector(r.member(points[k], "accelerations", pp), pp + ".accelerations", to_robot));
    }
    if (auto it = robots[i].find("piecewise_polynomial"); it != robots[i].end()) {
      exact[static_cast<std::size_t>(index)] = readPolynomial(r, *it, to_robot, rp + ".piecewise_polynomial");
      ++with_polynomial;
    }
  }
  for (std::size_t k = 0; k < present.size(); ++k) {
    if (!present[k]) {
      r.fail("robots", "robot '" + scene.robots()[k].name + "' of scene '" + scene.name() + "' has no trajectory");
    }
  }
  // All robots exact or none: a check of some robots' polynomials against others' samples would
  // prove neither.
  if (with_polynomial != 0 && with_polynomial != exact.size()) {
    for (std::size_t k = 0; k < exact.size(); ++k) {
      if (!exact[k]) {
        r.fail("robots", "robot '" + scene.robots()[k].name +
                             "' has no piecewise_polynomial while other robots have one (all or none)");
      }
    }
  }
  for (auto& e : exact) {
    if (e) out.exact.push_back(std::move(*e));
  }
  return out;
}

}  // namespace multiarm::io
