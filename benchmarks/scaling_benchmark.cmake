multiarm_add_benchmark(scaling_benchmark SOURCES ${CMAKE_CURRENT_LIST_DIR}/scaling_benchmark.cpp
  DEPENDS multiarm_planning)
