multiarm_add_module(collision
  SOURCES
    collision_world.cpp
    box_distance.cpp
    collision_type.cpp
    synchronous_motion.cpp
  DEPENDS multiarm_core multiarm_kinematics multiarm_scene fcl ccd Eigen3::Eigen)
