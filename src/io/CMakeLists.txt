find_package(ZLIB REQUIRED)  # PNG export of collision maps
multiarm_add_module(io
  SOURCES
    atomic_file.cpp
    plan_json.cpp
    png_collision_map.cpp
    collision_map_json.cpp
    json_guard.cpp
    plan_file.cpp
    comparison_table.cpp
    survey_json.cpp
    trajectory_check.cpp
    bench_shard.cpp
    ompl_log.cpp
  DEPENDS multiarm_planning multiarm_scene nlohmann_json::nlohmann_json ZLIB::ZLIB)
