// multiarm bench SCENE... [--suite FILE.yaml] [--problems a,b] [--strategies s1,s2]
//   [--planners p1,p2] [--runs N] [--time-limit S] [--random-problems N] [--seed N] --out DIR
// Runs a benchmark suite and writes into DIR:
//   <scene>_<problem>.log  one OMPL benchmark log per scene/problem (ompl::tools::Benchmark) with
//                          the strategies as OMPL planners (TimeAdjustment, PathModification)
//                          and the stock planners side by side, on the composite space with the
//                          certified motion validator; `ompl_benchmark_statistics DIR/*.log -d
//                          DIR/results.db` turns them into a Planner Arena database;
//   comparison.csv / comparison.md  per problem and strategy (plan() runs with seeds 1..N):
//                          success rate, certified rate, median / 90th-percentile planning time,
//                          median makespan, tip path length, minimum clearance, peak acceleration
//                          over the limit, integrated squared jerk;
//   runs.csv               one row per plan() run.
// --shard i/n runs every n-th (problem × planner-or-strategy × run) cell from cell i with the
// unsharded run's seeds and writes shard.json too (bench_cells.cpp); `multiarm bench --merge
// DIR... --out DIR` merges shards 1..n (bench_merge.cpp). Progress goes to stderr: a bar with an
// ETA on a terminal, plain lines otherwise (bench_progress.cpp). Exit 0 when the suite ran (whatever the plans'
// outcomes), 2 on bad input.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <yaml-cpp/yaml.h>

#include "bench_suite.hpp"
#include "commands.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/scene/yaml_guard.hpp"
#include "values.hpp"

namespace multiarm::cli {
namespace {

namespace fs = std::filesystem;

void checkPlanners(const std::vector<std::string>& names, const std::string& what) {
  for (const auto& n : names) planning::ompl::checkPlannerName(n, what);
}

void checkRuns(long runs, const std::string& what) {
  if (runs < 1 || runs > 100000) throw Error(what + ": must be a positive count, got " + std::to_string(runs));
}

void checkTimeLimit(double t, const std::string& what) {
  if (!(t > 0.0) || !std::isfinite(t)) throw Error(what + ": must be positive, got " + formatValue(t));
}

// The suite file: `runs`, `time_limit`, `strategies`, `planners`, and `entries`, each with a
// `scene` (relative to the suite file) and optional `problems` and `random_problems:
// {count, seed}`. Unknown keys are errors, as in scene files.
Suite loadSuite(const std::string& path) {
  YAML::Node root;
  // The scene files' guard: size cap, directories and empty names named, duplicate keys, depth.
  const std::string text = scene::readYamlFile(path);
  scene::checkYaml(text, path);
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": malformed YAML: " + e.what());
  }
  if (!root.IsMap()) throw Error(path + ": a suite is a mapping");
  Suite suite;
  const fs::path base = fs::path(path).parent_path();
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "runs") {
        checkRuns(v.as<long>(), path + ": runs");
        suite.runs = v.as<int>();
      } else if (key == "time_limit") {
        checkTimeLimit(v.as<double>(), path + ": time_limit");
        suite.time_limit_s = v.as<double>();
      } else if (key == "strategies") {
        suite.strategies.clear();
        for (const auto& s : v)
          suite.strategies.push_back(planning::types::parseStrategy(s.as<std::string>(), path + ": strategies"));
      } else if (key == "planners") {
        suite.planners = v.as<std::vector<std::string>>();
        checkPlanners(suite.planners, path + ": planners");
      } else if (key == "entries") {
        int index = 0;
        for (const auto& e : v) {
          const std::string where = path + ": entries[" + std::to_string(index++) + "]";
          SuiteEntry entry;
          for (const auto& ekv : e) {
            const std::string ekey = ekv.first.as<std::string>();
            if (ekey == "scene") {
              entry.scene_path = (base / ekv.second.as<std::string>()).lexically_normal().string();
            } else if (ekey == "problems") {
              entry.problems = ekv.second.as<std::vector<std::string>>();
            } else if (ekey == "random_problems") {
              for (const auto& rkv : ekv.second) {
                const std::string rkey = rkv.first.as<std::string>();
                if (rkey == "count") {
                  entry.random_problems = rkv.second.as<int>();
                  if (entry.random_problems < 0) throw Error(where + ".random_problems.count: must be >= 0");
                } else if (rkey == "seed") {
                  entry.random_seed = rkv.second.as<std::uint32_t>();
                } else {
                  throw Error(where + ".random_problems: unknown key '" + rkey + "'");
                }
              }
            } else {
              throw Error(where + ": unknown key '" + ekey + "'");
            }
          }
          if (entry.scene_path.empty()) throw Error(where + ": missing key 'scene'");
          suite.entries.push_back(std::move(entry));
        }
      } else {
        throw Error(path + ": unknown key '" + key + "'");
      }
    } catch (const YAML::Exception& e) {
      throw Error(path + ": " + key + ": wrong type (" + e.what() + ")");
    }
  }
  if (suite.entries.empty()) throw Error(path + ": entries: the suite names no scene");
  return suite;
}

