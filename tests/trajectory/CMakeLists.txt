multiarm_add_test(trajectory_tests
  SOURCES
    piecewise_polynomial_test.cpp
    profiles_test.cpp
    time_scaling_test.cpp
    cartesian_path_test.cpp
    cartesian_to_joint_test.cpp
    profile_command_test.cpp
  DEPENDS multiarm_trajectory nlohmann_json::nlohmann_json)
# The command tests run the built `multiarm` binary.
add_dependencies(trajectory_tests multiarm_cli)

# Blended paths and the time-optimal profile: no CLI, so kept out of trajectory_tests.
multiarm_add_test(time_optimal_tests
  SOURCES
    blended_path_test.cpp
    time_optimal_test.cpp
  DEPENDS multiarm_trajectory)
