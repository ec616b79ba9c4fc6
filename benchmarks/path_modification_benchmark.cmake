multiarm_add_benchmark(path_modification_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/path_modification_benchmark.cpp
  DEPENDS multiarm_planning)
