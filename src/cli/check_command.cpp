// multiarm check SCENE [--problem NAME]
//   Prints, for each problem (or the named one), whether its start and goal states are valid,
//   the sec. 4.1 collision type of the motion the planner executes (time adjustment's profiled
//   fixed paths, --profile), whether time adjustment can avoid it — decided by that motion's
//   collision map, with the angle rule's verdict and whether the two agree beside it — and which
//   robots' own straight paths touch the static scene (path_obstacle_hits).
//   Exit 0 when every start and goal is valid, 1 otherwise.
// multiarm check SCENE --trajectory FILE.json
//   Re-checks a trajectory (DESIGN.md JSON): joint position, velocity and acceleration limits,
//   continuity, the problem's start and goal, and collisions. When the file carries the exact
//   trajectory (robots[i].piecewise_polynomial) these are proved on the polynomials, collisions by
//   the planner's own certification (verify_exact.hpp), and the samples must match them; files
//   with samples only (written before) are checked at every sample and, between samples, with
//   the certified segment check. `certified_from` says which. A survey plan (a `survey` section,
//   `multiarm survey --out`) also has its stations checked: positions, heights, tilt and speed at
//   the trigger times. Exit 0 when all holds, 1 otherwise.
// Bad input (unreadable files, malformed JSON, wrong vector lengths): one line, exit 2.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/trajectory_check.hpp"
#include "multiarm/planning/time_adjustment/adjustability.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

namespace {

using nlohmann::ordered_json;

ordered_json distanceJson(double d) { return std::isfinite(d) ? ordered_json(d) : ordered_json(nullptr); }

ordered_json pairJson(const collision::CollisionWorld& world, const scene::BodyRef& a, const scene::BodyRef& b) {
  return ordered_json::array({world.bodyName(a), world.bodyName(b)});
}

// ---------------------------------------------------------------- problems

ordered_json stateJson(collision::CollisionWorld& world, const Eigen::VectorXd& q, bool& valid) {
  const collision::CollisionResult c = world.collide(q);
  const collision::DistanceResult d = world.distance(q);
  valid = c.valid();
  ordered_json j;
  j["valid"] = valid;
  j["colliding_pair"] = valid ? ordered_json(nullptr) : pairJson(world, c.first_a, c.first_b);
  j["robot_distance_m"] = distanceJson(d.robot_robot.distance);
  j["obstacle_distance_m"] = distanceJson(d.obstacle.distance);
  return j;
}

/// Per robot whose own straight joint path (alone with the static scene: the robot mask) touches
/// an obstacle or itself: {"robot", "colliding_pair", "s"} at the first such sample, s in [0, 1].
/// The planners give such a robot a single-arm detour (planning/fixed_paths.hpp).
ordered_json staticHits(collision::CollisionWorld& world, const std::vector<Eigen::VectorXd>& samples) {
  ordered_json hits = ordered_json::array();
  const scene::Scene& scene = world.scene();
  for (int r = 0; r < scene.robotCount(); ++r) {
    collision::CollisionRequest request;
    request.robot_robot = false;
    request.enforce_safety_distance = false;
    request.robots = std::uint64_t{1} << r;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const collision::CollisionResult c = world.collide(samples[k], request);
      if (!c.in_collision) continue;
      ordered_json h;
      h["robot"] = scene.robots()[static_cast<std::size_t>(r)].name;
      h["colliding_pair"] = pairJson(world, c.first_a, c.first_b);
      h["s"] = static_cast<double>(k) / static_cast<double>(samples.size() - 1);
      hits.push_back(h);
      break;
    }
  }
  return hits;
}

