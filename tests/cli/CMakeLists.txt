multiarm_add_test(plan_command_test
  SOURCES plan_command_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
multiarm_add_test(cli_options_test
  SOURCES cli_options_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)

# `multiarm bench` on the one-run suite; Debian's ompl_benchmark_statistics (ompl-demos) must
# turn its logs into a Planner Arena database.
add_test(NAME cli.bench_logs_load_into_planner_arena
  COMMAND ${CMAKE_COMMAND}
    -DMULTIARM=$<TARGET_FILE:multiarm_cli>
    -DSUITE=${PROJECT_SOURCE_DIR}/benchmarks/suites/tiny.yaml
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench_tiny
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_bench.cmake)
set_tests_properties(cli.bench_logs_load_into_planner_arena PROPERTIES TIMEOUT 300)
multiarm_add_test(output_files_test
  SOURCES output_files_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
# The viewer's HTTP server is part of the command; its source is compiled into the test.
multiarm_add_test(http_server_test
  SOURCES http_server_test.cpp ${PROJECT_SOURCE_DIR}/src/cli/http_server.cpp
  DEPENDS multiarm_core)
target_include_directories(http_server_test PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
multiarm_add_test(hostile_inputs_test
  SOURCES hostile_inputs_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
multiarm_add_test(determinism_test
  SOURCES determinism_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
multiarm_add_test(survey_command_test
  SOURCES survey_command_test.cpp
  DEPENDS nlohmann_json::nlohmann_json Eigen3::Eigen)

# Sharded campaigns (issue #18): the GNU parallel recipe of docs/benchmarks.md, 3 shards merged
# into the unsharded run's tables; the merge's refusals.
add_test(NAME cli.bench_shards_merge_to_the_unsharded_run
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_shards_test.sh $<TARGET_FILE:multiarm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/bench_shards)
set_tests_properties(cli.bench_shards_merge_to_the_unsharded_run PROPERTIES TIMEOUT 600)
multiarm_add_test(generate_command_test
  SOURCES generate_command_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
multiarm_add_test(threads_option_test
  SOURCES threads_option_test.cpp
  DEPENDS nlohmann_json::nlohmann_json)
