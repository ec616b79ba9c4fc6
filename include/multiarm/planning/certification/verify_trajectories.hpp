#pragma once
/// @file
/// Independent verification of sampled robot trajectories (what `multiarm check --trajectory`
/// runs on a plan file, whatever planner wrote it): joint limits, continuity, the problem's start
/// and goal, and collisions in continuous time between the samples.
///
/// Collision: between two sample times each robot's motion stays within a_max h²/8 per joint of
/// the straight chord between its samples (any motion with |q̈| <= a_max does), so each chord is
/// certified by certifySegment() (certified_segment.hpp) with that deviation, turned into a
/// displacement by the motion bound, as padding. A robot is held at its first (last) sample
/// before (after) its own samples.
///
/// Continuity: necessary conditions for continuous q and q̇ with |q̈| <= a_max between samples:
/// |Δq̇| <= a_max Δt and |Δq − ½(q̇ᵢ + q̇ᵢ₊₁)Δt| <= a_max Δt²/4 (the trapezoid rule's error);
/// a robot whose samples end (or begin) while another still moves must be at rest there.

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::certification {

/// One robot's trajectory as samples (e.g. as read from a plan file by io::readPlanJson).
/// Vectors are in the robot's joint order (Robot::jointNames()).
struct SampledTrajectory {
  std::vector<double> t;                       ///< sample times [s]
  std::vector<Eigen::VectorXd> positions;      ///< [m or rad]
  std::vector<Eigen::VectorXd> velocities;     ///< [m/s or rad/s]
  std::vector<Eigen::VectorXd> accelerations;  ///< [m/s² or rad/s²]
};

/// One failed check: what failed where. Fields that do not apply stay empty.
struct Violation {
  std::string robot;                               ///< robot name, empty when not about one robot
  std::string joint;                               ///< joint name, empty when not about one joint
  double t = 0.0;                                  ///< time of the failure [s]
  std::string what;                                ///< human-readable description
  std::optional<double> value;                     ///< the offending value (its joint's unit)
  std::optional<double> limit;                     ///< the limit it broke (same unit)
  std::optional<std::array<std::string, 2>> pair;  ///< colliding bodies (`robot/link` or obstacle)
  std::optional<std::array<double, 2>> segment_t;  ///< the sample interval not certified free [s]
};

/// The violation of @p robot's joint @p joint at time @p t: @p what, the value found and the
/// limit it breaks (the sampled and the exact verifier name them alike).
Violation jointViolation(const scene::Robot& robot, int joint, double t, const std::string& what, double value,
                         double limit);

/// The outcome of one check: how many failures, and the first one.
struct CheckOutcome {
  long violations = 0;
  std::optional<Violation> first;
  bool ok() const { return violations == 0; }
  /// Counts a failure; keeps it when it is the first.
  void fail(Violation v);
};

/// The collision check and what it measured.
struct CollisionVerification : CheckOutcome {
  /// Why the check did not run (time stamps that do not increase); empty when it ran.
  std::string skipped;
  std::size_t samples = 0;      ///< distinct sample times of all robots
  long segments_certified = 0;  ///< chords between consecutive sample times checked
  long distance_queries = 0;    ///< CollisionWorld::distance calls made
  double min_robot_distance_m = std::numeric_limits<double>::infinity();     ///< [m]
  double min_self_distance_m = std::numeric_limits<double>::infinity();      ///< [m]
  double min_obstacle_distance_m = std::numeric_limits<double>::infinity();  ///< [m]
  /// verifyExactTrajectories(): the certification's minimum clearance (certification.hpp) [m];
  /// the three distances above are then not measured (+inf).
  double min_clearance_m = std::numeric_limits<double>::infinity();
  /// No violation, and the check ran.
  bool ok() const { return violations == 0 && skipped.empty(); }
};

/// Tolerances of verifyTrajectories() and the problem whose start and goal to check.
struct VerificationSettings {
  double position_tolerance = 1e-9;  ///< slack on position limits and continuity [m or rad]
  double limit_tolerance = 1e-6;     ///< relative slack on velocity/acceleration limits (peak <= limit·(1 + tol))
  double endpoint_tolerance = 1e-6;  ///< first/last positions vs the problem's start/goal [m or rad]
  /// A problem of the scene: the trajectories must start at its start and end at its goal.
  /// Unset: endpoints are not checked.
  std::optional<std::string> problem;
};

/// Everything verifyTrajectories() found.
struct TrajectoryVerification {
  bool ok = false;          ///< every check below passed
  double duration_s = 0.0;  ///< last sample time minus first, over all robots [s]
  CheckOutcome position_limits, velocity_limits, acceleration_limits, continuity;
  bool endpoints_checked = false;  ///< settings.problem was set
  CheckOutcome endpoints;
  CollisionVerification collision;
  /// Every sample of a robot with tool tolerances (tool_orientation_tolerance_deg,
  /// tool_yaw_tolerance_deg) within them, yaw from its first sample (tool_orientation.hpp); a
  /// failure names the robot, the time and the angle [deg].
  CheckOutcome tool_orientation;
  std::vector<double> worst_tilt_deg;  ///< per robot, over its samples [deg]
  std::vector<double> worst_yaw_deg;   ///< per robot, from its first sample's heading [deg]
  /// verifyExactTrajectories() with check_jerk: every joint's exact peak jerk within its limit.
  bool jerk_checked = false;
  CheckOutcome jerk_limits;
  /// verifyExactTrajectories() given the file's samples: each sample equals the polynomials at
  /// its time (what a viewer shows is what was certified).
  bool samples_checked = false;
  CheckOutcome samples_match;
};

/// Verifies @p trajectories (one per robot of @p scene, scene order) against the scene's joint
/// limits and collision model; see the file comment for what each check proves.
/// @throws multiarm::Error on a wrong robot count, a robot without samples, sample vectors of
/// the wrong size or count, or settings.problem not a problem of the scene.
TrajectoryVerification verifyTrajectories(const scene::Scene& scene, const std::vector<SampledTrajectory>& trajectories,
                                          const VerificationSettings& settings = {});

}  // namespace multiarm::planning::certification
