#pragma once
/// @file
/// A robot's motion in a problem given as tool waypoints (scene key `tip_path`, thesis sec.
/// 3.3.1): straight lines with quaternion orientation and blends at a constant tool speed,
/// followed through resolved rate (trajectory/tool_path.hpp). The joint trajectory is made
/// once, when the scene is loaded, and is that robot's fixed path in every strategy.

#include <Eigen/Geometry>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::scene {

/// A followed tool path of one robot in one problem.
struct TipPath {
  std::vector<Eigen::Isometry3d> waypoints;  ///< tool poses in the WORLD frame, as written
  double speed = 0.0;                        ///< tool speed along the lines [m/s]
  double angular_speed = 0.0;                ///< tool rotation rate along the lines [rad/s]
  double blend = 0.0;                        ///< blend length at the interior waypoints [m]
  double ramp = 0.0;                         ///< start and stop ramp of the path's clock [s]
  /// The robot's joint motion: starts at t = 0 at rest at the first waypoint, ends at rest at
  /// the last (within 1 mm of the tool path throughout).
  trajectory::JointTrajectory joints;
  Eigen::VectorXd start;  ///< joints at t = 0 [m or rad]
  Eigen::VectorXd goal;   ///< joints at the end [m or rad]
};

}  // namespace multiarm::scene
