// multiarm survey SCENE [--survey NAME] [--strategy auto|time-adjust|path-modify]
//   [--profile 434|353|five-cubic|time-optimal] [--planner NAME] [--time-limit S] [--seed N] [--dt S]
//   [--out plan.json] [--csv plan.csv] [--traces traces.csv] [--from-line K]
// Plans a GPR survey of a scene (default: its first) as one certified motion (planning::planSurvey),
// prints a summary, and writes the trajectory JSON (with a `survey` section), the trajectory CSV
// and the trace table (traces.csv: one row per station, antenna positions by forward kinematics of
// the plan at the trigger times). Outputs are checked before planning and written whole (temporary
// file, then rename), only when the survey is solved.
// Exit 0 when solved, 1 when not (no_solution / failed), 2 on bad input.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <ompl/util/Console.h>

#include "commands.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/survey_json.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/survey/survey_plan.hpp"
#include "multiarm/scene/scene.hpp"
#include "output_files.hpp"
#include "values.hpp"

namespace multiarm::cli {
namespace {

constexpr double kDefaultSamplePeriod = 0.01;  // [s], as `multiarm plan`

struct SurveyArgs {
  std::string scene, survey, strategy, profile, planner;
  double time_limit_s = 0.0, dt = kDefaultSamplePeriod;
  long long seed = 0, from_line = 0;
  int threads = 0;
  std::optional<std::string> out, csv, traces;
};

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : "nan";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

planning::survey::SurveyOptions surveyOptions(const SurveyArgs& a) {
  planning::survey::SurveyOptions options;
  planning::types::PlanOptions& p = options.plan;
  p.strategy = planning::types::parseStrategy(a.strategy, "--strategy");
  if (p.strategy == planning::types::Strategy::Reactive) {
    throw Error(
        "--strategy: reactive is a baseline that does not certify its plans; a survey takes auto, "
        "time-adjust or path-modify (value: reactive)");
  }
  p.profile = trajectory::parseProfileType(a.profile, "--profile");
  p.planner = a.planner;
  planning::ompl::checkPlannerName(p.planner, "--planner");
  p.time_limit_s = a.time_limit_s;
  if (!(p.time_limit_s > 0.0) || !std::isfinite(p.time_limit_s)) {
    throw Error("--time-limit: must be positive, got " + formatValue(p.time_limit_s));
  }
  if (a.seed < 0 || a.seed > 0xffffffffLL)
    throw Error("--seed: must be in [0, 4294967295], got " + std::to_string(a.seed));
  p.seed = static_cast<std::uint32_t>(a.seed);
  p.threads = threadsOption(a.threads);
  if (a.from_line < 0 || a.from_line > 1'000'000) {
    throw Error("--from-line: must be a line number >= 0, got " + std::to_string(a.from_line));
  }
  options.from_line = static_cast<int>(a.from_line);
  return options;
}

void printSummary(const planning::survey::SurveyResult& r, double speed, std::ostream& out) {
  const planning::types::PlanReport& rep = r.plan.report;
  const planning::survey::SurveyFigures& f = r.figures;
  out << "scene " << r.plan.scene << ", survey " << r.survey << ": " << planning::types::toString(r.plan.status)
      << "\n";
  if (!r.plan.reason.empty()) out << "  reason: " << r.plan.reason << "\n";
  out << "  pattern:             " << scene::toString(r.pattern) << " (" << scene::toString(r.mode) << "), " << f.lines
      << " line(s), " << f.stations << " stations" << (r.from_line > 0 ? ", from line " : "")
      << (r.from_line > 0 ? std::to_string(r.from_line) : "") << "\n";
  if (r.solved()) {
    const double share = f.survey_time_s > 0.0 ? 100.0 * f.acquisition_time_s / f.survey_time_s : 0.0;
    const planning::survey::TraceAccuracy& a = f.accuracy;
    out << "  survey time:         " << fixed(f.survey_time_s, 2) << " s, acquisition "
        << fixed(f.acquisition_time_s, 2) << " s (" << fixed(share, 1) << " %)\n"
        << "  worst height error:  " << fixed(a.height_error_m * 1e3, 6) << " mm\n"
        << "  worst station error: " << fixed(a.station_error_m * 1e3, 6) << " mm (trace " << a.worst_station << ")\n";
    if (r.mode == scene::SurveyMode::Continuous) {
      out << "  worst speed dev.:    " << fixed(a.speed_deviation * 100.0, 6) << " % of " << formatValue(speed)
          << " m/s at the triggers\n";
    } else {
      out << "  worst speed dev.:    " << fixed(a.speed_deviation * 1e3, 6) << " mm/s at the triggers (at rest)\n";
    }
    out << "  worst tilt:          " << fixed(a.tilt_deg, 4) << " deg at the triggers\n"
        << "  min clearance:       " << fixed(rep.min_clearance_m, 4) << " m beyond the safety distance\n";
  }
  out << "  planning time:       " << fixed(rep.planning_time_s * 1e3, 2) << " ms, " << rep.collision_checks
      << " collision checks; " << rep.method << "\n";
}

int runSurvey(const SurveyArgs& a) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  if (a.scene.empty()) throw Error("expected one SCENE argument (usage: multiarm survey SCENE [OPTIONS]; see --help)");
  int to_stdout = 0;
  for (const auto* o : {&a.out, &a.csv, &a.traces}) to_stdout += *o == kStandardOutput ? 1 : 0;
  if (to_stdout > 1) throw Error("--out, --csv, --traces: only one of them can go to standard output ('-')");
  if (!(a.dt > 0.0) || !std::isfinite(a.dt)) throw Error("--dt: must be positive, got " + formatValue(a.dt));
  const scene::Scene scene = scene::Scene::fromFile(a.scene);
  if (scene.surveys().empty()) throw Error(scene.source() + ": surveys: the scene has no survey to plan");
  const planning::survey::SurveyOptions options = surveyOptions(a);
  checkOutputFiles({{"--out", a.out}, {"--csv", a.csv}, {"--traces", a.traces}}, scene);

