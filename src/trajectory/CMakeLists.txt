multiarm_add_module(trajectory
  SOURCES
    piecewise_polynomial.cpp
    joint_trajectory.cpp
    profiles.cpp
    time_scaling.cpp
    cartesian_path.cpp
  DEPENDS multiarm_core Eigen3::Eigen)
