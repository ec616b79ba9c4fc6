#include "problem_loader.hpp"

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "multiarm/scene/scene.hpp"
#include "tip_path_loader.hpp"

namespace multiarm::scene {
namespace {

constexpr double kLimitTolerance = 1e-9;  // joint values this far outside a limit still count as inside

/// A map robot name -> joint vector; every robot present unless `partial`.
std::vector<std::optional<Eigen::VectorXd>> perRobot(const YamlReader& y, const Scene& scene, const YAML::Node& n,
                                                     const std::string& path, bool partial, bool check_limits) {
  if (!n.IsMap()) y.fail(path, "must be a map from robot name to joint vector", "", n);
  std::vector<std::optional<Eigen::VectorXd>> out(scene.robots().size());
  for (const auto& kv : n) {
    const std::string rn = kv.first.as<std::string>();
    const int r = scene.robotIndex(rn);
    if (r < 0) y.fail(y.join(path, rn), "unknown key: not a robot of this scene", y.quote(rn), kv.first);
    const Robot& robot = scene.robots()[r];
    const std::string rp = y.join(path, rn);
    Eigen::VectorXd v = y.vector(kv.second, rp, robot.dof());
    if (check_limits) {
      for (int j = 0; j < robot.dof(); ++j) {
        if (v[j] < robot.lower[j] - kLimitTolerance || v[j] > robot.upper[j] + kLimitTolerance) {
          y.fail(rp + "[" + std::to_string(j) + "]",
                 "outside the limits [" + formatValue(robot.lower[j]) + ", " + formatValue(robot.upper[j]) +
                     "] of joint " + y.quote(robot.name + "/" + robot.jointNames()[j]),
                 formatValue(v[j]), kv.second[j]);
        }
      }
    }
    out[r] = std::move(v);
  }
  if (!partial) {
    for (size_t r = 0; r < out.size(); ++r) {
      if (!out[r]) y.fail(y.join(path, scene.robots()[r].name), "missing: every robot needs one", "", n);
    }
  }
  return out;
}

}  // namespace

Problem loadProblem(const YamlReader& y, const Scene& scene, const YAML::Node& n, const std::string& path) {
  y.checkKeys(n, path, {"name", "description", "start", "goal", "lift_off", "set_down", "durations", "tip_path"});
  Problem p;
  p.name = y.str(y.require(n, path, "name"), path + ".name");
  if (n["description"]) p.description = y.str(n["description"], path + ".description");
  const size_t count = scene.robots().size();
  // A robot given by a tip_path takes its start and goal from it (tip_path.hpp).
  std::vector<std::optional<TipPath>> tips(count);
  if (n["tip_path"]) tips = loadTipPaths(y, scene, n["tip_path"], path + ".tip_path", p.name);
  const auto given = [&](const char* key) {
    return n[key] ? perRobot(y, scene, n[key], path + "." + key, true, true)
                  : std::vector<std::optional<Eigen::VectorXd>>(count);
  };
  const auto start = given("start");
  const auto goal = given("goal");
  const auto lift = given("lift_off");
  const auto set = given("set_down");
  std::vector<std::optional<std::array<double, 3>>> durations(count);
  if (const YAML::Node d = n["durations"]) {
    const std::string dp = path + ".durations";
    if (!d.IsMap()) y.fail(dp, "must be a map from robot name to three segment durations [s]", "", d);
    for (const auto& kv : d) {
      const std::string rn = kv.first.as<std::string>();
      const int r = scene.robotIndex(rn);
      if (r < 0) y.fail(y.join(dp, rn), "unknown key: not a robot of this scene", y.quote(rn), kv.first);
      const Eigen::VectorXd v = y.vector(kv.second, y.join(dp, rn), 3);
      for (int i = 0; i < 3; ++i) {
        if (!(v[i] > 0.0))
          y.fail(y.join(dp, rn) + "[" + std::to_string(i) + "]", "must be positive", formatValue(v[i]), kv.second[i]);
      }
      durations[r] = std::array<double, 3>{v[0], v[1], v[2]};
    }
  }
  for (size_t r = 0; r < count; ++r) {
    const std::string& rn = scene.robots()[r].name;
    if (tips[r]) {  // the tip path is the whole motion
      for (const auto& [key, given] : {std::pair<const char*, bool>{"start", start[r].has_value()},
                                       {"goal", goal[r].has_value()},
                                       {"lift_off", lift[r].has_value()},
                                       {"set_down", set[r].has_value()},
                                       {"durations", durations[r].has_value()}}) {
        if (given) {
          y.fail(path + "." + key + "." + rn,
                 "robot " + y.quote(rn) + " follows a tip_path, which gives its motion: leave " + key + " out", "",
                 n[key][rn]);
        }
      }
      ArmTask task;
      task.start = tips[r]->start;
      task.goal = tips[r]->goal;
      task.tip_path = std::move(tips[r]);
      p.arms.push_back(std::move(task));
      continue;
    }
    if (!start[r] || !goal[r]) {
      y.fail(path + (start[r] ? ".goal." : ".start.") + rn, "missing: every robot needs one (or a tip_path)", "", n);
    }
    if (lift[r].has_value() != set[r].has_value()) {
      y.fail(path + (lift[r] ? ".set_down." : ".lift_off.") + rn,
             "missing: lift_off and set_down are given together (the four knots of sec. 3.2)", "", n);
    }
    if (durations[r] && !lift[r]) {
      y.fail(path + ".durations." + rn, "three segment durations need both lift_off and set_down", "", n["durations"]);
    }
    ArmTask task;
    task.start = *start[r];
    task.goal = *goal[r];
    task.lift_off = lift[r];
    task.set_down = set[r];
    task.durations = durations[r];
    p.arms.push_back(std::move(task));
  }
  std::vector<Eigen::VectorXd> s, g;
  for (const auto& a : p.arms) {
    s.push_back(a.start);
    g.push_back(a.goal);
  }
  p.start = scene.compose(s);
  p.goal = scene.compose(g);
  return p;
}

}  // namespace multiarm::scene