int checkProblems(const scene::Scene& scene, const std::optional<std::string>& only,
                  const planning::types::PlanOptions& options) {
  // Time adjustment may plan a single-arm detour with OMPL, whose messages would corrupt the JSON
  // on standard output; warnings and errors still show.
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  collision::CollisionWorld world(scene);
  std::vector<const scene::Problem*> problems;
  if (only) {
    problems.push_back(&scene.problem(*only));
  } else {
    for (const auto& p : scene.problems()) problems.push_back(&p);
  }
  bool all_valid = true;
  ordered_json out;
  out["scene"] = scene.name();
  out["problems"] = ordered_json::array();
  for (const scene::Problem* p : problems) {
    ordered_json j;
    j["name"] = p->name;
    bool start_ok = false, goal_ok = false;
    j["start"] = stateJson(world, p->start, start_ok);
    j["goal"] = stateJson(world, p->goal, goal_ok);
    all_valid = all_valid && start_ok && goal_ok;
    // The classification of plan(): the same profiled motion, the same maps.
    const planning::time_adjustment::TimeAdjustability ta =
        start_ok && goal_ok ? planning::time_adjustment::timeAdjustability(scene, *p, options)
                            : planning::time_adjustment::TimeAdjustability{};
    j["collision_type"] = collision::toString(ta.collision_type);
    j["time_adjustable"] = ta.time_adjustable;
    j["rule_time_adjustable"] = ta.rule_time_adjustable;
    j["rule_agrees_with_map"] = ta.rule_agrees;
    ordered_json adjust;
    adjust["solved"] = ta.solved;
    if (ta.solved) {
      adjust["method"] = ta.method;
      adjust["delay_s"] = ta.delay_s;
      adjust["makespan_s"] = ta.makespan_s;
    } else {
      adjust["reason"] = start_ok && goal_ok ? ta.reason : "start or goal invalid";
    }
    j["time_adjustment"] = adjust;
    j["path_obstacle_hits"] = staticHits(world, collision::synchronousSamples(scene, *p));
    out["problems"].push_back(j);
  }
  out["not_checked"] = io::coverageToJson(scene);
  std::cout << out.dump(2) << "\n";
  return all_valid ? 0 : 1;
}

// ---------------------------------------------------------------- trajectories

int checkTrajectory(const scene::Scene& scene, const std::string& file) {
  const ordered_json out = io::trajectoryCheckJson(scene, io::readAndParseJson(file), file);
  std::cout << out.dump(2) << "\n";
  return out["ok"].get<bool>() ? 0 : 1;
}

struct CheckArgs {
  std::string scene, problem, trajectory, profile;
};

int runCheck(const CheckArgs& a, const CLI::App& cmd) {
  if (a.scene.empty()) {
    throw Error("missing the scene file (usage: multiarm check SCENE [--problem NAME] | --trajectory FILE.json)");
  }
  const bool problem = cmd.count("--problem") > 0, trajectory = cmd.count("--trajectory") > 0;
  if (problem && trajectory) {
    throw Error("--problem and --trajectory exclude each other (a trajectory names its problem)");
  }
  const scene::Scene scene = scene::Scene::fromFile(a.scene);
  if (trajectory) return checkTrajectory(scene, a.trajectory);
  planning::types::PlanOptions options;
  options.profile = trajectory::parseProfileType(a.profile, "--profile");
  return checkProblems(scene, problem ? std::optional<std::string>(a.problem) : std::nullopt, options);
}

}  // namespace

Run addCheckCommand(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  a->profile = trajectory::profileTypeName(planning::types::PlanOptions{}.profile);
  CLI::App* cmd = app.add_subcommand(
      "check",
      "validity of a scene's problems, or re-check of a trajectory file (limits, continuity, certified collisions)");
  cmd->footer(
      "Problems: start/goal validity, the sec. 4.1 collision type of the profiled motion plan executes, "
      "time_adjustable from its collision map (rule_time_adjustable: the angle rule; rule_agrees_with_map), "
      "time adjustment's result and the robots whose own straight paths hit the static scene; exit 0 when every start and goal is valid, 1 otherwise. "
      "Trajectory: joint limits, continuity, the problem's start and goal, collisions certified between the "
      "samples; exit 0 when all holds, 1 when anything fails. Bad input: one line on stderr, exit 2.");
  cmd->add_option("SCENE", a->scene, "scene file (YAML)");
  cmd->add_option("--problem", a->problem, "check only this problem (default: every problem)");
  cmd->add_option("--profile", a->profile, "joint profile of the classified motion: 434, 353, five-cubic or spline")
      ->capture_default_str();
  cmd->add_option("--trajectory", a->trajectory,
                  "re-check this trajectory JSON instead (it names its problem; excludes --problem)");
  return [a, cmd] { return runCheck(*a, *cmd); };
}

}  // namespace multiarm::cli
