#pragma once
/// @file
/// Smoothing of composite paths: the waypoints of a plan in the composite space become one
/// time-parameterized trajectory per robot, all robots sharing the waypoint times so that
/// the coordination the planner found survives smoothing (thesis ch. 3 profiles: a cubic
/// spline through the waypoints by default; 4-3-4, 3-5-3 or five cubics where the path has
/// the four-knot shape start, lift-off, set-down, goal), time-scaled to every joint's
/// velocity and acceleration limits (section 1.3 check turned into a guarantee).
///
/// A cubic spline through a path that runs along a joint limit and then leaves it (a gantry
/// axis resting at its end stop while the planner's detour moves it) rings past the limit; no
/// refinement cures that, since C2 interpolation cannot turn a corner. Where the requested
/// profile leaves a joint's position range, smoothing therefore switches to a monotone quintic
/// Hermite interpolation of the same waypoints at the same shared times: per joint, waypoint
/// velocities by the Fritsch–Butland rule (zero where the path turns, the harmonic mean of the
/// neighbouring slopes otherwise, never more than 1.5 times either slope), zero waypoint
/// accelerations. Each joint is then monotone between consecutive waypoints, so it stays
/// within their range and thus within its limits; the result is C2.
///
/// Smoothing can cut corners into obstacles. smoothAndCertify() certifies the result and,
/// where it fails, inserts the failing segment's midpoint as a waypoint (the straight
/// composite segment between two waypoints is what the planner's certified motion
/// validator proved free, so the midpoint pulls the curve back towards proven ground) and
/// repeats, a bounded number of times, before reporting failure.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace multiarm::scene {
class Scene;
}

namespace multiarm::planning::certification {
struct CertificationResult;
}  // namespace multiarm::planning::certification

namespace multiarm::planning::smoothing {

/// What to smooth.
struct CompositeSmoothingRequest {
  /// Composite joint vectors (Scene::totalDof() entries each), K ≥ 2, consecutive ones distinct
  /// (exact repeats are dropped).
  std::vector<Eigen::VectorXd> waypoints;
  /// Requested profile. 434 / 353 / five-cubic are used only when there are exactly four
  /// waypoints; otherwise (and for CubicSpline) a clamped cubic spline through all of them.
  trajectory::ProfileType profile = trajectory::ProfileType::CubicSpline;
  /// Composite velocity at the first / last waypoint [m/s or rad/s]; empty means zero. Non-zero
  /// end velocities are kept exactly (per-segment time scaling), which is what splicing a
  /// smoothed detour into a moving trajectory needs.
  Eigen::VectorXd start_velocity;
  Eigen::VectorXd end_velocity;
  double start_time = 0.0;  ///< time of the first waypoint [s]
  /// Scale each segment on its own (shorter, slower to compute) instead of one uniform factor.
  /// Forced on when an end velocity is non-zero.
  bool per_segment_scaling = false;
  /// Use the monotone quintic Hermite interpolation directly (see above); end velocities must
  /// then be zero.
  bool monotone = false;
  /// Empty, or one flag per waypoint: 1 = the monotone quintic comes to rest there. Between two
  /// consecutive rest waypoints every joint follows the same quintic time law, so the robots
  /// move exactly along the straight composite segment a certified motion validator accepted
  /// (no corner cutting at a planner's corners). The spline profiles ignore the flags.
  std::vector<char> stops;
};

/// Outcome of smoothing (no collision check yet).
struct CompositeSmoothingResult {
  bool ok = false;     ///< false: the limits cannot be met (e.g. an end velocity above a limit)
  std::string reason;  ///< why not, when !ok
  trajectory::ProfileType profile = trajectory::ProfileType::CubicSpline;  ///< the profile used
  bool monotone = false;  ///< the monotone quintic Hermite was used instead of `profile`
  /// One trajectory per robot (scene order), all with the same knot times.
  trajectory::RobotTrajectories robots;
  /// Time of each waypoint [s] (K entries; for five-cubic the two free interior knots are not
  /// waypoints and are not listed).
  std::vector<double> waypoint_times;
  std::vector<Eigen::VectorXd> waypoints;  ///< the waypoints actually used (repeats dropped)
  std::vector<char> stops;                 ///< their rest flags (all 0 when none were given)
};

/// A composite trajectory (Scene::totalDof() joints) as one trajectory per robot (scene order).
trajectory::RobotTrajectories splitByRobot(const scene::Scene& scene, const trajectory::JointTrajectory& all);

/// Smooths and time-scales a composite path (no certification).
/// Initial segment durations are the time the slowest joint needs at its velocity limit
/// (times 1.5, at least 1 ms), then the whole set is scaled to the limits (uniformly, or per
/// segment) with the trajectory module's exact peak computation. When the requested profile
/// leaves a joint's position limits (and the end velocities are zero), the monotone quintic
/// Hermite is used instead (`monotone` in the result).
/// @throws multiarm::Error on fewer than two distinct waypoints or a waypoint of the wrong size.
CompositeSmoothingResult smoothCompositePath(const scene::Scene& scene, const CompositeSmoothingRequest& request);

/// What a certifier says about a smoothed trajectory.
struct SmoothingVerdict {
  bool ok = false;
  /// Time of the first violation [s] (collision, safety distance or limit), when !ok.
  double first_violation_time = 0.0;
  /// True when the violation is not geometric (a velocity/acceleration/position limit or a
  /// discontinuity): inserting waypoints cannot fix that, so refinement stops.
  bool limit_violation = false;
  std::string reason;
};

/// A certification result (certification.hpp) as a smoothing verdict: a failure with
/// collision_free true is a limit or continuity violation; one that timed out ends the
/// refinement too (limit_violation).
SmoothingVerdict verdictOf(const certification::CertificationResult& certification);

/// Certifies one set of per-robot trajectories (the planning module's certification path).
using TrajectoryCertifier = std::function<SmoothingVerdict(const trajectory::RobotTrajectories&)>;

/// Result of smoothAndCertify().
struct CertifiedSmoothingResult {
  bool ok = false;                     ///< the last smoothing was accepted by the certifier
  std::string reason;                  ///< why not
  CompositeSmoothingResult smoothing;  ///< the last smoothing tried
  SmoothingVerdict verdict;            ///< the certifier's verdict on it
  int refinements = 0;                 ///< waypoints inserted before the end
};

/// Name of the profile a smoothing used: profileTypeName(), or "monotone-quintic".
std::string smoothingProfileName(const CompositeSmoothingResult& result);

/// Smooths, certifies, and on a collision or safety-distance failure inserts the midpoint of
/// the waypoint segment that contains the first violation time and repeats, at most
/// @p max_refinements times. Stops at once on a limit violation (see SmoothingVerdict).
CertifiedSmoothingResult smoothAndCertify(const scene::Scene& scene, CompositeSmoothingRequest request,
                                          const TrajectoryCertifier& certify, int max_refinements = 16);

}  // namespace multiarm::planning::smoothing
