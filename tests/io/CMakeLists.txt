multiarm_add_test(io_tests
  SOURCES plan_json_test.cpp plan_file_test.cpp comparison_table_test.cpp
  DEPENDS multiarm_io)
