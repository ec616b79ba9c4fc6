# Proves that a user's own CMake project can find_package(multiarm) and link multiarm::multiarm:
# installs this build into a temporary prefix, configures and builds project/, runs it.
add_test(NAME cmake_consumer.find_package_and_plan
  COMMAND ${CMAKE_COMMAND}
    -DMULTIARM_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DSCENE=${PROJECT_SOURCE_DIR}/environments/sand_pool.yaml
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(cmake_consumer.find_package_and_plan PROPERTIES TIMEOUT 600)
# The consumer project is built without the sanitizer flags, so it cannot link a sanitized build.
set_tests_properties(cmake_consumer.find_package_and_plan PROPERTIES LABELS no_sanitizer)
