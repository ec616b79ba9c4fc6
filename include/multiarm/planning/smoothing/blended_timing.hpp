#pragma once
/// @file
/// Certified corner blending of composite paths (issue #15): the waypoints of a plan become one
/// BlendedPath in the composite space (every corner blended inside a tolerance tube, all robots
/// sharing the path parameter, so the coordination the planner found survives), timed by the
/// time-optimal, jerk-limited profile (trajectory/time_optimal.hpp) under every joint's velocity,
/// acceleration and jerk limits, and certified. Where certification fails, the blend of the
/// corner nearest to the failure is halved (below 1/16 of its full size it is dropped: the path
/// stops at that corner and follows the polyline there, which the planner's certified motion
/// validator proved free), and the path is timed and certified again, until it certifies, no
/// corner is left to shrink, or the deadline passes.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "multiarm/planning/smoothing/composite_smoothing.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/limit_scaling.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::scene {
class Scene;
}

namespace multiarm::planning::smoothing {

/// What to blend and time.
struct BlendedTimingRequest {
  /// Composite joint vectors (Scene::totalDof() entries each), K ≥ 2, not all equal.
  std::vector<Eigen::VectorXd> waypoints;
  /// Largest distance of a blend from the polyline [joint units, Euclidean in the composite space].
  double tolerance = 0.05;
  /// Empty, or one flag per waypoint: 1 = never blend that corner (the motion rests there).
  std::vector<char> stops;
  int grid_intervals = 400;     ///< TOPP-RA grid (TimeOptimalRequest::grid_intervals)
  types::LimitScaling scaling;  ///< fractions of the velocity, acceleration and jerk limits the timing uses
  /// After it has passed (or the call was cancelled) no further timing or shrink is tried: the
  /// result is not ok and its reason names the time limit (timeLimitReason).
  types::Deadline deadline;
  /// Longest duration the timing may take [s]. Infinite (default): the time-optimal timing at
  /// the (scaled) limits. Finite: the smoothest timing of blendedTiming()'s family that is no
  /// longer (the time-optimal one when none is).
  double max_duration = std::numeric_limits<double>::infinity();
};

/// Outcome of blendAndCertify().
struct BlendedTimingResult {
  bool ok = false;                       ///< the last timing was accepted by the certifier
  std::string reason;                    ///< why not
  trajectory::RobotTrajectories robots;  ///< one per robot (scene order), from t = 0, at rest at both ends
  Eigen::VectorXd blend_scale;           ///< per waypoint: the blend scale used (0: stops there)
  int shrinks = 0;                       ///< blends halved or dropped before the end
  /// The fraction of the acceleration limits the chosen timing plans with (1: time-optimal).
  double acceleration_share = 1.0;
  SmoothingVerdict verdict;  ///< the certifier's verdict on the last timing
};

/// Distance interior waypoints keep from the joints' position limits in blendedTiming() [m or
/// rad]: the quintic pieces of the time-optimal timing match the blends only at their knots and
/// stray from them in between (1.5e-6 m measured on the sand pool's crossing), which must not
/// cross a limit the path runs along.
inline constexpr double kBlendLimitInset = 1e-4;

/// Moves every interior waypoint (not the first and last) of @p waypoints at least
/// kBlendLimitInset inside [lower, upper], joint by joint (joints whose range is narrower
/// than twice that are left alone).
void insetFromLimits(std::vector<Eigen::VectorXd>& waypoints, const Eigen::VectorXd& lower,
                     const Eigen::VectorXd& upper);

/// One member of the smooth timings of blendedTiming(): time-optimal under this fraction of the
/// acceleration limits, with a jerk filter at least this wide. Each gives 0.8 of the jerk limit
/// to the path's own q''' ṡ³ (slower through tight blends) and the rest to the jerk filter; the
/// velocity and jerk limits stay.
struct SmoothTiming {
  double acceleration_share;
  double min_filter_time;  ///< [s]
};
/// Smoothest first. The time-optimal timing of a blended path keeps switching between braking
/// and accelerating (at every blend whose q'' ṡ² caps its speed), and each switch costs about
/// 4 a² / T_f of squared jerk: hence a lower acceleration share and a wider filter T_f than the
/// time-optimal timing's. On the sand pool's five problems (seeds 1-3, shortcut waypoints) the
/// first member fits planPathModification()'s budget every time; {0.3, 1.5 s} before it did not
/// on head_on and san_diego seed 1 (built in vain) and was smoother only on some plans.
inline constexpr SmoothTiming kSmoothTimings[] = {{0.4, 1.5}, {0.5, 1.0}, {0.7, 0.5}};
inline constexpr double kSmoothPathJerkShare = 0.8;
/// planPathModification()'s budget for the smooth timing: this many times the makespan of
/// resting at every corner of the (shortcut) path it blends. The smooth timing fills it (see
/// blendedTiming()); 1.1 buys 1.1^5 = 1.6x less squared jerk than the rest-at-corners time itself.
inline constexpr double kSmoothTimingAllowance = 1.1;
/// TimeOptimalRequest::knot_spacing of the smooth timings [s] (before their uniform slow-down),
/// and their TOPP-RA grid (at most; grid_intervals otherwise). A smooth timing's wide filter
/// averages ṡ over 1-1.5 s, so neither a 0.5 s piece nor a grid half as fine changes it much
/// (squared jerk on the 15 sand-pool plans within 0.3x either way), and each halves the work of
/// the timing's checks, its certification and the report's figures: with both, planning costs
/// 1.24-1.47x resting at the corners instead of 1.5-1.7x (callgrind, docs/planning.md).
inline constexpr double kSmoothKnotSpacing = 0.5;
inline constexpr int kSmoothGridIntervals = 200;

/// Timing of the composite path through @p waypoints with blend scales @p scale
/// (BlendedPathRequest::blend_scale) under the scene's limits (velocity, acceleration and
/// Robot::jerk) times @p scaling, split per robot; interior waypoints inset from the position
/// limits (insetFromLimits). With an infinite @p max_duration the time-optimal, jerk-limited
/// timing; else the first of kSmoothTimings (knots kSmoothKnotSpacing apart, a grid of at most
/// kSmoothGridIntervals) whose timing is no longer than @p max_duration (a
/// member whose stage-1 duration plus filter already exceeds it is skipped unbuilt), slowed
/// down uniformly to last exactly @p max_duration (the rest of the budget buys smoothness:
/// squared jerk / k⁵), and with no more interior stops (countInteriorStops) than the path has
/// unblended corners times robots; the time-optimal one when none is. @p acceleration_share
/// (if given) receives the share used (1: time-optimal). Empty when @p deadline has passed before
/// a timing was chosen: it is asked before each member, before each robot's stop count (on a
/// motion of 2,000 s each count samples 2 million instants, most of blending's time on the sand
/// pool at a hundredth of its speed limits) and before the time-optimal timing.
/// @throws multiarm::Error as BlendedPath and timeOptimalTrajectory().
trajectory::RobotTrajectories blendedTiming(const scene::Scene& scene, const std::vector<Eigen::VectorXd>& waypoints,
                                            double tolerance, const Eigen::VectorXd& scale, int grid_intervals = 400,
                                            const types::LimitScaling& scaling = {},
                                            double max_duration = std::numeric_limits<double>::infinity(),
                                            double* acceleration_share = nullptr, const types::Deadline& deadline = {});

/// Blends, times, certifies and shrinks (see the file comment).
/// @throws multiarm::Error on fewer than two waypoints, a waypoint of the wrong size, all
/// waypoints equal, a stops vector of the wrong size or a bad tolerance.
BlendedTimingResult blendAndCertify(const scene::Scene& scene, const BlendedTimingRequest& request,
                                    const TrajectoryCertifier& certify);

}  // namespace multiarm::planning::smoothing
