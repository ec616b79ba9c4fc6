# The Python module's pytest suites (Debian python3-pytest), one ctest test per file so that
# ctest -j runs them side by side; the module (build/python), the CLI and the sources are handed
# over in the environment. Labelled no_sanitizer: the interpreter is not instrumented.
if(NOT TARGET multiarm_python)
  return()
endif()
foreach(suite test_scene_kinematics test_plan test_check_survey test_example test_install)
  add_test(NAME python.${suite}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${suite}.py)
  set_tests_properties(python.${suite} PROPERTIES
    LABELS no_sanitizer TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MULTIARM_CLI=$<TARGET_FILE:multiarm_cli>;MULTIARM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MULTIARM_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg")
endforeach()
