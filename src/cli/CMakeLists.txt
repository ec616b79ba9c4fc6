# The `multiarm` command. One source file per sub-command (see commands.hpp); CLI11 parses.
find_package(CLI11 CONFIG REQUIRED)  # Debian's libcli11-dev, header-only
add_executable(multiarm_cli
  main.cpp
  values.cpp
  http_server.cpp
  kinematics_command.cpp
  check_command.cpp
  view_command.cpp
  profile_command.cpp
  profile_cartesian.cpp
  plan_command.cpp
  survey_command.cpp
  output_files.cpp
  collision_map_output.cpp
  bench_command.cpp
  bench_cells.cpp
  bench_merge.cpp
  bench_progress.cpp
  generate_command.cpp
)
set_target_properties(multiarm_cli PROPERTIES OUTPUT_NAME multiarm RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_include_directories(multiarm_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(multiarm_cli PRIVATE ${MULTIARM_WARNINGS})
target_compile_definitions(multiarm_cli PRIVATE MULTIARM_VERSION="${PROJECT_VERSION}"
                                                MULTIARM_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(multiarm_cli PRIVATE multiarm CLI11::CLI11 nlohmann_json::nlohmann_json)
# The viewer page that `multiarm view` serves (bundled from tools/viewer).
include(${PROJECT_SOURCE_DIR}/tools/viewer/viewer.cmake)
