#pragma once
/// @file
/// The stations of a survey (scene/survey.hpp) in acquisition order: a common-offset grid's
/// lines in serpentine order (even lines towards + of their axis, odd lines back), or a
/// common-midpoint gather's offsets from `offsets.from` to `offsets.to`. Pure geometry: where
/// the antennas must be when the radar triggers, not how the robots get there.

#include <Eigen/Core>
#include <vector>

#include "multiarm/scene/survey.hpp"

namespace multiarm::planning::survey {

/// One trace position: both antenna bottom centres as requested, world frame.
struct SurveyStation {
  int trace = 0;                                       ///< index in acquisition order over the whole survey (0, 1, ...)
  int line = 0;                                        ///< acquisition line it belongs to
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();  ///< Tx–Rx midpoint (x, y) [m]
  Eigen::Vector3d transmitter = Eigen::Vector3d::Zero();  ///< Tx antenna bottom centre [m]
  Eigen::Vector3d receiver = Eigen::Vector3d::Zero();     ///< Rx antenna bottom centre [m]
  double offset = 0.0;                                    ///< horizontal Tx–Rx distance [m]
};

/// One acquisition line: its stations, and how each antenna travels over them.
struct SurveyLine {
  int index = 0;
  std::vector<SurveyStation> stations;  ///< in acquisition order
  /// Unit travel directions of the antennas (world, horizontal): equal on a common-offset line,
  /// opposite (apart from the midpoint) on a common-midpoint gather.
  Eigen::Vector3d transmitter_direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d receiver_direction = Eigen::Vector3d::UnitX();
  /// Distance each antenna has travelled from the first station to station k [m] (0 first).
  std::vector<double> along;
};

/// Every line of @p survey (survey.lineCount() lines of survey.stationsPerLine() stations), in
/// acquisition order, heights at survey.surface_z + survey.height.
std::vector<SurveyLine> surveyLines(const scene::Survey& survey);

}  // namespace multiarm::planning::survey
