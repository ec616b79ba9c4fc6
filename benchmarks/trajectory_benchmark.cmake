multiarm_add_benchmark(trajectory_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/trajectory_benchmark.cpp
  DEPENDS multiarm_trajectory)
