#include "multiarm/io/survey_json.hpp"

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/plan_json.hpp"

namespace multiarm::io {

nlohmann::json surveyToJson(const planning::survey::SurveyResult& r) {
  nlohmann::json j;
  j["name"] = r.survey;
  j["pattern"] = scene::toString(r.pattern);
  j["mode"] = scene::toString(r.mode);
  j["from_line"] = r.from_line;
  j["lines"] = r.figures.lines;
  j["station_count"] = r.stations.size();
  j["trigger_times"] = r.trigger_times;
  // The requested stations (what the viewer draws on the sand); the measured ones are traces.csv.
  j["stations"] = nlohmann::json::array();
  for (const auto& s : r.stations) {
    j["stations"].push_back({{"trace", s.trace},
                             {"line", s.line},
                             {"transmitter", {s.transmitter.x(), s.transmitter.y(), s.transmitter.z()}},
                             {"receiver", {s.receiver.x(), s.receiver.y(), s.receiver.z()}}});
  }
  j["survey_time_s"] = r.figures.survey_time_s;
  j["acquisition_time_s"] = r.figures.acquisition_time_s;
  const planning::survey::TraceAccuracy& a = r.figures.accuracy;
  j["accuracy"] = {{"station_error_m", a.station_error_m},
                   {"height_error_m", a.height_error_m},
                   {"speed_deviation", a.speed_deviation},
                   {"tilt_deg", a.tilt_deg}};
  j["transitions"] = nlohmann::json::array();
  for (const auto& t : r.transitions) {
    j["transitions"].push_back({{"name", t.name}, {"strategy", t.strategy}, {"duration_s", t.duration_s}});
  }
  return j;
}

nlohmann::json surveyPlanToJson(const planning::survey::SurveyResult& result, const scene::Scene& scene, double dt) {
  nlohmann::json j = planToJson(result.plan, scene, dt);
  j["problem"] = nullptr;
  j["survey"] = surveyToJson(result);
  return j;
}

SurveySection readSurveySection(const nlohmann::json& root, const std::string& file, const scene::Scene& scene) {
  auto fail = [&](const std::string& path, const std::string& what, const nlohmann::json& value) {
    throw Error(file + ": " + path + ": " + what + " (value: " + shownJson(value) + ")");
  };
  const auto it = root.find("survey");
  if (it == root.end() || !it->is_object()) fail("survey", "expected an object", it == root.end() ? nullptr : *it);
  const nlohmann::json& s = *it;
  SurveySection out;
  const auto name = s.find("name");
  if (name == s.end() || !name->is_string())
    fail("survey.name", "expected a string", name == s.end() ? nullptr : *name);
  out.name = name->get<std::string>();
  if (scene.surveyIndex(out.name) < 0) {
    fail("survey.name", "not a survey of scene '" + scene.name() + "' (" + scene.source() + ")", *name);
  }
  if (const auto from = s.find("from_line"); from != s.end()) {
    if (!from->is_number_integer() || from->get<long long>() < 0) {
      fail("survey.from_line", "expected a line number >= 0", *from);
    }
    out.from_line = static_cast<int>(from->get<long long>());
  }
  const auto times = s.find("trigger_times");
  if (times == s.end() || !times->is_array()) {
    fail("survey.trigger_times", "expected an array of times [s]", times == s.end() ? nullptr : *times);
  }
  for (size_t k = 0; k < times->size(); ++k) {
    const nlohmann::json& t = (*times)[k];
    const std::string path = "survey.trigger_times[" + std::to_string(k) + "]";
    if (!t.is_number() || !std::isfinite(t.get<double>())) fail(path, "expected a finite number", t);
    if (!out.trigger_times.empty() && !(t.get<double>() > out.trigger_times.back())) {
      fail(path, "trigger times must increase", t);
    }
    out.trigger_times.push_back(t.get<double>());
  }
  return out;
}

}  // namespace multiarm::io
