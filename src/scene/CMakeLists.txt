multiarm_add_module(scene
  SOURCES
    shape.cpp
    robot.cpp
    scene.cpp
    yaml_guard.cpp
    motion_horizon.cpp
  DEPENDS multiarm_core multiarm_kinematics Eigen3::Eigen yaml-cpp urdfdom::urdfdom_model)
