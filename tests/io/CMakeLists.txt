multiarm_add_test(io_tests
  SOURCES plan_json_test.cpp png_collision_map_test.cpp
  DEPENDS multiarm_io)
