multiarm_add_test(io_tests
  SOURCES plan_json_test.cpp
  DEPENDS multiarm_io)
