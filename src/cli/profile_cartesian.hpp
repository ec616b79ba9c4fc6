#pragma once
// `multiarm profile --cartesian`: a tool path through waypoints (thesis sec. 3.3.1) followed
// through resolved rate (eqs. 5.3-5.5), printed as JSON (profile_command.cpp's Cartesian mode).

#include <string>

namespace multiarm::cli {

/// The options of the Cartesian mode (strings as given on the command line).
struct CartesianProfileArgs {
  std::string urdf;            ///< robot description
  std::string waypoints;       ///< "x,y,z,roll,pitch,yaw;..." tool poses in the URDF root frame [m, rad]
  std::string q0;              ///< optional inverse-kinematics seed [m or rad]
  double speed = 0.0;          ///< 0: the default tool speed [m/s]
  double angular_speed = 0.0;  ///< 0: the default [rad/s]
  double blend = -1.0;         ///< < 0: the default blend [m]
  double dt = 0.01;            ///< sample period = resolved-rate step [s]
  std::string acceleration;    ///< optional acceleration limits, one or dof values [m/s² or rad/s²]
};

/// Prints {"type": "cartesian", tip (samples), joints (resolved rate), ...}; returns the exit code.
/// @throws multiarm::Error on bad input, naming the option, the waypoint index and its value.
int runCartesianProfile(const CartesianProfileArgs& a);

}  // namespace multiarm::cli
