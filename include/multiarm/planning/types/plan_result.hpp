#pragma once
/// @file
/// The result of one planning call, shared by every strategy: a status with its reason, the
/// sec. 4.1 collision type that was found, one time-parameterized joint trajectory per robot
/// (evaluable at any t, sampled on demand) and a report of figures that every strategy fills
/// the same way (fillTrajectoryMetrics) so strategies can be compared.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/collision/collision_type.hpp"
#include "multiarm/planning/types/outcome.hpp"
#include "multiarm/planning/types/plan_statistics.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::scene {
class Scene;
}

namespace multiarm::planning::time_adjustment {
struct CoordinationStep;  // time_adjustment/time_adjustment.hpp (kept opaque at this layer)
}  // namespace multiarm::planning::time_adjustment

namespace multiarm::planning::types {

/// Outcome of a planning call.
enum class PlanStatus {
  Solved,      ///< trajectories found and certified in continuous time
  NoSolution,  ///< the strategy proved (or concluded) there is none; the reason says why
  Failed,      ///< the strategy gave up (time limit, planner failure, certification failed)
};

/// "solved", "no_solution", "failed" (the JSON spellings).
const char* toString(PlanStatus status);

/// The status of a plan whose inner step came to @p outcome: Done → Solved, Impossible →
/// NoSolution, GaveUp → Failed.
PlanStatus planStatus(Outcome outcome);

/// Wall-clock time of one phase of a planning call.
struct PhaseTime {
  std::string phase;     ///< e.g. "paths", "collision_map", "schedule", "smoothing", "certification"
  double seconds = 0.0;  ///< [s]
};

/// Figures of a plan. Per-robot vectors have one entry per robot, in scene order.
struct PlanReport {
  std::string strategy;  ///< strategyName() of the strategy that produced the plan
  std::string method;    ///< strategy detail, e.g. "delay" or "space-time", planner name
  /// The profile of the robots' fixed paths, the motion through the problem's knots that every
  /// strategy starts from (FixedPathsResult::profileUsed): the requested one, or
  /// "rest-at-knots" (every robot, or "434 (rest-at-knots for receiver)") when it could not
  /// be used. Path modification then smooths its repaired path with PlanResult::profile.
  std::string profile_used;
  /// Why the requested profile was not used, per robot ("" when it was; profileFallbackReason()).
  std::string profile_fallback_reason;
  double planning_time_s = 0.0;   ///< total wall-clock time of the call [s]
  std::vector<PhaseTime> phases;  ///< time split by phase [s]
  long collision_checks = 0;      ///< collision and distance queries made (planning + certification)
  double makespan_s = 0.0;        ///< time until the last robot stops [s]
  /// Minimum over the whole motion of the robot–robot distance minus the safety distance and
  /// of the robot–obstacle / self distances (certification.hpp) [m]; +inf if nothing to measure.
  double min_clearance_m = 0.0;
  bool certified = false;                          ///< the continuous-time certification passed
  std::vector<double> start_delays_s;              ///< per robot: time it waits before moving [s]
  std::vector<double> joint_path_length;           ///< per robot: ∫ ||q̇|| dt (mixed m and rad)
  std::vector<double> tip_path_length_m;           ///< per robot: length of the tip's path in the world [m]
  std::vector<double> peak_velocity_fraction;      ///< per robot: max_j max_t |q̇_j| / vmax_j
  std::vector<double> peak_acceleration_fraction;  ///< per robot: max_j max_t |q̈_j| / amax_j
  std::vector<double> integrated_squared_jerk;     ///< per robot: Σ_j ∫ (d³q_j/dt³)² dt
  /// Per robot: max_j max_t |d³q_j/dt³| / jerk limit_j (exact). Enforced (≤ 1) by the
  /// time-optimal profile only; for the thesis polynomials a figure.
  std::vector<double> peak_jerk_fraction;
  std::vector<int> interior_stops;     ///< per robot: countInteriorStops() of its trajectory
  std::vector<double> worst_tilt_deg;  ///< per robot: largest tilt of the tool from the vertical [deg]
  std::vector<double>
      worst_yaw_deg;  ///< per robot: largest turn of the tool about the vertical from its start heading [deg]

