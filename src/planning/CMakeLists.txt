find_package(ZLIB REQUIRED)  # PNG export of collision maps
multiarm_add_module(planning
  SOURCES
    composite_space.cpp
    motion_bound.cpp
    certified_segment.cpp
    state_validity.cpp
    certified_motion_validator.cpp
    space_information.cpp
    planner_factory.cpp
    composite_smoothing.cpp
    conflict_window.cpp
    fixed_paths.cpp
    path_modification.cpp
    path_modification_planner.cpp
    reactive.cpp
    # time adjustment and the shared plan types
    plan_options.cpp
    plan_result.cpp
    certification.cpp
    certification/verify_trajectories.cpp
    collision_map.cpp
    schedule.cpp
    time_adjustment.cpp
    time_adjust_planner.cpp
    plan.cpp
  DEPENDS multiarm_collision multiarm_scene multiarm_trajectory multiarm_kinematics ompl::ompl ZLIB::ZLIB)
