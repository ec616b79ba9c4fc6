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
// Progress goes to stderr. Exit 0 when the suite ran (whatever the plans' outcomes), 2 on bad input.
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

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <yaml-cpp/yaml.h>

#include "commands.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/comparison_table.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl_planners/path_modification_planner.hpp"
#include "multiarm/planning/ompl_planners/time_adjust_planner.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/scene/yaml_guard.hpp"
#include "values.hpp"

namespace multiarm::cli {
namespace {

namespace fs = std::filesystem;

/// What to run on one scene.
struct SuiteEntry {
  std::string scene_path;
  std::vector<std::string> problems;  ///< empty: all problems of the scene (none when random_problems > 0)
  int random_problems = 0;            ///< extra seeded random start/goal pairs
  std::uint32_t random_seed = 1;
};

struct Suite {
  std::vector<SuiteEntry> entries;
  std::vector<planning::Strategy> strategies{planning::Strategy::TimeAdjustment, planning::Strategy::PathModification,
                                             planning::Strategy::Reactive};
  // Not BITstar: OMPL 1.5's Benchmark polls its progress from another thread, which races.
  std::vector<std::string> planners{"RRTConnect", "PRM", "RRTstar", "KPIECE1"};
  int runs = 5;
  double time_limit_s = 5.0;
  int threads = 0;  ///< `--threads`: plan() runs of one row at once (each on one thread); 0: every core
};

void checkPlanners(const std::vector<std::string>& names, const std::string& what) {
  for (const auto& n : names) planning::checkPlannerName(n, what);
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
          suite.strategies.push_back(planning::parseStrategy(s.as<std::string>(), path + ": strategies"));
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
      const planning::ToolOrientation o = planning::toolOrientation(robot, q);
      if (o.tilt > robot.tool_tilt_tolerance) return false;
      if (!start) return true;
      const double from = planning::toolOrientation(robot, *start).heading;
      return std::abs(planning::headingChange(from, o.heading)) <= robot.tool_yaw_tolerance;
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

// One OMPL benchmark log for a problem: the strategies as OMPL planners beside the stock ones.
void runOmplBenchmark(const scene::Scene& scene, const scene::Problem& problem, const Suite& suite,
                      const std::string& experiment, const std::string& log_path) {
  auto si = planning::makeSpaceInformation(scene);
  const auto& space = planning::compositeSpace(*si);
  ompl::geometric::SimpleSetup ss(si);
  ompl::base::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  space.fromVector(problem.start, start.get());
  space.fromVector(problem.goal, goal.get());
  ss.setStartAndGoalStates(start, goal);

  ompl::tools::Benchmark bench(ss, experiment);
  for (auto strategy : suite.strategies) {
    if (strategy == planning::Strategy::TimeAdjustment) {
      planning::PlanOptions options;
      options.profile = trajectory::ProfileType::CubicSpline;
      bench.addPlanner(std::make_shared<planning::TimeAdjustPlanner>(si, scene, options));
    } else if (strategy == planning::Strategy::PathModification) {
      // The fixed paths every strategy starts from (single-arm detours where a profiled path hits
      // the static scene); the profiled paths when those cannot be made (the planner's own
      // repairs then face the obstacles too).
      planning::PlanOptions options;
      options.profile = trajectory::ProfileType::CubicSpline;
      options.time_limit_s = suite.time_limit_s;
      const planning::FixedPathsResult fixed =
          planning::fixedPaths(scene, problem, planning::fixedPathsRequest(options, scene.robotCount()));
      const auto paths = fixed.ok()
                             ? fixed.trajectories()
                             : planning::profiledTrajectories(scene, problem, trajectory::ProfileType::CubicSpline);
      planning::PathModificationOptions pm;
      pm.hold_joints = planning::revoluteJointIndices(scene);  // as planPathModification holds the wrists
      bench.addPlanner(std::make_shared<planning::PathModificationPlanner>(
          si, planning::sampleSynchronous(scene, paths, pm.path_samples), pm));
    }
  }
  for (const auto& name : suite.planners) bench.addPlanner(planning::makePlanner(si, name));

  int run_index = 0;
  // Each run gets its own seed (1, 2, ...), so the logs are reproducible.
  bench.setPreRunEvent(
      [&run_index](const ompl::base::PlannerPtr&) { ompl::RNG::setSeed(static_cast<std::uint32_t>(++run_index)); });
  ompl::tools::Benchmark::Request request;
  request.maxTime = suite.time_limit_s;
  request.maxMem = 4096.0;
  request.runCount = static_cast<unsigned>(suite.runs);
  request.displayProgress = false;
  request.saveConsoleOutput = false;  // OMPL's console capture garbles the log (TOOLCHAIN.md)
  request.simplify = true;
  bench.benchmark(request);
  if (!bench.saveResultsToFile(log_path.c_str())) throw Error(log_path + ": cannot write the OMPL benchmark log");
}

io::ComparisonRow compare(const scene::Scene& scene, const scene::Problem& problem, planning::Strategy strategy,
                          const Suite& suite, const std::string& label, std::vector<io::BenchmarkRun>& all_runs) {
  // The runs are independent plan() calls (each its own collision model; the OMPL seed is held
  // per call): they run side by side, one thread each, every run in its own slot.
  std::vector<io::BenchmarkRun> runs(static_cast<std::size_t>(suite.runs));
  parallelFor(suite.runs, resolveThreads(suite.threads), [&](int index, int) {
    const int run = index + 1;
    planning::PlanOptions options;
    options.strategy = strategy;
    options.profile = trajectory::ProfileType::CubicSpline;
    options.time_limit_s = suite.time_limit_s;
    options.seed = static_cast<std::uint32_t>(run);
    options.threads = 1;
    runs[static_cast<std::size_t>(index)] =
        io::benchmarkRun(label, planning::strategyName(strategy), run, planning::plan(scene, problem, options));
  });
  all_runs.insert(all_runs.end(), runs.begin(), runs.end());
  return io::summarizeRuns(runs);
}

struct BenchArgs {
  std::vector<std::string> scenes;
  std::string suite, problems, strategies, planners, out;
  int runs = 0;
  double time_limit_s = 0.0;
  long random_problems = 0;
  long long seed = 1;
  int threads = 0;
};

int runBench(const BenchArgs& a, const CLI::App& cmd) {
  // OMPL's informational messages would drown the summary; warnings and errors still show.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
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
      suite.strategies.push_back(planning::parseStrategy(name, "--strategies"));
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
  if (a.out == kStandardOutput) throw Error("--out: needs a directory, got '-' (the comparison goes to stdout anyway)");
  const std::string& out_dir = a.out;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error("--out: cannot create directory '" + out_dir + "': " + ec.message());

  // Load every scene first, so that bad input fails before hours of benchmarking.
  struct Job {
    std::shared_ptr<scene::Scene> scene;
    scene::Problem problem;
  };
  std::vector<Job> jobs;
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

  std::vector<io::ComparisonRow> rows;
  std::vector<io::BenchmarkRun> runs;
  int done = 0;
  for (const auto& job : jobs) {
    const std::string label = job.scene->name() + "/" + job.problem.name;
    const std::string experiment = job.scene->name() + "_" + job.problem.name;
    std::cerr << "bench: [" << ++done << "/" << jobs.size() << "] " << label << ": OMPL benchmark\n";
    runOmplBenchmark(*job.scene, job.problem, suite, experiment, (fs::path(out_dir) / (experiment + ".log")).string());
    for (auto strategy : suite.strategies) {
      std::cerr << "bench: [" << done << "/" << jobs.size() << "] " << label << ": " << planning::strategyName(strategy)
                << " x" << suite.runs << "\n";
      rows.push_back(compare(*job.scene, job.problem, strategy, suite, label, runs));
    }
  }
  const std::string markdown = io::comparisonMarkdown(rows, suite.runs, suite.time_limit_s);
  io::writeFileAtomically((fs::path(out_dir) / "comparison.csv").string(), io::comparisonCsv(rows));
  io::writeFileAtomically((fs::path(out_dir) / "comparison.md").string(), markdown);
  io::writeFileAtomically((fs::path(out_dir) / "runs.csv").string(), io::runsCsv(runs));
  std::cout << markdown;
  return 0;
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
      "runs.csv (one row per run). Options override the suite file. Progress goes to stderr.");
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
  cmd->add_option("--threads", a->threads,
                  "plan() runs at once (each on one thread; timings are then measured side by side: use 1 for "
                  "timings on a busy machine); 0: every core. The outcomes do not depend on it")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "output directory (created)")->required();
  return [a, cmd] { return runBench(*a, *cmd); };
}

}  // namespace multiarm::cli
