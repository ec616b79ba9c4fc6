// multiarm plan SCENE [--problem NAME] [--strategy auto|time-adjust|path-modify|reactive]
//   [--profile 434|353|five-cubic|spline] [--planner NAME] [--time-limit S] [--seed N] [--dt S]
//   [--out FILE.json] [--csv FILE.csv] [--collision-map FILE.png]
// Plans one problem of a scene (default: its first), prints a short human summary, and writes
// the trajectory in the DESIGN.md JSON format and/or CSV (each file written whole: temporary
// file, then rename). Exit 0 when solved, 1 when not (no_solution / failed), 2 on bad input.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>

#include <ompl/util/Console.h>

#include "cli_args.hpp"
#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/png_collision_map.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {
namespace {

constexpr const char* kUsage =
    "multiarm plan SCENE [--problem NAME] [--strategy auto|time-adjust|path-modify|reactive] "
    "[--profile 434|353|five-cubic|spline] [--planner NAME] [--time-limit S] [--seed N] [--dt S] "
    "[--out FILE.json] [--csv FILE.csv] [--collision-map FILE.png]";

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : "nan";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

// The collision map belongs to time adjustment; it is recomputed here (deterministic, a few
// ms) rather than carried in every PlanResult.
void writeCollisionMap(const scene::Scene& scene, const scene::Problem& problem,
                       const planning::PlanOptions& options, const std::string& path) {
  const planning::TimeAdjustmentResult ta = planning::timeAdjust(scene, problem, options);
  for (const auto& step : ta.steps) {
    if (step.map) {
      io::writeStepImage(step, path);
      return;
    }
  }
  throw Error("--collision-map: problem '" + problem.name + "' has no collision map (fewer than two robots)");
}

}  // namespace

int runPlanCommand(int argc, char** argv) {
  // OMPL's informational messages would drown the summary; warnings and errors still show.
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const Args args(argc, argv, 2,
                  {"problem", "strategy", "profile", "planner", "time-limit", "seed", "dt", "out", "csv",
                   "collision-map"},
                  {"help"});
  if (args.has("help")) {
    std::cout << kUsage << "\n";
    return 0;
  }
  if (args.positional().size() != 1) throw Error("expected one SCENE argument; usage: " + std::string(kUsage));
  const scene::Scene scene = scene::Scene::fromFile(args.positional()[0]);
  if (scene.problems().empty()) throw Error(scene.source() + ": problems: the scene has no problem to plan");

  planning::PlanOptions options;
  options.strategy = planning::parseStrategy(args.getOr("strategy", "auto"), "--strategy");
  options.profile = trajectory::parseProfileType(args.getOr("profile", "spline"), "--profile");
  options.planner = args.getOr("planner", "RRTConnect");
  planning::checkPlannerName(options.planner, "--planner");
  options.time_limit_s = args.getDouble("time-limit", 5.0);
  if (!(options.time_limit_s > 0.0)) {
    throw Error("--time-limit: must be positive, got " + formatValue(options.time_limit_s));
  }
  const long seed = args.getInt("seed", 1);
  if (seed < 0 || seed > 0xffffffffL) throw Error("--seed: must be in [0, 4294967295], got " + std::to_string(seed));
  options.seed = static_cast<std::uint32_t>(seed);
  const double dt = args.getDouble("dt", 0.01);
  if (!(dt > 0.0)) throw Error("--dt: must be positive, got " + formatValue(dt));

  const std::string problem_name = args.getOr("problem", scene.problems().front().name);
  const planning::PlanResult result = planning::plan(scene, problem_name, options);

  if (auto out = args.get("out")) io::writeFileAtomically(*out, io::planToJson(result, scene, dt).dump(1) + "\n");
  if (auto csv = args.get("csv")) {
    io::writeFileAtomically(*csv, io::planToCsv(result, io::sceneJointNames(scene), dt));
  }
  if (auto map = args.get("collision-map")) {
    const int index = scene.problemIndex(problem_name);
    writeCollisionMap(scene, scene.problems()[static_cast<size_t>(index)], options, *map);
  }

  const auto& r = result.report;
  std::cout << "scene " << result.scene << ", problem " << result.problem << ": " << planning::toString(result.status)
            << "\n";
  if (!result.reason.empty()) std::cout << "  reason: " << result.reason << "\n";
  std::cout << "  strategy:       " << r.strategy << (r.method.empty() ? "" : " (" + r.method + ")") << "\n"
            << "  collision type: " << collision::toString(result.collision_type) << "\n";
  if (result.solved()) {
    std::cout << "  makespan:       " << fixed(r.makespan_s, 3) << " s\n"
              << "  min clearance:  " << fixed(r.min_clearance_m, 4) << " m beyond the safety distance\n";
  }
  std::cout << "  planning time:  " << fixed(r.planning_time_s * 1e3, 2) << " ms, " << r.collision_checks
            << " collision checks\n";
  return result.solved() ? 0 : 1;
}

}  // namespace multiarm::cli
