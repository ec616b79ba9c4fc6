multiarm_add_benchmark(time_limit_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/time_limit_benchmark.cpp
  DEPENDS multiarm_planning)
# The far-obstacle scene is shared with the time-limit test (tests/support/far_obstacles.hpp).
target_include_directories(time_limit_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
