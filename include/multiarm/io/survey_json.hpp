#pragma once
/// @file
/// The `survey` section of a survey's plan JSON (issue #16), beside the DESIGN.md trajectory:
/// `{"name", "pattern", "mode", "from_line", "lines", "station_count", "trigger_times": [...],
///   "stations": [{"trace", "line", "transmitter": [x, y, z], "receiver": [x, y, z]}] (requested),
///   "survey_time_s", "acquisition_time_s", "accuracy": {"station_error_m", "height_error_m",
///   "speed_deviation", "tilt_deg"}, "transitions": [{"name", "strategy", "duration_s"}]}`;
/// the plan's own `problem` is null (a survey is not a problem of the scene).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "multiarm/planning/survey/survey_plan.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::io {

/// The section of @p result (trigger times [s] from the start of the plan).
nlohmann::json surveyToJson(const planning::survey::SurveyResult& result);

/// planToJson(result.plan, scene, dt) with `problem` null and the `survey` section.
nlohmann::json surveyPlanToJson(const planning::survey::SurveyResult& result, const scene::Scene& scene, double dt);

/// What `multiarm check` needs back from a `survey` section.
struct SurveySection {
  std::string name;                   ///< a survey of the scene
  int from_line = 0;                  ///< ≥ 0
  std::vector<double> trigger_times;  ///< finite, increasing [s]
};

/// Reads the `survey` section of @p root (a plan file's JSON) for @p scene.
/// @throws multiarm::Error naming @p file, the key path (`survey.trigger_times[3]`) and the value:
/// not an object, a name that is not a survey of the scene, a negative or fractional from_line,
/// trigger times that are not finite or do not increase.
SurveySection readSurveySection(const nlohmann::json& root, const std::string& file, const scene::Scene& scene);

}  // namespace multiarm::io