  const std::string name = a.survey.empty() ? scene.surveys().front().name : a.survey;
  const planning::survey::SurveyResult result = planning::survey::planSurvey(scene, name, options);
  std::ostream& log = to_stdout ? std::cerr : std::cout;
  // Every output's contents first, then the writes (a failure while building one leaves every file as it was).
  std::vector<std::pair<std::string, std::string>> writes;
  if (result.solved()) {
    if (a.out) writes.emplace_back(*a.out, io::surveyPlanToJson(result, scene, a.dt).dump(1) + "\n");
    if (a.csv) writes.emplace_back(*a.csv, io::planToCsv(result.plan, io::sceneJointNames(scene), a.dt));
    if (a.traces) writes.emplace_back(*a.traces, planning::survey::tracesToCsv(result.traces));
  }
  for (const auto& [path, contents] : writes) writeOutput(path, contents);
  printSummary(result, scene.survey(name).speed, log);
  if (!result.solved() && (a.out || a.csv || a.traces)) log << "  not written:         the survey is not solved\n";
  return result.solved() ? 0 : 1;
}

}  // namespace

Run addSurveyCommand(CLI::App& app) {
  const planning::survey::SurveyOptions defaults;
  auto a = std::make_shared<SurveyArgs>();
  a->strategy = planning::types::strategyName(defaults.plan.strategy);
  a->profile = trajectory::profileTypeName(defaults.plan.profile);
  a->planner = defaults.plan.planner;
  a->time_limit_s = defaults.plan.time_limit_s;
  a->seed = defaults.plan.seed;

  CLI::App* cmd = app.add_subcommand(
      "survey", "plan a scene's GPR survey (common-offset grid or common-midpoint gather) as one certified motion");
  cmd->footer(
      "Prints a summary (pattern, lines, stations, survey time, acquisition share, worst height, station and speed "
      "errors at the triggers, clearance, planning time). Outputs are written only when the survey is solved. Exit 0 "
      "when solved, 1 when not, 2 on bad input.");
  cmd->add_option("SCENE", a->scene, "scene file (YAML) with a surveys: block");
  cmd->add_option("--survey", a->survey, "a named survey of the scene (default: its first survey)");
  cmd->add_option("--strategy", a->strategy,
                  "how the transitions between lines are planned: auto (time adjustment, path modification where "
                  "timing alone cannot help), time-adjust or path-modify")
      ->capture_default_str();
  cmd->add_option("--profile", a->profile,
                  "joint profile timing the transitions: 434, 353, five-cubic or time-optimal (acquisition lines have "
                  "their own constant-speed timing)")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner, "OMPL geometric planner (class name) for path modification")
      ->capture_default_str();
  cmd->add_option("--time-limit", a->time_limit_s, "planning budget of each transition [s]")->capture_default_str();
  cmd->add_option("--seed", a->seed, "every random choice derives from it: same seed, same plan")
      ->capture_default_str();
  cmd->add_option("--dt", a->dt, "sample period of the written trajectory [s]")->capture_default_str();
  cmd->add_option("--threads", a->threads, kThreadsHelp)->capture_default_str();
  cmd->add_option(
         "--from-line", a->from_line,
         "plan the rest of the survey from this line (0-based), starting at home: resumes an interrupted survey")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "trajectory JSON with a `survey` section (`-`: standard output)");
  cmd->add_option("--csv", a->csv, "one row per sample: t, then every robot's joints (`-`: standard output)");
  cmd->add_option("--traces", a->traces,
                  "traces.csv: one row per station (trace,line,t,tx_x,...,offset,speed) by forward kinematics of the "
                  "plan at the trigger times (`-`: standard output)");
  return [a] { return runSurvey(*a); };
}

}  // namespace multiarm::cli
