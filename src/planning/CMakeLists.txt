# Planning in layers, lowest first (a layer includes only the layers before it; the
# include_order test checks it): types < certification < smoothing < ompl < repair <
# fixed_paths < strategies (time_adjustment, path_modification, reactive) < the facade plan()
# < survey (GPR surveys: their transitions are problems for plan()) < ompl_planners.
multiarm_add_module(planning
  SOURCES
    types/plan_options.cpp
    types/plan_result.cpp
    types/tool_orientation.cpp
    types/limit_scaling.cpp
    certification/motion_bound.cpp
    certification/certified_segment.cpp
    certification/certification.cpp
    certification/verify_trajectories.cpp
    certification/verify_exact.cpp
    certification/distance_series.cpp
    certification/swept_bounds.cpp
    smoothing/composite_smoothing.cpp
    smoothing/blended_timing.cpp
    ompl/composite_space.cpp
    ompl/state_validity.cpp
    ompl/certified_motion_validator.cpp
    ompl/space_information.cpp
    ompl/planner_factory.cpp
    ompl/state_conversion.cpp
    repair/synchronous_path.cpp
    repair/conflict_window.cpp
    repair/path_repair.cpp
    fixed_paths/profiled_paths.cpp
    fixed_paths/fixed_paths.cpp
    fixed_paths/plan_context.cpp
    time_adjustment/collision_map.cpp
    time_adjustment/schedule.cpp
    time_adjustment/time_adjustment.cpp
    time_adjustment/coordination_pass.cpp
    time_adjustment/adjustability.cpp
    path_modification/path_modification.cpp
    reactive/reactive.cpp
    plan.cpp
    survey/survey_stations.cpp
    survey/acquisition_line.cpp
    survey/survey_traces.cpp
    survey/survey_plan.cpp
    survey/survey_check.cpp
    ompl_planners/time_adjust_planner.cpp
    ompl_planners/path_modification_planner.cpp
  DEPENDS multiarm_collision multiarm_scene multiarm_trajectory multiarm_kinematics ompl::ompl)
