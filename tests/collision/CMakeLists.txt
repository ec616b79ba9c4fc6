multiarm_add_test(collision_tests
  SOURCES
    collision_world_test.cpp
    collision_type_test.cpp
    sand_pool_problems_test.cpp
  DEPENDS multiarm_collision)
