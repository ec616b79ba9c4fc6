#pragma once
/// @file
/// Strategy A — time adjustment on fixed paths (thesis ch. 4, "time adjusting methods while
/// maintaining the given geometric path"; Lee & Lee's collision map, Chang's minimum time
/// delay, Wu's space/time graph; O'Donnell & Lozano-Pérez's coordination diagram, Kant &
/// Zucker's path–velocity decomposition).
///
/// 1. Paths: each robot's knots joined by the chosen profile and time-scaled to its limits, or,
///    where that path hits the static scene, a single-arm OMPL plan around the obstacles
///    (fixedPaths, fixed_paths.hpp) — the nominal trajectory P_i(τ), τ ∈ [0, T_i]; the path
///    parameter is s_i = τ_i / T_i. A knot in collision with the static scene is NoSolution.
/// 2. Collision map (collision_map.hpp) of the robot being scheduled against the robots already
///    scheduled, certified with the displacement bounds of motion_bound.hpp.
/// 3. Schedule (schedule.hpp): minimum delay and/or space-time search; the shorter makespan wins.
/// 4. Smoothing: the space-time timing is filtered to C2 (smoothTiming) inside the certified
///    cells, composed exactly with P_i (composeTiming), and all trajectories are slowed down
///    uniformly when an acceleration limit would be exceeded.
/// 5. Certification (certification.hpp) of the whole motion; a plan that fails is not solved.
///
/// N robots: prioritized. The first two robots of the priority order are coordinated as a pair
/// (both may wait or slow down); robot k > 2 is scheduled against the group 1…k−1 whose
/// timings are then fixed (its map's first axis is the group's time). A map counts only the
/// pairs (robot, scheduled robot), by robot-masked distance queries: robots not yet scheduled
/// get their own map later, the group's own clearance was proved before. Only the scheduled robots
/// whose swept boxes (swept_bounds.hpp) come within the safety distance of the robot's are on its
/// map; with none it gets no map and keeps its nominal timing (the step's method is "free"). Empty
/// PlanOptions::priority tries every order for up to 4 robots and keeps the shortest certified
/// makespan; beyond, leaders first (from the interacting pairs' maps: who must wait for whom), then
/// the scene order and its reverse, and the first order that certifies is the plan. The maps are
/// built on PlanOptions::threads threads (collision_map.hpp), the same for any count.
///
/// When no schedule exists the result is NoSolution with the reason and the sec. 4.1 type of
/// the synchronous motion's collision (head-on and San-Diego paths overlap, timing cannot help).

#include <optional>
#include <vector>

#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/schedule.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::planning::fixed_paths {
class PlanContext;
}  // namespace multiarm::planning::fixed_paths

namespace multiarm::planning::time_adjustment {

/// One step of the prioritized coordination: @p robot scheduled against @p fixed.
struct CoordinationStep {
  int robot = -1;           ///< scene index of the robot scheduled in this step (map axis 2)
  std::vector<int> fixed;   ///< scene indices of the robots on map axis 1 (one robot in the pair step)
  AxisTiming axis1, axis2;  ///< durations; axis1.adjustable only in the pair step
  std::optional<CollisionMap> map;
  Schedule delay;       ///< minimum-delay candidate (found == false when not tried or none)
  Schedule space_time;  ///< space-time candidate (found == false when not tried or none)
  Schedule chosen;      ///< the one used
};

/// Everything time adjustment computed, for plots, the CLI's --collision-map and tests.
struct TimeAdjustmentResult {
  types::PlanResult plan;
  trajectory::RobotTrajectories nominal;                ///< per robot, scene order: P_i
  std::vector<fixed_paths::FixedPathKind> fixed_kinds;  ///< per robot: how P_i was made (fixed_paths.hpp)
  std::vector<int> order;                               ///< the priority order used (scene indices)
  std::vector<CoordinationStep> steps;                  ///< one per robot after the first, in order
  double time_scale = 1.0;                              ///< uniform slow-down applied for acceleration limits
};

/// Runs the strategy (see file comment) and keeps its intermediate results.
/// @throws multiarm::Error when the problem does not belong to the scene or options are bad
///         (priority not a permutation of the robots, map depth out of range).
TimeAdjustmentResult timeAdjust(const scene::Scene& scene, const scene::Problem& problem,
                                const types::PlanOptions& options);

/// The strategy on @p context's fixed paths, collision model and classification (what plan()
/// calls; the result's report is completed by context.finish()). Honours context.stop between
/// priority orders.
TimeAdjustmentResult timeAdjust(fixed_paths::PlanContext& context);

/// Time-adjustment runs (timeAdjust) so far on the calling thread: what a caller compares
/// before and after some work to show that the work ran none.
long timeAdjustmentRuns();

/// The collision map of the fixed paths of robots 0 and 1 (scene order) with its schedules, as
/// time adjustment's first step would compute it — without certifying anything; for drawing the
/// map when the plan made none (path modification). nullopt with fewer than two robots.
/// @throws multiarm::Error when the fixed paths cannot be made (a knot in collision, ...).
std::optional<CoordinationStep> fixedPathCollisionMap(const scene::Scene& scene, const scene::Problem& problem,
                                                      const types::PlanOptions& options);

/// timeAdjust(...).plan: what plan() returns for Strategy::TimeAdjustment.
types::PlanResult planTimeAdjustment(const scene::Scene& scene, const scene::Problem& problem,
                                     const types::PlanOptions& options);

}  // namespace multiarm::planning::time_adjustment
