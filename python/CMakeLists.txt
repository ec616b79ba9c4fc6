# The Python module `multiarm` (issue #18), built against Debian's /usr/bin/python3 (the first
# python3 on PATH may be another interpreter without numpy; TOOLCHAIN.md) into build/python/:
#   PYTHONPATH=build/python /usr/bin/python3 -c "import multiarm"
# and installed by `cmake --install` into that interpreter's site-packages path under the prefix.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)  # Debian's pybind11-dev

pybind11_add_module(multiarm_python MODULE NO_EXTRAS  # no LTO: minutes of linking on 2 cores
  module.cpp
  scene_bindings.cpp
  kinematics_bindings.cpp
  plan_bindings.cpp
  survey_bindings.cpp
)
set_target_properties(multiarm_python PROPERTIES OUTPUT_NAME multiarm
                                                 LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_options(multiarm_python PRIVATE ${MULTIARM_WARNINGS})
target_compile_definitions(multiarm_python PRIVATE MULTIARM_VERSION="${PROJECT_VERSION}")
target_link_libraries(multiarm_python PRIVATE multiarm nlohmann_json::nlohmann_json)

# Where the interpreter looks under a prefix: Debian's scheme (posix_local) puts /usr/local's
# packages in lib/python3.X/dist-packages; other Pythons' platlib relative to their base.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
          "import os, sysconfig; local = sysconfig.get_default_scheme() == 'posix_local'; base = '/usr/local' if local else sysconfig.get_config_var('platbase'); print(os.path.relpath(sysconfig.get_path('platlib'), base))"
  OUTPUT_VARIABLE _python_site OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(MULTIARM_PYTHON_INSTALL_DIR "${_python_site}" CACHE STRING
    "Install folder of the Python module, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS multiarm_python LIBRARY DESTINATION ${MULTIARM_PYTHON_INSTALL_DIR})
