multiarm_add_test(scene_tests
  SOURCES
    scene_test.cpp
    bad_scene_test.cpp
    visual_only_test.cpp
    yaml_guard_test.cpp
    motion_horizon_test.cpp
    motion_quality_keys_test.cpp
    survey_loader_test.cpp
    tip_path_test.cpp
    gantry_row_test.cpp
  DEPENDS multiarm_scene)
