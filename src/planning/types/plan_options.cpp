#include "multiarm/planning/types/plan_options.hpp"

#include <cmath>
#include <vector>

#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"

namespace multiarm::planning::types {

std::string strategyName(Strategy strategy) {
  switch (strategy) {
    case Strategy::TimeAdjustment:
      return "time-adjust";
    case Strategy::PathModification:
      return "path-modify";
    case Strategy::Reactive:
      return "reactive";
    case Strategy::Auto:
      return "auto";
  }
  return "auto";
}

Strategy parseStrategy(const std::string& text, const std::string& what) {
  if (text == "time-adjust" || text == "time-adjustment") return Strategy::TimeAdjustment;
  if (text == "path-modify" || text == "path-modification") return Strategy::PathModification;
  if (text == "reactive") return Strategy::Reactive;
  if (text == "auto") return Strategy::Auto;
  throw Error(what + ": unknown strategy '" + text + "' (expected time-adjust, path-modify, reactive or auto)");
}

std::string scheduleMethodName(ScheduleMethod method) {
  switch (method) {
    case ScheduleMethod::Best:
      return "best";
    case ScheduleMethod::MinimumDelay:
      return "delay";
    case ScheduleMethod::SpaceTime:
      return "space-time";
  }
  return "best";
}

ScheduleMethod parseScheduleMethod(const std::string& text, const std::string& what) {
  if (text == "best") return ScheduleMethod::Best;
  if (text == "delay" || text == "minimum-delay") return ScheduleMethod::MinimumDelay;
  if (text == "space-time") return ScheduleMethod::SpaceTime;
  throw Error(what + ": unknown schedule '" + text + "' (expected best, delay or space-time)");
}

CertificationSettings certificationFor(const PlanOptions& options) {
  CertificationSettings settings = options.certification;
  settings.check_jerk = settings.check_jerk || options.profile == trajectory::ProfileType::TimeOptimal;
  settings.threads = resolveThreads(options.threads);
  return settings;
}

void validatePlanOptions(const PlanOptions& options, int robot_count) {
  if (options.threads < 0 || options.threads > kMaxThreads)
    throw Error("option threads: " + std::to_string(options.threads) + " (must be 0, every core, or 1.." +
                std::to_string(kMaxThreads) + ")");
  if (!(options.time_limit_s > 0.0) || !std::isfinite(options.time_limit_s)) {
    throw Error("option time_limit: " + formatValue(options.time_limit_s) + " (must be a positive number of seconds)");
  }
  if (options.time_adjustment.map_depth < 2 || options.time_adjustment.map_depth > 10)
    throw Error("option time_adjustment.map_depth must be in 2..10, got " +
                std::to_string(options.time_adjustment.map_depth));
  if (!options.priority.empty()) {
    std::vector<int> seen(static_cast<std::size_t>(robot_count), 0);
    if (static_cast<int>(options.priority.size()) != robot_count)
      throw Error("option priority: expected a permutation of the " + std::to_string(robot_count) + " robots, got " +
                  std::to_string(options.priority.size()) + " entries");
    for (int r : options.priority) {
      if (r < 0 || r >= robot_count || seen[static_cast<std::size_t>(r)]++)
        throw Error("option priority: entry " + std::to_string(r) + " is not a robot index or repeats (0.." +
                    std::to_string(robot_count - 1) + ")");
    }
  }
  if (!(options.blend_tolerance >= 0.0) || !std::isfinite(options.blend_tolerance)) {
    throw Error("option blend_tolerance: " + formatValue(options.blend_tolerance) +
                " (must be 0 or a positive distance in joint units)");
  }
  validateLimitScaling(options.path_modification_scaling, "option path_modification_scaling");
  if (!(options.distance_series_dt_s >= 0.0) || !std::isfinite(options.distance_series_dt_s)) {
    throw Error("option distance_series_dt_s: " + formatValue(options.distance_series_dt_s) +
                " (must be 0 or a positive number of seconds)");
  }
}

}  // namespace multiarm::planning::types
