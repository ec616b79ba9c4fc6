#pragma once
/// @file
/// The joint-space profiles of thesis ch. 3 (Fu, Gonzalez & Lee ch. 4): 4-3-4
/// (eqs. 3.4–3.28), 3-5-3 (eqs. 3.29–3.53), five cubics (section 3.2.3) and a clamped
/// cubic spline through any number of waypoints. Each is solved as ONE small linear
/// system (Eigen LU) whose matrix depends on the durations only, so all joints of an
/// arm share one factorization. The systems are derived from the boundary conditions
/// (positions at every knot; C2 continuity at every interior knot; v0, a0, vf, af at
/// the ends), not from the printed matrices (3.26)–(3.27) and the 3-5-3 C and y,
/// which carry typos.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::trajectory {

/// The profile families.
enum class ProfileType {
  FourThreeFour,   ///< "434": quartic, cubic, quartic; 4 knots, 3 durations
  ThreeFiveThree,  ///< "353": cubic, quintic, cubic; 4 knots, 3 durations
  FiveCubic,       ///< "five-cubic": 5 cubics; 4 knots, 5 durations (see below)
  CubicSpline,     ///< "spline": N knots, N−1 durations, N−1 cubics
  /// "time-optimal": not a fixed-duration polynomial system but the timing of a blended path
  /// (time_optimal.hpp, timeOptimalTrajectory()); solveProfile() rejects it.
  TimeOptimal,
};

/// "434", "353", "five-cubic", "spline", "time-optimal". @throws multiarm::Error on any other text (naming `what`).
ProfileType parseProfileType(const std::string& text, const std::string& what = "profile type");
/// The inverse of parseProfileType.
std::string profileTypeName(ProfileType type);
/// Number of knots the type takes (4), or −1 for the spline and time-optimal (any N ≥ 2).
int requiredKnotCount(ProfileType type);
/// Number of segments for `knot_count` knots: 3, 3, 5, or knot_count − 1 (spline and
/// time-optimal: the waypoint path's straight segments).
int segmentCountFor(ProfileType type, int knot_count);

/// Velocity and acceleration at both ends of a profile (thesis: "magnitudes v0, a0, vf, af").
struct BoundaryConditions {
  double v0 = 0.0;  ///< initial velocity [unit/s]
  double a0 = 0.0;  ///< initial acceleration [unit/s²]
  double vf = 0.0;  ///< final velocity [unit/s]
  double af = 0.0;  ///< final acceleration [unit/s²]
};

/// A profile for every joint of an arm at once, sharing the knot times.
///
/// Knots are θ0 (initial), θ1 (lift-off), θ2 (set-down), θf (final) for 434, 353 and
/// five-cubic; any N ≥ 2 waypoints for the spline.
///
/// Five-cubic: six points and five cubics θ0 → θ1 → p → q → θ2 → θf, where p and q are
/// two extra interior points between lift-off and set-down whose positions are free
/// (unknowns of the system), only C2 continuity is imposed there. `durations` gives
/// the five segment durations in that order.
///
/// Spline: a clamped cubic spline (C2), with v0 and vf imposed at the ends. A cubic
/// spline through N points has exactly enough freedom for the two end velocities, so
/// a0 and af cannot be imposed: they must be 0 in the request (meaning "not
/// imposed"), and the resulting end accelerations are whatever C2 interpolation gives
/// (use five-cubic when the end accelerations matter).
struct ProfileRequest {
  ProfileType type = ProfileType::FourThreeFour;
  /// dof × K knot positions [m or rad]: row j is joint j (K = 4, or N for the spline).
  Eigen::MatrixXd knots;
  /// Segment durations [s], all > 0 (3, 3, 5, or N−1 entries).
  Eigen::VectorXd durations;
  /// Empty: all zero; one entry: the same for every joint; else dof() entries.
  std::vector<BoundaryConditions> boundary;
  double start_time = 0.0;  ///< τ_0 [s]
  /// Spline only: also impose a0 and af, by adding two free points whose positions are unknowns
  /// of the system (only C2 continuity is imposed there) at the midpoints of the first and last
  /// knot intervals (Biagiotti & Melchiorri, Trajectory Planning for Automatic Machines and
  /// Robots, sec. 4.4.4); with two knots the one interval is split in thirds. The trajectory then
  /// has N+1 cubics, passes through every knot, and starts and ends with the accelerations given
  /// (zero by default: from rest to rest without an acceleration step).
  bool spline_end_accelerations = false;
};

/// Solves the profile for every joint (one factorization, dof right-hand sides).
/// @throws multiarm::Error on bad knot/duration counts, non-positive or non-finite
/// durations, non-finite knots or boundary values, non-zero a0/af for the spline, or a
/// singular system; the message names the field, the index and the value.
JointTrajectory solveProfile(const ProfileRequest& request);

/// One joint: `knots` has K entries. Same rules as solveProfile().
PiecewisePolynomial solveProfile(ProfileType type, const Eigen::Ref<const Eigen::VectorXd>& knots,
                                 const Eigen::Ref<const Eigen::VectorXd>& durations,
                                 const BoundaryConditions& boundary = {}, double start_time = 0.0);

/// 4-3-4 for one joint (eqs. 3.4–3.28): knots θ0, θ1, θ2, θf; durations t1, t2, tn.
PiecewisePolynomial profile434(const Eigen::Vector4d& knots, const Eigen::Vector3d& durations,
                               const BoundaryConditions& boundary = {});
/// 3-5-3 for one joint (eqs. 3.29–3.53).
PiecewisePolynomial profile353(const Eigen::Vector4d& knots, const Eigen::Vector3d& durations,
                               const BoundaryConditions& boundary = {});
/// Five cubics for one joint (section 3.2.3), five durations (see ProfileRequest).
PiecewisePolynomial profileFiveCubic(const Eigen::Vector4d& knots, const Eigen::Matrix<double, 5, 1>& durations,
                                     const BoundaryConditions& boundary = {});
/// Clamped cubic spline through `waypoints` (N ≥ 2) with N−1 durations, end velocities v0, vf.
PiecewisePolynomial cubicSpline(const Eigen::Ref<const Eigen::VectorXd>& waypoints,
                                const Eigen::Ref<const Eigen::VectorXd>& durations, double v0 = 0.0, double vf = 0.0);

}  // namespace multiarm::trajectory
