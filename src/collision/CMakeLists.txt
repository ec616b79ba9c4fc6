multiarm_add_module(collision
  SOURCES
    collision_model.cpp
    collision_world.cpp
    world_distance.cpp
    shape_pair.cpp
    box_batch.cpp
    box_distance.cpp
    collision_type.cpp
    synchronous_motion.cpp
  DEPENDS multiarm_core multiarm_kinematics multiarm_scene fcl ccd Eigen3::Eigen)
# Highway: the batched narrow phase (box_batch.cpp), compiled for several instruction sets and
# dispatched at run time. box_batch.cpp re-includes itself by name (HWY_TARGET_INCLUDE).
target_link_libraries(multiarm_collision PRIVATE hwy::hwy)
target_include_directories(multiarm_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# No contraction into fused multiply-adds beyond the kernels' explicit ones: nearestVertex's
# values (the exact box distance) are then the same bits on every instruction set.
set_source_files_properties(box_batch.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
