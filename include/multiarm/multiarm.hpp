#pragma once
/// @file
/// The umbrella header: every public multiarm header (one concept each), lowest module and
/// planning layer first. urdfdom types stay out (kinematics/urdf_pose.hpp is for the URDF readers).

#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/inverse_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "multiarm/kinematics/soa_operators.hpp"
#include "multiarm/kinematics/spatial.hpp"

#include "multiarm/trajectory/cartesian_path.hpp"
#include "multiarm/trajectory/cartesian_to_joint.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"
#include "multiarm/trajectory/profiles.hpp"
#include "multiarm/trajectory/time_scaling.hpp"
#include "multiarm/trajectory/tool_path.hpp"

#include "multiarm/scene/gantry_row.hpp"
#include "multiarm/scene/problem.hpp"
#include "multiarm/scene/robot.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/scene/shape.hpp"
#include "multiarm/scene/survey.hpp"
#include "multiarm/scene/tip_path.hpp"

#include "multiarm/collision/collision_model.hpp"
#include "multiarm/collision/collision_type.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"

#include "multiarm/planning/types/certification_settings.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/phase_clock.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/planning/types/plan_statistics.hpp"

#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/certification/distance_series.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"

#include "multiarm/planning/smoothing/composite_smoothing.hpp"

#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl/state_validity.hpp"

#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/planning/repair/synchronous_path.hpp"

#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/fixed_paths/plan_context.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"

#include "multiarm/planning/time_adjustment/adjustability.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/schedule.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

#include "multiarm/planning/path_modification/path_modification.hpp"

#include "multiarm/planning/reactive/reactive.hpp"

#include "multiarm/planning/plan.hpp"

#include "multiarm/planning/survey/acquisition_line.hpp"
#include "multiarm/planning/survey/survey_check.hpp"
#include "multiarm/planning/survey/survey_plan.hpp"
#include "multiarm/planning/survey/survey_stations.hpp"
#include "multiarm/planning/survey/survey_traces.hpp"

#include "multiarm/planning/ompl_planners/path_modification_planner.hpp"
#include "multiarm/planning/ompl_planners/time_adjust_planner.hpp"

#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/collision_map_json.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/io/png_collision_map.hpp"
#include "multiarm/io/survey_json.hpp"
