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
# The JSON guard alone: multiarm_io would bring all of planning into the fuzz build.
multiarm_add_fuzzer(plan_json SOURCES ${PROJECT_SOURCE_DIR}/src/io/json_guard.cpp
  DEPENDS multiarm_core nlohmann_json::nlohmann_json)
