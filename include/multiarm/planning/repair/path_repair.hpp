#pragma once
/// @file
/// Path repair, the geometric core of strategy B (path modification, thesis ch. 4): only the
/// conflict windows (conflict_window.hpp) of a sampled synchronous execution are replanned:
/// for each, an OMPL geometric planner in the composite space (RRTConnect by default, any
/// planner_factory.hpp name) connects the last free composite state before the window to the
/// first free one after it under the space information's motion validator (the certified
/// one), and the detour, shortened by OMPL's PathSimplifier under the same validator, is
/// spliced in. A failed local repair widens its window; when every widening fails, the whole
/// motion is planned start to goal in the composite space. Used by the path-modification
/// strategy and by the fixed paths' static detours (a single robot against the static scene).

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/SpaceInformation.h>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/plan_options.hpp"

namespace multiarm::scene {
class Scene;
}  // namespace multiarm::scene

namespace multiarm::planning::repair {

/// Settings of path repair and of the path-modification strategy (defaults used by plan()).
struct PathModificationOptions {
  int path_samples = 17;  ///< samples of the synchronous execution (conflict windows are unions of their segments)
  int max_widenings = 3;  ///< widenings of a window before the start-to-goal fallback
  int widen_step = 2;     ///< samples added on each side of a window per widening
  /// Wall-clock budget of one local attempt [s] (the caller's termination condition still
  /// ends it earlier); what a failed attempt leaves is kept for widenings and the fallback.
  double attempt_time_s = 0.5;
  bool simplify = true;  ///< shorten each detour with OMPL's PathSimplifier (certified validator)
  /// Composite joint indices each detour tries to hold still where the window's entry and exit
  /// agree on them: after the planner and a vertex reduction, every interior vertex takes the
  /// entry value of those joints, kept when the motion validator accepts every segment of the
  /// result (one attempt per detour; needs `simplify`). A planner's random samples leave e.g. a
  /// wrist wandering, which lengthens the motion and makes every certified check of it costlier.
  std::vector<int> hold_joints;
  /// planPathModification: add every robot's revolute joints (a gantry's wrist, see
  /// revoluteJointIndices()) to hold_joints.
  bool hold_revolute_joints = true;
  int max_smoothing_refinements = 16;  ///< midpoint insertions of smoothAndCertify()
  /// planPathModification: the repaired path is blended at its corners within this distance of
  /// the polyline [joint units, composite space] and timed time-optimal and jerk-limited
  /// (smoothing/blended_timing.hpp); 0: stop at the planner's corners (smoothAndCertify).
  double blend_tolerance = types::kDefaultBlendTolerance;
  /// planPathModification: fractions of the joint limits the blended timing uses.
  types::LimitScaling scaling;
  /// planPathModification: time the blended path smoothly rather than time-optimally, within
  /// kSmoothTimingAllowance (1.1) times the makespan of resting at every corner of the path it
  /// blends (the shortcut path, each corner a stop): the first of blendedTiming()'s family that fits,
  /// slowed down to fill that makespan (far less jerk for a longer motion); false: time-optimal
  /// at the (scaled) limits.
  bool smooth_timing = true;
  /// planPathModification: before blending, drop the waypoints a certified straight segment
  /// can skip (shortcutWaypoints()), so that the blends are longer and fewer.
  bool shortcut_waypoints = true;
  /// planPathModification: conflict windows and detours are planned keeping the robots this much
  /// further apart than the safety distance [m] (not for obstacles), so that the result has
  /// clearance to spare for smoothing and certification steps longer than a hair's breadth.
  /// Falls back to the bare safety distance when the start or goal does not have the margin.
  double planning_margin_m = 0.02;
  /// Sample count of the fallback's fixed path when the planner is given a start and goal
  /// only (PathModificationPlanner with other states than the problem's): a straight line.
  int straight_line_samples = 9;
};

/// One replanned piece of the path.
struct PathRepair {
  int entry = 0;           ///< index of its first original sample (kept)
  int exit = 0;            ///< index of its last original sample (kept)
  int widenings = 0;       ///< how often the window was widened before this succeeded
  int first_waypoint = 0;  ///< index of the entry sample in PathModificationResult::waypoints
  int last_waypoint = 0;   ///< index of the exit sample there
};

/// The geometric outcome of path modification.
struct PathModificationResult {
  bool solved = false;
  std::string reason;                      ///< why not, when !solved
  std::vector<Eigen::VectorXd> waypoints;  ///< the composite path (start ... goal)
  std::vector<ConflictWindow> windows;     ///< conflict windows of the original path
  std::vector<PathRepair> repairs;         ///< the local repairs spliced in (empty after a fallback)
  bool fallback = false;                   ///< the whole path was planned start to goal
  int planner_calls = 0;                   ///< OMPL planner runs made
};

/// A robot that arrives at a waypoint, stays there while the others move on, and moves again
/// later (one that reached its goal and then makes way in a detour) comes to rest in the timed
/// motion however its corners are blended. Over each such stretch its positions are spread
/// between where it was before and where it goes after (in proportion to the composite path
/// length), when the motion validator of @p si accepts every segment of the stretch: it then
/// keeps moving. Returns the number of stretches changed; first and last waypoints, the
/// waypoint count and every other robot's positions stay as they were. planPathModification()
/// applies it to modifyPath()'s waypoints before timing them (modifyPath itself keeps the
/// original samples outside its repairs).
int flowThroughRests(const ::ompl::base::SpaceInformation& si, std::vector<Eigen::VectorXd>& waypoints);

/// Fewer, longer segments for corner blending, each accepted by the motion validator of @p si
/// (every segment of the result is certified as the original ones were; the robots'
/// coordination changes only where the validator accepts it). Three deterministic passes:
/// 1. from each kept waypoint, the next one kept is a far later waypoint one straight segment
///    reaches (found by doubling then bisection: reachable, not necessarily the farthest);
/// 2. two corners joined by one segment become one corner (at the point nearest to both
///    neighbouring lines, else at the segment's midpoint), repeated while any merge is accepted;
/// 3. a first or last segment shorter than its neighbour is lengthened: its corner slides half
///    (else a quarter) of the way along that neighbour.
/// First and last waypoints stay. A blend's half-length ℓ is capped by its segments (see
/// BlendedPath) and its squared jerk grows like ℓ⁻³: on the sand pool's crossing, acute and
/// obtuse (seeds 1-3) the 17-20 waypoints of a repaired path become 4-6. Returns the number of
/// waypoints removed. Once @p deadline passes, the passes stop where they are (the path keeps
/// the waypoints not yet shortcut, every segment still an accepted one); a passed deadline
/// leaves the path as it is.
int shortcutWaypoints(const ::ompl::base::SpaceInformation& si, std::vector<Eigen::VectorXd>& waypoints,
                      const types::Deadline& deadline = {});

/// Rest flags for smoothing @p result's waypoints (CompositeSmoothingRequest::stops): 1 at the
/// planner's corners — every waypoint of a repair (entry, detour vertices, exit), or every
/// waypoint after a start-to-goal fallback — so that the smoothed motion follows the certified
/// polyline there; 0 at the original samples kept between repairs.
std::vector<char> restAtPlannerCorners(const PathModificationResult& result);

/// Repairs @p original (sampled synchronous execution) in @p si, which must be set up with
/// the validity checker and motion validator to plan under. Planner names: plannerNames().
/// Random choices come from OMPL's RNGs: wrap the call in an OmplSeedScope for reproducibility.
/// @throws multiarm::Error on an unknown planner name or a path with fewer than two samples.
PathModificationResult modifyPath(const ::ompl::base::SpaceInformationPtr& si, const SynchronousPath& original,
                                  const std::string& planner, const ::ompl::base::PlannerTerminationCondition& ptc,
                                  const PathModificationOptions& options = {});

/// Composite indices of every robot's revolute joints (a gantry's wrist), in scene order: what
/// planPathModification() holds with hold_revolute_joints, for callers of modifyPath() or
/// PathModificationPlanner that want the same (PathModificationOptions::hold_joints).
std::vector<int> revoluteJointIndices(const scene::Scene& scene);

}  // namespace multiarm::planning::repair
