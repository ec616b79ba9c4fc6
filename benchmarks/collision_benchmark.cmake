multiarm_add_benchmark(collision_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/collision_benchmark.cpp
  DEPENDS multiarm_planning)