// Seeded random problems: uniformly random prismatic positions, wrists within ±0.3 rad of
// their home (antennas roughly pointing down, as in scanning), both start and goal valid. A
// robot with a tool orientation tolerance (issue 15) has its wrist angles halved until its tool
// is within the tilt tolerance and, at the goal, within the yaw tolerance of the start's heading
// (a pair that breaks it has no solution by definition, and would say nothing about planning).
std::vector<scene::Problem> randomProblems(const scene::Scene& scene, int count, std::uint32_t seed) {
  std::vector<scene::Problem> problems;
  if (count == 0) return problems;
  collision::CollisionWorld world(scene);
  std::mt19937 rng(seed);
  const auto holdTool = [&](const scene::Robot& robot, Eigen::Ref<Eigen::VectorXd> q, const Eigen::VectorXd* start) {
    if (!std::isfinite(robot.tool_tilt_tolerance) && !std::isfinite(robot.tool_yaw_tolerance)) return;
    const auto within = [&] {
      const planning::types::ToolOrientation o = planning::types::toolOrientation(robot, q);
      if (o.tilt > robot.tool_tilt_tolerance) return false;
      if (!start) return true;
      const double from = planning::types::toolOrientation(robot, *start).heading;
      return std::abs(planning::types::headingChange(from, o.heading)) <= robot.tool_yaw_tolerance;
    };
    for (int halving = 0; halving < 40 && !within(); ++halving) {
      for (int j = 0; j < robot.dof(); ++j) {
        if (!robot.chain.dofJoints()[static_cast<size_t>(j)].prismatic) q[j] *= 0.5;
      }
    }
  };
  auto sample = [&](const Eigen::VectorXd* start) {
    Eigen::VectorXd q(scene.totalDof());
    int offset = 0;
    for (const auto& robot : scene.robots()) {
      // The scene's limits: they may narrow the URDF's (e.g. a gantry mounted crosswise).
      for (int j = 0; j < robot.dof(); ++j) {
        double lo = robot.lower[j], hi = robot.upper[j];
        if (!robot.chain.dofJoints()[static_cast<size_t>(j)].prismatic) {
          lo = std::max(lo, -0.3);
          hi = std::min(hi, 0.3);
        }
        q[offset + j] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      const Eigen::VectorXd robot_start =
          start ? Eigen::VectorXd(start->segment(offset, robot.dof())) : Eigen::VectorXd();
      holdTool(robot, q.segment(offset, robot.dof()), start ? &robot_start : nullptr);
      offset += robot.dof();
    }
    return q;
  };
  // The default request enforces the safety distance between robots too.
  auto valid = [&](const Eigen::VectorXd& q) { return world.collide(q).valid(); };
  for (int i = 0; i < count; ++i) {
    scene::Problem p;
    char name[32];
    std::snprintf(name, sizeof name, "random_%02d", i);
    p.name = name;
    p.description = "seeded random start/goal pair";
    for (int attempt = 0;; ++attempt) {
      if (attempt > 10000) throw Error(scene.source() + ": could not sample a valid random start/goal pair");
      p.start = sample(nullptr);
      if (valid(p.start)) break;
    }
    for (int attempt = 0;; ++attempt) {
      if (attempt > 10000) throw Error(scene.source() + ": could not sample a valid random start/goal pair");
      p.goal = sample(&p.start);
      if (valid(p.goal)) break;
    }
    int offset = 0;
    for (const auto& robot : scene.robots()) {
      scene::ArmTask task;
      task.start = p.start.segment(offset, robot.dof());
      task.goal = p.goal.segment(offset, robot.dof());
      p.arms.push_back(task);
      offset += robot.dof();
    }
    problems.push_back(std::move(p));
  }
  return problems;
}

struct BenchArgs {
  std::vector<std::string> scenes, merge;
  std::string suite, problems, strategies, planners, out, shard;
  int runs = 0;
  double time_limit_s = 0.0;
  long random_problems = 0;
  long long seed = 1;
  int threads = 0;
};

int runBench(const BenchArgs& a, const CLI::App& cmd) {
  // OMPL's informational messages would drown the summary; warnings and errors still show.
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  if (a.out == kStandardOutput) throw Error("--out: needs a directory, got '-' (the comparison goes to stdout anyway)");
  if (cmd.count("--merge")) {
    for (const char* other : {"SCENE", "--suite", "--problems", "--strategies", "--planners", "--runs", "--time-limit",
                              "--random-problems", "--seed", "--shard"}) {
      if (cmd.count(other))
        throw Error(std::string("--merge: merges finished shards, ") + other +
                    " does not apply (the shards name their campaign)");
    }
    return runBenchMerge(a.merge, a.out);
  }
  const io::Shard shard = cmd.count("--shard") ? io::parseShard(a.shard, "--shard") : io::Shard{};
  Suite suite;
  if (cmd.count("--suite")) suite = loadSuite(a.suite);
  const std::vector<std::string> problems = splitList(a.problems);
  if (a.random_problems < 0) throw Error("--random-problems: must be >= 0, got " + std::to_string(a.random_problems));
  if (a.seed < 0 || a.seed > 0xffffffffLL)
    throw Error("--seed: must be in [0, 4294967295], got " + std::to_string(a.seed));
  for (const auto& path : a.scenes) {
    suite.entries.push_back({path, problems, static_cast<int>(a.random_problems), static_cast<std::uint32_t>(a.seed)});
  }
  if (suite.entries.empty()) {
    throw Error("expected at least one SCENE or --suite FILE (usage: multiarm bench SCENE... --out DIR; see --help)");
  }
  if (cmd.count("--strategies")) {
    suite.strategies.clear();
    for (const auto& name : splitList(a.strategies))
      suite.strategies.push_back(planning::types::parseStrategy(name, "--strategies"));
  }
  if (cmd.count("--planners")) {
    suite.planners = splitList(a.planners);
    checkPlanners(suite.planners, "--planners");
  }
  if (cmd.count("--runs")) {
    checkRuns(a.runs, "--runs");
    suite.runs = a.runs;
  }
  suite.threads = threadsOption(a.threads);
  if (cmd.count("--time-limit")) {
    checkTimeLimit(a.time_limit_s, "--time-limit");
    suite.time_limit_s = a.time_limit_s;
  }
  const std::string& out_dir = a.out;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error("--out: cannot create directory '" + out_dir + "': " + ec.message());

  // Load every scene first, so that bad input fails before hours of benchmarking.
  std::vector<BenchJob> jobs;
  for (const auto& entry : suite.entries) {
    auto scene = std::make_shared<scene::Scene>(scene::Scene::fromFile(entry.scene_path));
    // No `problems`: all of the scene's, unless the entry asks for random problems only.
    if (entry.problems.empty() && entry.random_problems == 0) {
      for (const auto& p : scene->problems()) jobs.push_back({scene, p});
    } else {
      for (const auto& name : entry.problems) {
        const int index = scene->problemIndex(name);
        if (index < 0) throw Error(entry.scene_path + ": problems: no problem named '" + name + "'");
        jobs.push_back({scene, scene->problems()[static_cast<size_t>(index)]});
      }
    }
    for (auto& p : randomProblems(*scene, entry.random_problems, entry.random_seed))
      jobs.push_back({scene, std::move(p)});
  }
  return runBenchCells(jobs, suite, shard, out_dir, cmd.count("--shard") > 0);
}

}  // namespace

