cmake_minimum_required(VERSION 3.16)
project(multiarm VERSION 0.1.0 LANGUAGES CXX)

# Release by default: planners and benchmarks are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MULTIARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MULTIARM_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(MULTIARM_BUILD_PYTHON "Build the Python module multiarm (pybind11, build/python/)" ON)
option(MULTIARM_BUILD_FUZZERS "Build the libFuzzer targets (clang; see tools/fuzz.sh)" OFF)

include(GNUInstallDirs)

# ---- Dependencies (all Debian 12 packages, see tools/setup.sh and TOOLCHAIN notes)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)
find_package(ompl 1.5 REQUIRED)
# Debian's OMPL 1.5 gives variables only; later OMPL exports ompl::ompl.
if(NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED)
  set_target_properties(ompl::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
find_package(fcl 0.7 REQUIRED)      # target: fcl
find_package(ccd REQUIRED)          # target: ccd (Debian's config says 2.0)
find_package(hwy REQUIRED)          # target: hwy::hwy (Highway: the collision module's SIMD kernels)
find_package(urdfdom REQUIRED)      # target: urdfdom::urdfdom_model
find_package(yaml-cpp REQUIRED)     # target: yaml-cpp
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

set(MULTIARM_WARNINGS -Wall -Wextra)

# ---- Library: one static library per module (so a module builds and tests on
# its own), gathered into the single exported interface target multiarm::multiarm.
function(multiarm_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS" ${ARGN})
  add_library(multiarm_${name} STATIC ${M_SOURCES})
  target_include_directories(multiarm_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(multiarm_${name} PRIVATE ${MULTIARM_WARNINGS})
  target_link_libraries(multiarm_${name} PUBLIC ${M_DEPENDS})
  set_target_properties(multiarm_${name} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY MULTIARM_MODULES multiarm_${name})
endfunction()

add_subdirectory(src)

add_library(multiarm INTERFACE)
get_property(_modules GLOBAL PROPERTY MULTIARM_MODULES)
target_link_libraries(multiarm INTERFACE ${_modules})
add_library(multiarm::multiarm ALIAS multiarm)

add_subdirectory(src/cli)

if(MULTIARM_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(MULTIARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(MULTIARM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

if(MULTIARM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# ---- Install and export: find_package(multiarm) then link multiarm::multiarm.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/multiarm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS multiarm ${_modules} EXPORT multiarmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS multiarm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT multiarmTargets NAMESPACE multiarm::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multiarm)
configure_package_config_file(cmake/multiarmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/multiarmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multiarm)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/multiarmConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/multiarmConfig.cmake ${PROJECT_BINARY_DIR}/multiarmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/multiarm)
install(DIRECTORY environments/ DESTINATION ${CMAKE_INSTALL_DATADIR}/multiarm/environments)
