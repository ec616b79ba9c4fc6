multiarm_add_benchmark(kinematics_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/kinematics_benchmark.cpp
  DEPENDS multiarm_kinematics)
