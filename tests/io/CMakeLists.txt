multiarm_add_test(io_tests
  SOURCES plan_json_test.cpp png_collision_map_test.cpp plan_file_test.cpp comparison_table_test.cpp atomic_file_test.cpp
          bench_shard_test.cpp ompl_log_test.cpp
  DEPENDS multiarm_io)

multiarm_add_test(json_guard_tests
  SOURCES json_guard_test.cpp
  DEPENDS multiarm_io)

multiarm_add_test(exact_trajectory_tests
  SOURCES exact_trajectory_test.cpp
  DEPENDS multiarm_io)
