#pragma once
/// @file
/// A GPR survey of a scene (scene `surveys:`, issue #16, thesis sec. 5.1): the transmitter and
/// receiver antennas, carried by two robots, are held level at a height over a box obstacle's
/// top face (the sand) and record traces at stations: a common-offset grid of parallel lines
/// (the Tx–Rx pair at a fixed distance along the line, lines visited in serpentine order) or a
/// common-midpoint gather (the antennas move apart about a fixed midpoint). The loader
/// (Scene::fromFile) checks the block's structure; what needs kinematics and collision (reach,
/// offsets the antennas can hold, speeds the joints can give, home in collision) is checked when
/// the survey is planned (planning/survey/survey_plan.hpp), with messages of the same form.

#include <Eigen/Core>
#include <string>

namespace multiarm::scene {

/// The survey's geometry: "common_offset" or "common_midpoint".
enum class SurveyPattern { CommonOffset, CommonMidpoint };
/// How traces are taken: on the fly at constant speed, or at rest at each station.
enum class SurveyMode { Continuous, Step };

/// "common_offset", "common_midpoint" / "continuous", "step" (the scene spellings).
const char* toString(SurveyPattern pattern);
const char* toString(SurveyMode mode);

/// A survey as loaded. Positions are world (x, y) [m]; `axis` is 0 for world x, 1 for world y.
struct Survey {
  std::string name;
  /// "<file>: surveys[i](name)": the prefix of every message about this survey.
  std::string where;
  SurveyPattern pattern = SurveyPattern::CommonOffset;
  int transmitter = -1;            ///< robot index (its URDF tip = the antenna's bottom centre)
  int receiver = -1;               ///< robot index
  int surface = -1;                ///< obstacle index of a box whose top face the antennas fly over
  double surface_z = 0.0;          ///< world z of that top face [m]
  double height = 0.0;             ///< antenna bottom above the surface [m], > 0
  double height_tolerance = 2e-3;  ///< [m], > 0
  Eigen::VectorXd home;            ///< composite joint vector (every robot) where the survey starts and ends

  // common_offset
  int line_axis = 1;                               ///< `lines.direction`: the world axis the lines run along
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< first station of the first line (midpoint) [m]
  double length = 0.0;                             ///< of each line [m], > 0
  int line_count = 0;                              ///< ≥ 1
  double spacing = 0.0;                            ///< between lines, towards + of the other axis [m], > 0
  double trace_spacing = 0.0;                      ///< between stations along a line [m], > 0
  double offset = 0.0;                             ///< Tx–Rx distance along the line, Tx on the + side [m], > 0

  // common_midpoint
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();  ///< fixed Tx–Rx midpoint [m]
  int spread_axis = 1;                                 ///< `direction`: the axis the antennas move apart along
  double offset_from = 0.0, offset_to = 0.0, offset_step = 0.0;  ///< Tx–Rx distances [m], 0 < from < to, step > 0

  /// Continuous mode: antenna speed over the stations (common midpoint: each antenna's speed
  /// away from the midpoint) [m/s], > 0. Step mode: the peak antenna speed of the moves between
  /// stations, 0 when not given (the joint limits alone).
  double speed = 0.0;
  SurveyMode mode = SurveyMode::Continuous;
  double dwell = 0.0;  ///< step mode: time at rest at each station [s], > 0

  /// Stations per line (common offset: ⌊length/trace_spacing⌋ + 1; common midpoint: the offsets).
  int stationsPerLine() const;
  /// Lines (common offset: line_count; common midpoint: 1).
  int lineCount() const { return pattern == SurveyPattern::CommonOffset ? line_count : 1; }
};

}  // namespace multiarm::scene
