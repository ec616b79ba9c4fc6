multiarm_add_test(collision_tests
  SOURCES
    collision_world_test.cpp
    collision_type_test.cpp
    sand_pool_problems_test.cpp
  DEPENDS multiarm_collision)

# Its own binary: it interposes malloc.
multiarm_add_test(collision_allocation_tests
  SOURCES hot_path_allocation_test.cpp
  DEPENDS multiarm_collision)
