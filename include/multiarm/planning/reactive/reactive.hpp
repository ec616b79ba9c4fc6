#pragma once
/// @file
/// The thesis's reactive collision-avoidance rule (sec. 5.4), as a baseline: both robots follow
/// their profiled trajectories; the minimum distance between them (eq. 4.3, the nearest points
/// of the CollisionWorld) is measured every control period; once it drops below the *minimum
/// distance* of sec. 4.3 — the trigger distance, larger than the safety distance so that robot 2
/// has room to get away before the safety distance is broken — robot 2 moves away from robot 1 along the separating
/// direction (from robot 1's nearest point to its own), mapped to joint rates by damped resolved-rate inverse
/// kinematics of its nearest point; once clear again (with a small hysteresis) it returns to its original trajectory.
/// "Robot 2 changes its position and then continues to its old trajectory."
///
/// The trigger distance defaults to defaultTriggerDistance(): the safety distance plus what the
/// two robots close while robot 2 reverses its approach at its acceleration limit. Implemented
/// faithfully otherwise, weaknesses included: it only moves robot 2, and it ignores obstacles and limits beyond the
/// joint velocity/acceleration headroom left by the reference motion. Its result goes through the same certification as
/// every strategy (certification.hpp), and a failure is reported as such: status Failed, the first violation and its
/// time.
///
/// The deviation is an offset δ(t) added to robot 2's reference trajectory. δ is driven by a
/// piecewise-constant jerk held over each control period (a triple integrator), so δ — and the
/// commanded trajectory — is a C2 piecewise cubic; its velocity and acceleration use only the
/// headroom the reference leaves over the period and the next. After the references end, the
/// return keeps running until a quintic bringing δ, δ̇, δ̈ to rest at 0 fits the limits (within
/// ReactiveOptions::max_settle_time_s), and that quintic ends it. With more than two robots,
/// robot 2 reacts to the robot nearest to itself.

#include <string>
#include <vector>

#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::scene {
class Scene;
struct Problem;
}  // namespace multiarm::scene

namespace multiarm::planning::reactive {

/// Settings of the reactive rule.
struct ReactiveOptions {
  int reacting_robot = 1;  ///< scene index of "robot 2", the one that deviates
  /// Sec. 4.3's minimum distance: robot 2 starts deviating when the robots come closer [m].
  /// 0: the scene's `reactive.trigger_distance`, else defaultTriggerDistance(). Must not be
  /// below the safety distance.
  double trigger_distance_m = 0.0;
  double control_period_s = 0.01;  ///< distance measurement and jerk update period [s]
  /// Velocity tracking time constant of the deviation [s] (a few control periods).
  double response_time_s = 0.05;
  /// The deviation ends when the distance exceeds safety distance + this [m].
  double clear_hysteresis_m = 0.02;
  /// Gain of the return to the reference trajectory once clear [1/s].
  double return_gain = 1.0;
  /// Damping of the resolved-rate pseudo-inverse (thesis eq. 5.3, damped near singularities) [m].
  double damping = 0.05;
  /// Time after the reference ends during which the return may still settle [s].
  double max_settle_time_s = 20.0;
  /// The planning call's deadline (plan() passes PlanContext::deadline()): the simulation and
  /// the certification stop past it (certification.timed_out). Default: never.
  types::Deadline deadline;
};

/// Default trigger distance [m]: safety distance + (v₁ + v₂)(control period + response time) +
/// (v₁ + v₂)² / (2 a₂) — while robot 2 turns its approach speed v₂ into an escape at robot 1's
/// speed v₁ with its acceleration a₂, the gap closes by at most that. v_i and a_i are robot i's
/// largest prismatic joint velocity and smallest prismatic acceleration limit (tip speed along one
/// axis of a Cartesian robot); revolute joints are not counted.
double defaultTriggerDistance(const scene::Scene& scene, const ReactiveOptions& reactive);

/// What the rule did and what certification says about it.
struct ReactiveResult {
  /// One trajectory per robot (scene order): the references, robot 2's with the deviation.
  trajectory::RobotTrajectories trajectories;
  certification::CertificationResult certification;  ///< the shared certification of those trajectories
  /// Intervals [start, end] during which robot 2 was deviating (moving away) [s].
  std::vector<std::pair<double, double>> deviations;
  double min_distance_m = 0.0;      ///< smallest distance of the reacting robot's pairs at the control steps [m]
  double trigger_distance_m = 0.0;  ///< the trigger distance used [m]
  long distance_queries = 0;        ///< CollisionWorld::distance calls of the simulation
};

/// Simulates the rule on @p problem's profiled trajectories (profiledTrajectories with
/// options.profile) and certifies the result with options.certification.
/// @throws multiarm::Error on bad options (reacting robot out of range, non-positive periods)
///         or a problem not of this scene.
ReactiveResult reactiveDeviation(const scene::Scene& scene, const scene::Problem& problem,
                                 const types::PlanOptions& options, const ReactiveOptions& reactive = {});

/// reactiveDeviation() as a PlanResult: Solved only when certified; otherwise Failed with the
/// first violation and its time in the reason (trajectories then empty, as for every strategy).
types::PlanResult planReactive(const scene::Scene& scene, const scene::Problem& problem,
                               const types::PlanOptions& options, const ReactiveOptions& reactive = {});

}  // namespace multiarm::planning::reactive
