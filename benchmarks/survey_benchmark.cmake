multiarm_add_benchmark(survey_benchmark
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/survey_benchmark.cpp
  DEPENDS multiarm_planning)
