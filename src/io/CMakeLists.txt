multiarm_add_module(io
  SOURCES
    atomic_file.cpp
    plan_json.cpp
    plan_file.cpp
    comparison_table.cpp
  DEPENDS multiarm_planning multiarm_collision multiarm_scene nlohmann_json::nlohmann_json)
