#include "multiarm/planning/survey/survey_check.hpp"

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/survey/survey_stations.hpp"

namespace multiarm::planning::survey {

trajectory::JointTrajectory hermiteTrajectory(const certification::SampledTrajectory& samples) {
  const size_t n = samples.t.size();
  if (n < 2) throw Error("survey check: a trajectory needs two samples, has " + std::to_string(n));
  const int dof = static_cast<int>(samples.positions.front().size());
  std::vector<double> knots;
  std::vector<size_t> kept;  // samples with increasing times (a repeated last sample is dropped)
  for (size_t k = 0; k < n; ++k) {
    if (!knots.empty() && !(samples.t[k] > knots.back())) {
      if (samples.t[k] == knots.back()) continue;
      throw Error("survey check: sample times must increase (t[" + std::to_string(k) +
                  "] = " + formatValue(samples.t[k]) + ")");
    }
    knots.push_back(samples.t[k]);
    kept.push_back(k);
  }
  std::vector<trajectory::PiecewisePolynomial> joints;
  for (int j = 0; j < dof; ++j) {
    std::vector<Eigen::VectorXd> c;
    for (size_t i = 0; i + 1 < kept.size(); ++i) {
      const size_t a = kept[i], b = kept[i + 1];
      c.push_back(trajectory::poly::quinticHermite(
          samples.positions[a][j], samples.velocities[a][j], samples.accelerations[a][j], samples.positions[b][j],
          samples.velocities[b][j], samples.accelerations[b][j], samples.t[b] - samples.t[a]));
    }
    joints.emplace_back(knots, std::move(c));
  }
  return trajectory::JointTrajectory(std::move(joints));
}

SurveyCheck checkSurveyStations(const scene::Scene& scene, const std::string& name, int from_line,
                                const std::vector<double>& trigger_times,
                                const std::vector<certification::SampledTrajectory>& trajectories,
                                const SurveyCheckSettings& settings) {
  const scene::Survey& survey = scene.survey(name);
  const std::vector<SurveyLine> lines = surveyLines(survey);
  if (from_line < 0 || from_line >= static_cast<int>(lines.size())) {
    throw Error(survey.where + ": from_line must be in [0, " + std::to_string(lines.size() - 1) +
                "] (value: " + std::to_string(from_line) + ")");
  }
  if (static_cast<int>(trajectories.size()) != scene.robotCount()) {
    throw Error("survey check: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(scene.robotCount()) + " robots");
  }
  SurveyCheck out;
  std::vector<SurveyStation> stations;
  for (size_t i = static_cast<size_t>(from_line); i < lines.size(); ++i) {
    stations.insert(stations.end(), lines[i].stations.begin(), lines[i].stations.end());
  }
  out.stations = static_cast<int>(stations.size());
  if (stations.size() != trigger_times.size()) {
    out.violation = "the plan has " + std::to_string(trigger_times.size()) + " trigger times, survey '" + name +
                    "' from line " + std::to_string(from_line) + " has " + std::to_string(stations.size()) +
                    " stations";
    return out;
  }
  trajectory::RobotTrajectories joined;
  for (const auto& t : trajectories) joined.push_back(hermiteTrajectory(t));
  for (int r = 0; r < scene.robotCount(); ++r) {
    const Eigen::VectorXd home = scene.slice(survey.home, r);
    const auto& t = trajectories[static_cast<size_t>(r)];
    for (const Eigen::VectorXd* q : {&t.positions.front(), &t.positions.back()}) {
      if ((*q - home).cwiseAbs().maxCoeff() > settings.endpoint_tolerance && out.violation.empty()) {
        out.violation = "robot '" + scene.robots()[r].name + "' does not " +
                        (q == &t.positions.front() ? "start" : "end") + " at the survey's home";
      }
    }
  }
  out.traces = measureTraces(scene, survey, stations, trigger_times, joined);
  out.accuracy = traceAccuracy(survey, stations, out.traces);
  const TraceAccuracy& a = out.accuracy;
  const double tilt = std::min(scene.robots()[survey.transmitter].tool_tilt_tolerance,
                               scene.robots()[survey.receiver].tool_tilt_tolerance) *
                      180.0 / M_PI;
  const bool continuous = survey.mode == scene::SurveyMode::Continuous;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok && out.violation.empty()) out.violation = what;
  };
  check(a.station_error_m <= settings.station_tolerance_m,
        "station " + std::to_string(a.worst_station) + " is " + formatValue(a.station_error_m) +
            " m from where it was asked for (tolerance " + formatValue(settings.station_tolerance_m) + " m)");
  check(a.height_error_m <= survey.height_tolerance, "an antenna is " + formatValue(a.height_error_m) +
                                                         " m off the survey height (height_tolerance " +
                                                         formatValue(survey.height_tolerance) + " m)");
  check(a.tilt_deg <= tilt,
        "an antenna tilts " + formatValue(a.tilt_deg) + " deg at a trigger (tolerance " + formatValue(tilt) + " deg)");
  check(continuous ? a.speed_deviation <= settings.speed_tolerance : a.speed_deviation <= settings.rest_speed_m_s,
        continuous
            ? "an antenna's speed at a trigger is " + formatValue(100.0 * a.speed_deviation) + " % off the survey speed"
            : "an antenna moves at " + formatValue(a.speed_deviation) + " m/s at a trigger (step mode: at rest)");
  out.ok = out.violation.empty();
  return out;
}

}  // namespace multiarm::planning::survey
