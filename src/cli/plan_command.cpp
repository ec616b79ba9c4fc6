// multiarm plan SCENE [--problem NAME] [--strategy auto|time-adjust|path-modify|reactive]
//   [--profile 434|353|five-cubic|spline|time-optimal] [--schedule best|delay|space-time] [--planner NAME]
//   [--time-limit S] [--seed N] [--dt S] [--out FILE.json] [--csv FILE.csv] [--collision-map FILE.json|.png]
//   [--write-unsolved [--force]]
// Plans one problem of a scene (default: its first), prints a short human summary, and writes
// the trajectory in the DESIGN.md JSON format and/or CSV (each file written whole: temporary
// file, then rename; `-` writes to standard output, and the summary then goes to stderr).
// Outputs are checked before planning (writable, regular, not an input) and written only when
// all of them can be; an unsolved plan only with --write-unsolved, over a solved one only with
// --force; the collision map also when no plan is found.
// Exit 0 when solved, 1 when not (no_solution / failed), 2 on bad input.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ompl/util/Console.h>

#include "collision_map_output.hpp"
#include "commands.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"
#include "output_files.hpp"
#include "values.hpp"

namespace multiarm::cli {
namespace {

namespace fs = std::filesystem;

/// Sample period of the written trajectory [s].
constexpr double kDefaultSamplePeriod = 0.01;

struct PlanArgs {
  std::string scene, problem, strategy, profile, planner, schedule, path_timing = "smooth";
  double time_limit_s = 0.0, dt = kDefaultSamplePeriod, trigger_distance = 0.0,
         blend_tolerance = planning::types::kDefaultBlendTolerance;
  planning::types::LimitScaling scaling;
  long long seed = 0;
  int threads = 0;
  std::optional<std::string> out, csv, collision_map;  // given (even as '') or not
  bool write_unsolved = false, force = false;
};

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : "nan";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

// The map of the plan that was made (time adjustment's, kept in the result), else the fixed
// paths' map computed once (path modification makes none). Returns the image bytes and which map.
std::pair<std::string, std::string> collisionMap(const scene::Scene& scene, const scene::Problem& problem,
                                                 const planning::types::PlanOptions& options,
                                                 const planning::types::PlanResult& result, const std::string& path) {
  if (result.coordination) {
    for (const auto& step : *result.coordination) {
      if (step.map) {
        return {collisionMapBytes(scene, step, path), "the time-adjustment map of this plan (" +
                                                          scene.robots()[step.robot].name + " against " +
                                                          scene.robots()[step.fixed.front()].name + ")"};
      }
    }
  }
  const std::optional<planning::time_adjustment::CoordinationStep> step =
      planning::time_adjustment::fixedPathCollisionMap(scene, problem, options);
  if (!step) {
    throw Error("--collision-map: problem '" + problem.name + "' has no collision map (fewer than two robots)");
  }
  return {collisionMapBytes(scene, *step, path), "the fixed paths' map (" + scene.robots()[step->robot].name +
                                                     " against " + scene.robots()[step->fixed.front()].name +
                                                     "; this plan made none)"};
}

/// Before planning: every output can be written, none is an input, no two are the same file, and
/// the collision map has a known format and a map to show. A bad output is found here, before
/// anything is planned or written (exit 2, nothing touched).
void checkOutputs(const PlanArgs& a, const scene::Scene& scene) {
  checkOutputFiles({{"--out", a.out}, {"--csv", a.csv}, {"--collision-map", a.collision_map}}, scene);
  if (a.collision_map) {
    const std::string& m = *a.collision_map;
    checkCollisionMapPath(m);
    if (scene.robotCount() < 2) {
      throw Error("--collision-map: scene '" + scene.name() + "' has " + std::to_string(scene.robotCount()) +
                  " robot; a collision map needs two");
    }
  }
}

/// Whether the file at @p path holds a solved plan (JSON: "status": "solved"; CSV: any row
/// after the header): an unsolved run does not replace it without --force.
bool holdsSolvedPlan(const std::string& path, bool csv) {
  std::error_code ec;
  if (path == kStandardOutput || !fs::is_regular_file(io::outputTarget(path), ec)) return false;
  if (csv) {
    std::ifstream in(path);
    std::string header, row;
    return std::getline(in, header) && std::getline(in, row) && !row.empty();
  }
  try {
    const nlohmann::json j = io::readAndParseJson(path);
    return j.is_object() && j.value("status", std::string()) == "solved";
  } catch (const Error&) {
    return false;  // not a plan file
  }
}

planning::types::PlanOptions planOptions(const PlanArgs& a) {
  planning::types::PlanOptions options;
  options.strategy = planning::types::parseStrategy(a.strategy, "--strategy");
  options.profile = trajectory::parseProfileType(a.profile, "--profile");
  options.planner = a.planner;
  options.time_adjustment.schedule = planning::types::parseScheduleMethod(a.schedule, "--schedule");
  if (!(a.trigger_distance >= 0.0) || !std::isfinite(a.trigger_distance)) {
    throw Error("--trigger-distance: must be a distance >= 0 [m], got " + formatValue(a.trigger_distance));
  }
  options.reactive_trigger_distance_m = a.trigger_distance;
  if (!(a.blend_tolerance >= 0.0) || !std::isfinite(a.blend_tolerance)) {
    throw Error("--blend-tolerance: must be 0 or a distance > 0 [joint units], got " + formatValue(a.blend_tolerance));
  }
  options.blend_tolerance = a.blend_tolerance;
  if (a.path_timing != "smooth" && a.path_timing != "time-optimal")
    throw Error("--path-timing: must be smooth or time-optimal, got '" + a.path_timing + "'");
  options.smooth_path_timing = a.path_timing == "smooth";
  for (const auto& [name, value] : {std::pair<const char*, double>{"--velocity-scaling", a.scaling.velocity},
                                    {"--acceleration-scaling", a.scaling.acceleration},
                                    {"--jerk-scaling", a.scaling.jerk}}) {
    if (!(value > 0.0 && value <= 1.0)) {
      throw Error(std::string(name) + ": must be a fraction of the limits in (0, 1], got " + formatValue(value));
    }
  }
  options.path_modification_scaling = a.scaling;
  planning::ompl::checkPlannerName(options.planner, "--planner");
  options.keep_collision_map = a.collision_map.has_value();
  if (a.out) options.distance_series_dt_s = a.dt;
  options.time_limit_s = a.time_limit_s;
  if (!(options.time_limit_s > 0.0) || !std::isfinite(options.time_limit_s)) {
    throw Error("--time-limit: must be positive, got " + formatValue(options.time_limit_s));
  }
  if (a.seed < 0 || a.seed > 0xffffffffLL) {
    throw Error("--seed: must be in [0, 4294967295], got " + std::to_string(a.seed));
  }
  options.seed = static_cast<std::uint32_t>(a.seed);
  options.threads = threadsOption(a.threads);
  return options;
}

void printSummary(const planning::types::PlanResult& result, std::ostream& out) {
  const auto& r = result.report;
  out << "scene " << result.scene << ", problem " << result.problem << ": " << planning::types::toString(result.status)
      << "\n";
  if (!result.reason.empty()) out << "  reason: " << result.reason << "\n";
  out << "  strategy:       " << r.strategy << (r.method.empty() ? "" : " (" + r.method + ")") << "\n"
      << "  collision type: " << collision::toString(result.collision_type) << "\n"
      << "  profile used:   " << r.profile_used << "\n";
  if (!r.profile_fallback_reason.empty()) out << "  profile fallback: " << r.profile_fallback_reason << "\n";
  if (result.solved()) {
    out << "  makespan:       " << fixed(r.makespan_s, 3) << " s\n"
        << "  min clearance:  " << fixed(r.min_clearance_m, 4) << " m beyond the safety distance\n";
  }
  out << "  planning time:  " << fixed(r.planning_time_s * 1e3, 2) << " ms, " << r.collision_checks
      << " collision checks\n";
  if (result.distance_series.timed_out) {
    out << "  distance series: not recorded (the time limit was reached; the plan is kept)\n";
  }
  const planning::types::PlanStatistics& st = r.statistics;
  out << "  built:          " << st.fixed_path_builds << " fixed-path build(s), " << st.collision_models_built
      << " collision model(s), " << st.time_adjustment_runs << " time-adjustment run(s)\n";
}

int runPlan(const PlanArgs& a) {
  // OMPL's informational messages would drown the summary; warnings and errors still show.
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  if (a.scene.empty()) throw Error("expected one SCENE argument (usage: multiarm plan SCENE [OPTIONS]; see --help)");
  if (a.out == kStandardOutput && a.csv == kStandardOutput) {
    throw Error("--out - and --csv -: only one of them can go to standard output");
  }
  if (a.collision_map == kStandardOutput) throw Error("--collision-map: needs a file name, got '-'");
  const scene::Scene scene = scene::Scene::fromFile(a.scene);
  if (scene.problems().empty()) throw Error(scene.source() + ": problems: the scene has no problem to plan");
  if (!(a.dt > 0.0) || !std::isfinite(a.dt)) throw Error("--dt: must be positive, got " + formatValue(a.dt));
  const planning::types::PlanOptions options = planOptions(a);
  checkOutputs(a, scene);

  const std::string problem_name = a.problem.empty() ? scene.problems().front().name : a.problem;
  const planning::types::PlanResult result = planning::plan(scene, problem_name, options);
  const bool to_stdout = a.out == kStandardOutput || a.csv == kStandardOutput;
  std::ostream& log = to_stdout ? std::cerr : std::cout;

  // Every output's contents first, then the writes: a failure while building one (a sample cap,
  // a missing map) leaves every file as it was. An unsolved plan is written only when asked,
  // and never over a solved one without --force; the collision map is written either way.
  // The output files reuse what planning recorded: these counters show what they cost.
  const long runs_before = planning::time_adjustment::timeAdjustmentRuns(),
             models_before = collision::collisionModelsBuilt();
  std::vector<std::pair<std::string, std::string>> writes;  // path, contents
  const bool write_plan = result.solved() || a.write_unsolved;
  std::vector<std::string> kept;
  if (a.out && write_plan) {
    if (!result.solved() && !a.force && holdsSolvedPlan(*a.out, false)) {
      kept.push_back(*a.out);
    } else {
      writes.emplace_back(*a.out, io::planToJson(result, scene, a.dt).dump(1) + "\n");
    }
  }
  if (a.csv && write_plan) {
    if (!result.solved() && !a.force && holdsSolvedPlan(*a.csv, true)) {
      kept.push_back(*a.csv);
    } else {
      writes.emplace_back(*a.csv, io::planToCsv(result, io::sceneJointNames(scene), a.dt));
    }
  }
  std::string map_note;
  if (a.collision_map) {
    auto [bytes, note] = collisionMap(scene, scene.problem(problem_name), options, result, *a.collision_map);
    writes.emplace_back(*a.collision_map, std::move(bytes));
    map_note = std::move(note);
  }
  for (const auto& [path, contents] : writes) writeOutput(path, contents);
  const long output_runs = planning::time_adjustment::timeAdjustmentRuns() - runs_before;
  const long output_models = collision::collisionModelsBuilt() - models_before;

  printSummary(result, log);
  if (!map_note.empty()) log << "  collision map:  " << *a.collision_map << ": " << map_note << "\n";
  if (a.out || a.csv || a.collision_map) {
    log << "  output files:   " << output_runs << " more time-adjustment run(s), " << output_models
        << " more collision model(s)\n";
  }
  if (!result.solved() && (a.out || a.csv)) {
    if (!write_plan) {
      log << "  not written:    " << (a.out ? *a.out + " " : "") << (a.csv ? *a.csv + " " : "")
          << "(the plan is not solved; --write-unsolved writes it)\n";
    }
    for (const auto& path : kept) {
      log << "  not written:    " << path << " (it holds a solved plan; --force replaces it)\n";
    }
  }
  return result.solved() ? 0 : 1;
}

}  // namespace

Run addPlanCommand(CLI::App& app) {
  // The library's defaults are the command's: one PlanOptions.
  const planning::types::PlanOptions defaults;
  auto a = std::make_shared<PlanArgs>();
  a->strategy = planning::types::strategyName(defaults.strategy);
  a->profile = trajectory::profileTypeName(defaults.profile);
  a->planner = defaults.planner;
  a->schedule = planning::types::scheduleMethodName(defaults.time_adjustment.schedule);
  a->time_limit_s = defaults.time_limit_s;
  a->seed = defaults.seed;

  CLI::App* cmd = app.add_subcommand("plan", "plan collision-free trajectories for a scene's problem (JSON/CSV out)");
  cmd->footer(
      "Prints a summary (status, strategy, collision type, makespan, clearance, planning time). Exit 0 when "
      "solved, 1 when not (no_solution / failed, with the reason), 2 on bad input.");
  cmd->add_option("SCENE", a->scene, "scene file (YAML)");
  cmd->add_option("--problem", a->problem, "a named problem of the scene (default: its first problem)");
  cmd->add_option("--strategy", a->strategy,
                  "auto (time adjustment first, path modification when timing alone cannot help), time-adjust, "
                  "path-modify or reactive")
      ->capture_default_str();
  cmd->add_option("--profile", a->profile,
                  "joint profile that joins the knots and smooths plans: 434, 353, "
                  "five-cubic or spline")
      ->capture_default_str();
  cmd->add_option("--schedule", a->schedule,
                  "time adjustment's schedule on the collision map: best (the shorter of the two), delay (one "
                  "robot starts later) or space-time (robots may wait or slow down along the way)")
      ->capture_default_str();
  cmd->add_option("--trigger-distance", a->trigger_distance,
                  "reactive strategy: the minimum distance of thesis sec. 4.3 below which robot 2 deviates [m]; "
                  "0: the scene's reactive.trigger_distance, else safety distance + the robots' stopping distance")
      ->capture_default_str();
  cmd->add_option("--blend-tolerance", a->blend_tolerance,
                  "path modification: corners of the repaired path are blended within this distance of it [m or "
                  "rad, composite space] and timed (--path-timing); 0: rest at every corner")
      ->capture_default_str();
  cmd->add_option("--path-timing", a->path_timing,
                  "path modification: timing of the blended path: smooth (a timing at 0.4-0.7 of the "
                  "acceleration limits, slowed to take 1.1x resting at the corners) or time-optimal (the fastest "
                  "jerk-limited one)")
      ->capture_default_str();
  cmd->add_option("--velocity-scaling", a->scaling.velocity,
                  "path modification: fraction of the velocity limits its timing uses, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--acceleration-scaling", a->scaling.acceleration,
                  "path modification: fraction of the acceleration limits its timing uses, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--jerk-scaling", a->scaling.jerk,
                  "path modification: fraction of the jerk limits its timing uses, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner, "OMPL geometric planner (class name) for path modification")
      ->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit_s, "planning budget [s]")->capture_default_str();
  cmd->add_option("--seed", a->seed, "every random choice derives from it: same seed, same plan")
      ->capture_default_str();
  cmd->add_option("--dt", a->dt, "sample period of the written trajectory [s]")->capture_default_str();
  cmd->add_option("--threads", a->threads, kThreadsHelp)->capture_default_str();
  cmd->add_option("--out", a->out, "trajectory JSON (`-`: standard output)");
  cmd->add_option("--csv", a->csv, "one row per sample: t, then every robot's joints (`-`: standard output)");
  cmd->add_option("--collision-map", a->collision_map,
                  "the time-adjustment collision map: .json its data, .png a labelled picture "
                  "(tools/plot_collision_map.py, matplotlib), .ppm/.pgm the bare image; written also when no plan "
                  "is found");
  cmd->add_flag("--write-unsolved", a->write_unsolved,
                "write --out/--csv also when the plan is not solved (exit 1); by default they are left as they are");
  cmd->add_flag("--force", a->force, "with --write-unsolved: replace a file that holds a solved plan");
  return [a] { return runPlan(*a); };
}

}  // namespace multiarm::cli
