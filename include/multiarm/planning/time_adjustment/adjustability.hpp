#pragma once
/// @file
/// Is a problem time-adjustable? Decided by the certified collision map of the motion the planner
/// really executes (each robot's profiled fixed path, fixed_paths.hpp), not by the angle alone.
///
/// Thesis sec. 4.1 gives a blanket rule from the angle between the two tip paths at the first
/// collision: types 1-3 (acute, perpendicular, obtuse) can be avoided by timing, San-Diego and
/// head-on cannot. The rule is wrong both ways: a rear-end (San-Diego) case with a fast rear robot
/// whose goal lies behind the front robot's is solved by delaying the rear robot, and a 165-170°
/// (obtuse) pass along nearly one line has no schedule at all. So the rule's type is reported, the
/// map decides, and whether they agree is reported separately. `multiarm check` and `plan` classify
/// the same motion: time adjustment's profiled nominal trajectories.

#include <string>

#include "multiarm/collision/collision_type.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::time_adjustment {

/// What the sec. 4.1 rule and the collision map say about one problem.
struct TimeAdjustability {
  /// Sec. 4.1 type of the first robot-robot collision of the unadjusted profiled motion (None when
  /// the robots never touch), the same as PlanResult::collision_type of time adjustment.
  collision::CollisionType collision_type = collision::CollisionType::None;
  bool rule_time_adjustable = true;  ///< the sec. 4.1 angle rule: every type but San-Diego and head-on
  /// Every coordination step found a schedule on its certified collision map (a robot that never
  /// meets the others needs none). False as well when the fixed paths themselves fail.
  bool time_adjustable = false;
  bool rule_agrees = false;  ///< rule_time_adjustable == time_adjustable
  bool solved = false;       ///< time adjustment returned a certified plan
  std::string method;        ///< the schedule(s) used, e.g. "delay" (empty when not solved)
  double delay_s = 0.0;      ///< largest start delay of the solved plan [s]
  double makespan_s = 0.0;   ///< of the solved plan [s]
  std::string reason;        ///< why not solved (time adjustment's reason)
};

/// Runs time adjustment (timeAdjust, deterministic) on @p problem with @p options and reads the
/// verdicts off its maps. @throws multiarm::Error as timeAdjust does.
TimeAdjustability timeAdjustability(const scene::Scene& scene, const scene::Problem& problem,
                                    const types::PlanOptions& options = {});

}  // namespace multiarm::planning::time_adjustment
