#pragma once
/// @file
/// Re-checking a written survey plan's stations (what `multiarm check --trajectory` adds for a
/// plan file with a `survey` section): the requested stations are regenerated from the scene's
/// survey, the trajectory samples are joined by quintic Hermite segments (position, velocity and
/// acceleration at both samples: exact for the acquisition lines' polynomials of degree ≤ 5
/// between their knots), and at each trigger time the antennas' positions, heights, tilt and
/// speed are measured by forward kinematics and compared with the targets.

#include <string>
#include <vector>

#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "multiarm/planning/survey/survey_traces.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::survey {

/// Tolerances of checkSurveyStations() (issue #16's targets).
struct SurveyCheckSettings {
  double station_tolerance_m = 1e-3;  ///< |measured − requested| per antenna [m]
  double speed_tolerance = 5e-3;      ///< continuous: relative to the survey's speed [-]
  double rest_speed_m_s = 1e-3;       ///< step: largest antenna speed at a trigger [m/s]
  double endpoint_tolerance = 1e-6;   ///< first / last positions vs home [m or rad]
};

/// What checkSurveyStations() found.
struct SurveyCheck {
  bool ok = false;
  int stations = 0;        ///< stations checked
  TraceAccuracy accuracy;  ///< the worst figures
  std::vector<SurveyTrace> traces;
  std::string violation;  ///< the first failed check, empty when ok
};

/// A trajectory (samples) as piecewise quintic Hermite joints between its samples.
/// @throws multiarm::Error when it has fewer than two samples or times that do not increase.
trajectory::JointTrajectory hermiteTrajectory(const certification::SampledTrajectory& samples);

/// Checks survey @p name's stations from line @p from_line on, triggered at @p trigger_times
/// [s], on @p trajectories (one per robot of @p scene): count, station positions, heights,
/// tilt within each antenna robot's tool tolerance, speed at the triggers, home at both ends.
/// @throws multiarm::Error on an unknown survey, from_line out of range or a wrong robot count.
SurveyCheck checkSurveyStations(const scene::Scene& scene, const std::string& name, int from_line,
                                const std::vector<double>& trigger_times,
                                const std::vector<certification::SampledTrajectory>& trajectories,
                                const SurveyCheckSettings& settings = {});

}  // namespace multiarm::planning::survey
