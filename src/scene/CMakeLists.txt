multiarm_add_module(scene
  SOURCES
    shape.cpp
    robot.cpp
    scene.cpp
    coverage.cpp
    yaml_guard.cpp
    problem_loader.cpp
    tip_path.cpp
    motion_horizon.cpp
    survey.cpp
    gantry_row.cpp
  DEPENDS multiarm_core multiarm_kinematics multiarm_trajectory Eigen3::Eigen yaml-cpp urdfdom::urdfdom_model)
# The URDF is parsed once through kinematics' library-internal header src/kinematics/urdf_model.hpp.
target_include_directories(multiarm_scene PRIVATE ${PROJECT_SOURCE_DIR}/src)