  PlanStatistics statistics;  ///< what the call built and queried
};

/// The robot–robot minimum distance along a plan (PlanOptions::distance_series_dt_s), measured
/// by planning with the plan's collision model (distanceSeries(), distance_series.hpp).
struct DistanceSeries {
  std::vector<double> t;           ///< sample times [s] (planSampleTimes)
  std::vector<double> distance_m;  ///< minimum robot–robot distance at t [m] (+inf: nothing to measure)
  std::vector<std::pair<std::string, std::string>> pairs;  ///< the closest bodies at t ("robot/link")
  /// The planning call's deadline passed before the series was complete: it is left empty (the
  /// plan itself is not affected).
  bool timed_out = false;
  bool empty() const { return t.empty(); }
};

/// The result of plan() and of every strategy.
struct PlanResult {
  PlanStatus status = PlanStatus::Failed;
  std::string reason;  ///< why not solved (empty when solved)
  /// Sec. 4.1 type of the robot–robot collision of the unadjusted (synchronous) motion;
  /// None when the robots do not meet.
  collision::CollisionType collision_type = collision::CollisionType::None;
  std::string scene;                     ///< scene name
  std::string problem;                   ///< problem name
  std::string profile;                   ///< trajectory::profileTypeName() of the profile used
  std::vector<std::string> robot_names;  ///< scene order
  /// One trajectory per robot (scene order), all starting at t = 0 and at rest after their end
  /// (PiecewisePolynomial clamps); empty unless status == Solved.
  trajectory::RobotTrajectories trajectories;
  PlanReport report;
  /// The time-adjustment run's coordination steps (each with its collision map), when
  /// PlanOptions::keep_collision_map and time adjustment ran (also when Auto then solved by
  /// path modification); null otherwise. Shared, so copies of the result stay cheap.
  std::shared_ptr<const std::vector<time_adjustment::CoordinationStep>> coordination;
  /// Filled when PlanOptions::distance_series_dt_s > 0 and there are trajectories.
  DistanceSeries distance_series;

  bool solved() const { return status == PlanStatus::Solved; }
  /// Composite joint vector (all robots, scene order) at time t [m or rad].
  /// @throws multiarm::Error when there are no trajectories.
  Eigen::VectorXd positionsAt(double t) const;
};

/// Speed below which a robot counts as stopped [m/s or rad/s, every joint] and the time it must
/// stay below it for a stop [s] (issue #15), and the sampling step of the count [s].
inline constexpr double kStopSpeed = 1e-3;
inline constexpr double kStopDuration = 0.01;
inline constexpr double kStopSampleStep = 1e-3;

/// Interior stops of @p trajectory: runs of samples (every kStopSampleStep and every knot) where
/// every joint is slower than kStopSpeed, lasting ≥ kStopDuration, strictly between the first and
/// the last sample where some joint is not.
int countInteriorStops(const trajectory::JointTrajectory& trajectory);

/// Sample times shared by every robot: 0, dt, 2dt, ... and the makespan (the longest
/// trajectory's end), so all robots' points line up. Empty when there are no trajectories.
/// @throws multiarm::Error when dt is not positive and finite.
std::vector<double> planSampleTimes(const PlanResult& result, double dt);

/// Fills makespan, joint/tip path lengths, peak velocity/acceleration fractions and integrated
/// squared jerk, peak jerk fractions, interior stops and worst tool tilt / yaw (sampled every
/// 10 ms and at every knot) of @p report from @p trajectories (one per robot of @p scene, scene order).
/// Peaks and jerk are exact (polynomial roots); path lengths are sampled every @p dt seconds.
/// @throws multiarm::Error when the count or a dof does not match the scene.
void fillTrajectoryMetrics(const scene::Scene& scene, const trajectory::RobotTrajectories& trajectories,
                           PlanReport& report, double dt = 1e-3);
/// Copies the figures fillTrajectoryMetrics fills from @p from to @p to (a report filled on
/// another thread, beside other work).
void copyTrajectoryMetrics(const PlanReport& from, PlanReport& to);
/// Adds the phase times of @p add to @p into, phase by phase (a new phase at the end).
void addPhases(const std::vector<PhaseTime>& add, std::vector<PhaseTime>& into);

}  // namespace multiarm::planning::types
