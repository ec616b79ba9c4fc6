multiarm_add_module(trajectory
  SOURCES
    piecewise_polynomial.cpp
    joint_trajectory.cpp
    profiles.cpp
    time_scaling.cpp
    cartesian_path.cpp
    cartesian_to_joint.cpp
    tool_path.cpp
    blended_path.cpp
    time_optimal.cpp
  DEPENDS multiarm_core multiarm_kinematics Eigen3::Eigen)
