multiarm_add_test(collision_tests
  SOURCES
    collision_world_test.cpp
    collision_world_fcl_test.cpp
    collision_type_test.cpp
    sand_pool_problems_test.cpp
    box_distance_test.cpp
    batched_narrow_phase_test.cpp
  DEPENDS multiarm_collision)
# box_distance_test.cpp and batched_narrow_phase_test.cpp test internal headers of src/collision.
target_include_directories(collision_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Its own binary: it interposes malloc.
multiarm_add_test(collision_allocation_tests
  SOURCES hot_path_allocation_test.cpp
  DEPENDS multiarm_collision)
