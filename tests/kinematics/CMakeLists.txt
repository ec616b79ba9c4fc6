multiarm_add_test(kinematics_tests
  SOURCES
    chain_test.cpp
    jacobian_test.cpp
    inverse_kinematics_test.cpp
  DEPENDS multiarm_kinematics)
