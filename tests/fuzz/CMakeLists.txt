# libFuzzer targets (clang only; tools/fuzz.sh configures a separate build with
# -DMULTIARM_BUILD_FUZZERS=ON and the sanitizers). Seed corpora: corpus/<target>/.
function(multiarm_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp ${F_SOURCES})
  target_compile_options(${name}_fuzzer PRIVATE ${MULTIARM_WARNINGS})
  target_compile_definitions(${name}_fuzzer PRIVATE
    MULTIARM_ENVIRONMENTS_DIR="${PROJECT_SOURCE_DIR}/environments")
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzzer PRIVATE ${F_DEPENDS})
endfunction()

multiarm_add_fuzzer(scene DEPENDS multiarm_scene)
multiarm_add_fuzzer(urdf DEPENDS multiarm_kinematics)
# The JSON guard and the plan reader (their sources alone: multiarm_io would bring all of
# planning into the fuzz build; plan_file.hpp uses only planning's sample type).
multiarm_add_fuzzer(plan_json
  SOURCES ${PROJECT_SOURCE_DIR}/src/io/json_guard.cpp ${PROJECT_SOURCE_DIR}/src/io/plan_file.cpp
  DEPENDS multiarm_scene multiarm_trajectory nlohmann_json::nlohmann_json)
# The view server's request handling (src/cli/http_server.cpp, no sockets involved).
multiarm_add_fuzzer(http_request SOURCES ${PROJECT_SOURCE_DIR}/src/cli/http_server.cpp DEPENDS multiarm_core)
target_include_directories(http_request_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
# `multiarm profile`'s arguments through CLI11 and the command itself (src/cli).
find_package(CLI11 CONFIG REQUIRED)
multiarm_add_fuzzer(profile_args
  SOURCES ${PROJECT_SOURCE_DIR}/src/cli/profile_command.cpp ${PROJECT_SOURCE_DIR}/src/cli/profile_cartesian.cpp
          ${PROJECT_SOURCE_DIR}/src/cli/values.cpp
          ${PROJECT_SOURCE_DIR}/src/io/atomic_file.cpp
  DEPENDS multiarm_kinematics multiarm_trajectory CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(profile_args_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