Run addBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  const Suite defaults;
  a->runs = defaults.runs;
  a->time_limit_s = defaults.time_limit_s;
  CLI::App* cmd =
      app.add_subcommand("bench", "benchmark suites: OMPL logs (Planner Arena) and the strategy comparison table");
  cmd->footer(
      "Writes into DIR one OMPL benchmark log per scene/problem (<scene>_<problem>.log: the strategies as OMPL "
      "planners beside the stock ones; ompl_benchmark_statistics DIR/*.log -d DIR/results.db makes a Planner Arena "
      "database), comparison.csv / comparison.md (per problem and strategy over plan() runs with seeds 1..N) and "
      "runs.csv (one row per run). Options override the suite file. Progress goes to stderr (a bar with an ETA on "
      "a terminal). --shard i/n runs 1/n of the cells; --merge DIR... --out DIR merges the shards.");
  cmd->add_option("SCENE", a->scenes, "scene files (YAML), added to the suite's entries");
  cmd->add_option("--suite", a->suite, "suite file (YAML: runs, time_limit, strategies, planners, entries)");
  cmd->add_option("--problems", a->problems, "problems of the SCENEs, comma-separated (default: all)");
  cmd->add_option("--strategies", a->strategies, "comma-separated (default: time-adjust,path-modify,reactive)");
  cmd->add_option("--planners", a->planners,
                  "stock OMPL planners, comma-separated (default: RRTConnect,PRM,RRTstar,KPIECE1)");
  cmd->add_option("--runs", a->runs, "runs per problem and strategy (seeds 1..N)")->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit_s, "budget of each run [s]")->capture_default_str();
  cmd->add_option("--random-problems", a->random_problems, "extra seeded random start/goal pairs per SCENE")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the random problems")->capture_default_str();
  cmd->add_option("--shard", a->shard,
                  "run shard i of n (i/n, 1-based): every n-th (problem x planner-or-strategy x run) cell from cell "
                  "i, with the unsharded run's seeds; writes shard.json for --merge");
  cmd->add_option("--merge", a->merge,
                  "merge the --out directories of shards 1..n of one campaign into --out: comparison.csv/.md, "
                  "runs.csv, one OMPL log per problem and results.db (ompl_benchmark_statistics)")
      ->expected(1, -1);
  cmd->add_option("--threads", a->threads,
                  "plan() runs at once (each on one thread; timings are then measured side by side: use 1 for "
                  "timings on a busy machine); 0: every core. The outcomes do not depend on it")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output directory (created)")->required();
  return [a, cmd] { return runBench(*a, *cmd); };
}

}  // namespace multiarm::cli
