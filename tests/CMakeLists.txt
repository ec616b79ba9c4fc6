# Shared test helpers (matrix comparison, paths to shipped files).
add_library(multiarm_test_support INTERFACE)
target_include_directories(multiarm_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(multiarm_test_support INTERFACE
  MULTIARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MULTIARM_CLI_PATH="$<TARGET_FILE:multiarm_cli>")
target_link_libraries(multiarm_test_support INTERFACE GTest::gtest_main Eigen3::Eigen)

# Time limit of one GoogleTest case [s]; tools/sanitizers.sh raises it (ASan + UBSan at -O1 run
# the heaviest property tests, dense checks of every shipped plan, several times slower).
set(MULTIARM_TEST_TIMEOUT 300 CACHE STRING "time limit of one GoogleTest case [s]")

# Scratch files of the GoogleTest cases (::testing::TempDir() reads TEST_TMPDIR): one folder per
# build tree, so two clones or build trees running their suites at once never share a file.
set(MULTIARM_TEST_TMPDIR ${PROJECT_BINARY_DIR}/test_tmp/)
file(MAKE_DIRECTORY ${MULTIARM_TEST_TMPDIR})

# multiarm_add_test(NAME SOURCES ... DEPENDS ...): one GoogleTest binary, tests discovered by ctest.
function(multiarm_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_compile_options(${name} PRIVATE ${MULTIARM_WARNINGS})
  target_link_libraries(${name} PRIVATE multiarm_test_support ${T_DEPENDS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${MULTIARM_TEST_TIMEOUT}
                       ENVIRONMENT "TEST_TMPDIR=${MULTIARM_TEST_TMPDIR}")
endfunction()

foreach(module core kinematics trajectory scene collision planning io cli viz cmake_consumer include_order python slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
