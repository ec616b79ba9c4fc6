multiarm_add_test(kinematics_tests
  SOURCES
    chain_test.cpp
    chain_bad_urdf_test.cpp
    jacobian_test.cpp
    inverse_kinematics_test.cpp
    soa_operators_test.cpp
    sin_cos_test.cpp
    kinematics_command_test.cpp
  DEPENDS multiarm_kinematics nlohmann_json::nlohmann_json)

# Separate binary: it interposes malloc to count allocations on the hot path.
multiarm_add_test(kinematics_allocation_tests
  SOURCES hot_path_allocation_test.cpp
  DEPENDS multiarm_kinematics)
