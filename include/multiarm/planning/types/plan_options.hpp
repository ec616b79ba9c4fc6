#pragma once
/// @file
/// Options of one planning call (`plan(scene, problem, options)`): which strategy, which joint
/// profile, which OMPL planner, limits on time, the seed, certification settings and the
/// priority order of the robots. Shared by every strategy.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "multiarm/planning/types/certification_settings.hpp"
#include "multiarm/planning/types/limit_scaling.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::planning::types {

/// The collision-avoidance strategies of thesis ch. 4 (and the reactive baseline of ch. 5).
enum class Strategy {
  TimeAdjustment,    ///< fixed paths, adjusted timing: collision map, minimum delay, space-time search
  PathModification,  ///< an OMPL planner in the composite space changes the paths
  Reactive,          ///< the thesis's minimum-distance deviation (sec. 5.4), a baseline
  Auto,              ///< time adjustment first; path modification when timing alone cannot help
};

/// "time-adjust", "path-modify", "reactive", "auto" (the CLI spellings).
std::string strategyName(Strategy strategy);
/// Inverse of strategyName(); also accepts "time-adjustment", "path-modification".
/// @throws multiarm::Error naming `what` and the value otherwise.
Strategy parseStrategy(const std::string& text, const std::string& what = "strategy");

/// How the time-adjustment strategy picks a schedule on the collision map.
enum class ScheduleMethod {
  Best,          ///< both below, keep the shorter makespan (default)
  MinimumDelay,  ///< Chang's minimum time delay: one robot starts Δ later, both keep their own timing
  SpaceTime,     ///< Wu's space/time graph: least-makespan monotone path, robots may wait or slow down
};

/// "best", "delay", "space-time". parseScheduleMethod() throws multiarm::Error naming `what`.
std::string scheduleMethodName(ScheduleMethod method);
ScheduleMethod parseScheduleMethod(const std::string& text, const std::string& what = "schedule");

/// Settings of the time-adjustment strategy.
struct TimeAdjustmentOptions {
  ScheduleMethod schedule = ScheduleMethod::Best;
  /// Depth of the collision map's quadtree: finest cells are 2^-depth of each axis (7 → 128×128).
  int map_depth = 7;
  /// Finest cells of clearance kept around the space-time path so that its C2 smoothing (a
  /// window spanning this many cells in time) stays in certified free cells. 0: automatic, a
  /// window long enough to stop from the nominal speed at the acceleration limit
  /// (2 max_j v̂_j / a_max_j), so the smoothed timing rarely needs a slow-down.
  int smoothing_cells = 0;
  /// Bisection steps that shrink the minimum delay below the map's cell size, each checked in
  /// continuous time against the clearance itself (refineDelay); 0 keeps the map's delay.
  int delay_refinement_steps = 6;
};

/// The joint profile of a planning call and of fixed paths unless one is given (one constant
/// for PlanOptions, FixedPathsRequest and the `multiarm plan` command).
inline constexpr trajectory::ProfileType kDefaultProfile = trajectory::ProfileType::CubicSpline;

/// Path modification blends the repaired path's corners within this distance of the polyline
/// [joint units, composite space] (issue #15); PlanOptions and PathModificationOptions share it.
inline constexpr double kDefaultBlendTolerance = 0.05;

/// Most threads a planning call takes (PlanOptions::threads).
inline constexpr int kMaxThreads = 256;

/// Everything a planning call needs besides the scene and the problem.
struct PlanOptions {
  Strategy strategy = Strategy::Auto;
  /// Joint profile joining each robot's knots (thesis ch. 3); also used to smooth plans. The
  /// `multiarm plan` command's default too (it reads this one).
  trajectory::ProfileType profile = kDefaultProfile;
  /// OMPL planner for strategies that call one (see planner_factory.hpp for the names).
  std::string planner = "RRTConnect";
  double time_limit_s = 5.0;  ///< wall-clock budget of the planning call [s]
  std::uint32_t seed = 1;     ///< every random choice derives from it
  CertificationSettings certification;
  /// Priority order of the robots (scene indices, highest priority first) for prioritized
  /// strategies; empty: the strategy tries the obvious orders (scene order, reversed, ...).
  std::vector<int> priority;
  TimeAdjustmentOptions time_adjustment;
  /// The reactive rule's trigger (minimum) distance [m]; 0: the scene's, else the default from
  /// the robots' stopping distance (reactive.hpp).
  double reactive_trigger_distance_m = 0.0;
  /// Path modification: corners of the repaired path blended within this distance of the
  /// polyline [joint units, composite space], then timed (smooth_path_timing); 0: rest at the
  /// planner's corners.
  double blend_tolerance = kDefaultBlendTolerance;
  /// Path modification: time the blended path with the smoothest of a family of timings (0.25 to
  /// 0.7 of the acceleration limits) that is no longer than resting at the planner's corners
  /// (PathModificationOptions::smooth_timing); false: the fastest, time-optimal jerk-limited one.
  bool smooth_path_timing = true;
  /// Path modification: the fractions of the joint limits its time-optimal timing uses.
  LimitScaling path_modification_scaling;
  /// Keep the time-adjustment run's coordination steps (their collision maps) in
  /// PlanResult::coordination, so that the map of the plan that was made can be drawn.
  bool keep_collision_map = false;
  /// Threads of the call [count]: the collision maps' subtrees and the certification's robot
  /// groups run in parallel, each thread on its own CollisionWorld copy; 0: every core. The
  /// plan is the same for any value (tests compare 1 and 2 bit for bit).
  int threads = 0;
  /// > 0: record PlanResult::distance_series (the robot–robot minimum distance at
  /// planSampleTimes(result, dt)) with the plan's own collision model [s]; 0: none.
  double distance_series_dt_s = 0.0;
  /// Optional cancel flag: once another thread sets it, every check of the call's deadline
  /// (Deadline::passed) is true, so the call ends at its next check as Failed with the reason
  /// "cancelled during <phase>". Null: not cancellable.
  std::shared_ptr<const std::atomic<bool>> cancel;
};

/// The certification settings of a plan: options.certification, with the jerk check on for the
/// time-optimal profile (which enforces the jerk limits).
CertificationSettings certificationFor(const PlanOptions& options);

/// Checks @p options against a scene of @p robot_count robots (time limit, map depth, priority
/// permutation, distance-series step); plan() calls it once per call.
/// @throws multiarm::Error naming the option and the value.
void validatePlanOptions(const PlanOptions& options, int robot_count);

}  // namespace multiarm::planning::types
