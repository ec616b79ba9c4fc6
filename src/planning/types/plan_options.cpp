#include "multiarm/planning/types/plan_options.hpp"

#include "multiarm/core/error.hpp"

namespace multiarm::planning {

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
  return settings;
}

}  // namespace multiarm::planning
