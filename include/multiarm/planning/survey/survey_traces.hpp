#pragma once
/// @file
/// The trace table of a planned survey: where the antennas are when the radar triggers,
/// computed by forward kinematics of the trajectories at the trigger times (not copied from the
/// request), and how far that is from what the survey asked for.

#include <Eigen/Core>
#include <vector>

#include "multiarm/planning/survey/survey_stations.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::planning::survey {

/// One row of traces.csv (issue #16), measured on a trajectory.
struct SurveyTrace {
  int trace = 0;
  int line = 0;
  double t = 0.0;                                         ///< trigger time from the start [s]
  Eigen::Vector3d transmitter = Eigen::Vector3d::Zero();  ///< Tx antenna bottom centre, world [m]
  Eigen::Vector3d receiver = Eigen::Vector3d::Zero();     ///< Rx antenna bottom centre, world [m]
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();     ///< (x, y) midway between them [m]
  double offset = 0.0;                                    ///< horizontal Tx–Rx distance [m]
  double speed = 0.0;                                     ///< Tx antenna speed [m/s]
  double receiver_speed = 0.0;                            ///< Rx antenna speed [m/s] (not in traces.csv)
  double tilt_deg = 0.0;  ///< larger of both tools' tilts from the vertical [deg] (not in traces.csv)
};

/// Worst figures of a trace table against the requested stations.
struct TraceAccuracy {
  double station_error_m = 0.0;  ///< max over stations and both antennas of |measured − requested| [m]
  double height_error_m = 0.0;   ///< max |z − (surface + height)| [m]
  /// Continuous: max over stations and both antennas of |speed − survey.speed| / survey.speed [-];
  /// step: the largest antenna speed at a trigger [m/s] (at rest: 0).
  double speed_deviation = 0.0;
  double tilt_deg = 0.0;   ///< largest tool tilt at a trigger [deg]
  int worst_station = -1;  ///< trace index of the largest station error, -1 when there are none
};

/// The header of traces.csv, exactly as issue #16 gives it (no line end).
inline constexpr const char* kTracesCsvHeader = "trace,line,t,tx_x,tx_y,tx_z,rx_x,rx_y,rx_z,mid_x,mid_y,offset,speed";

/// Measures @p stations at @p trigger_times (one each, [s]) on @p trajectories (one per robot of
/// @p scene) by forward kinematics (positions) and the Jacobian (speeds).
/// @throws multiarm::Error when the counts do not match.
std::vector<SurveyTrace> measureTraces(const scene::Scene& scene, const scene::Survey& survey,
                                       const std::vector<SurveyStation>& stations,
                                       const std::vector<double>& trigger_times,
                                       const trajectory::RobotTrajectories& trajectories);

/// The worst figures of @p traces against @p stations (same order and count).
TraceAccuracy traceAccuracy(const scene::Survey& survey, const std::vector<SurveyStation>& stations,
                            const std::vector<SurveyTrace>& traces);

/// traces.csv: kTracesCsvHeader, then one row per trace, every number with 9 significant digits.
std::string tracesToCsv(const std::vector<SurveyTrace>& traces);

}  // namespace multiarm::planning::survey
