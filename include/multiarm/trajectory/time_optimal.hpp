#pragma once
/// @file
/// Time-optimal, jerk-limited timing of a BlendedPath, rest to rest.
///
/// Stage 1 is time-optimal path parameterisation by reachability analysis (TOPP-RA):
/// H. Pham and Q.-C. Pham, "A New Approach to Time-Optimal Path Parameterization Based on
/// Reachability Analysis", IEEE Transactions on Robotics 34(3):645–659, 2018. The path
/// parameter is discretised, s_0 < … < s_N; in the variables x = ṡ² and u = s̈ (constant on
/// each interval, x_{i+1} = x_i + 2 Δ_i u_i) the joint limits at every grid point are linear:
///   |q'_j| √x ≤ v_j  and  |q'_j u + q''_j x| ≤ a_j.
/// The controllable sets K_N = {0}, K_i = {x : ∃u feasible with x + 2Δ_i u ∈ K_{i+1}} are
/// computed backward (each a two-variable LP, solved exactly by eliminating u), then a greedy
/// forward pass takes the largest u that stays controllable. Break points of the path (corners
/// without a blend) are grid points with x = 0; elsewhere a step may not land below half of what
/// one step from rest reaches (else an acceleration limit with a large q'' ṡ² term could leave,
/// deep in a tight blend, a single admissible u braking to x = 0 at an interior point, from
/// which the next step cannot move).
///
/// Stage 2 limits jerk (it is jerk-LIMITED, not jerk-time-optimal). Stage 1's s̈ jumps, so s(t)
/// is filtered by a moving average of width T_f (a FIR filter, as in Biagiotti & Melchiorri's FIR
/// trajectory generators): the filtered s(t) is C2 and piecewise cubic, with
/// s⃛ = (s̈(t) − s̈(t − T_f))/T_f. The path rests T_f at each break point, so the filtered motion
/// stops there too. The joint jerk is q⃛ = q''' ṡ³ + 3 q'' ṡ s̈ + q' s⃛: on a path with blends,
/// a share σ of each joint's jerk limit (path_jerk_share, default 1/2) goes to the path term
/// (stage 1 then also bounds |q'''_j| ṡ³ ≤ σ j_j) and the rest to the filter
/// (T_f = max_j a_j / ((1 − σ) j_j), or min_filter_time if longer); without blends the filter
/// has it all (T_f = max_j a_j / j_j). The joint trajectory q(s(t)) is then checked exactly
/// (segment extrema from polynomial roots) against every velocity, acceleration and jerk limit;
/// where a segment breaks one by more than 1 %, ṡ² of stage 1 is capped below its current value
/// over the stretch of path the filter mixed into that segment, and both stages run again. Each
/// round's trajectory, slowed down uniformly onto its limits (velocity /k, acceleration /k²,
/// jerk /k³), is valid; the shortest is returned, so the result always holds every limit.

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "multiarm/trajectory/blended_path.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::trajectory {

/// The default jerk limit is the acceleration limit divided by this time [s] (issue #15).
inline constexpr double kDefaultJerkTime = 0.25;

/// Limits and settings for timeOptimalTrajectory().
struct TimeOptimalRequest {
  Eigen::VectorXd max_velocity;      ///< per joint, > 0 [m/s or rad/s]; one entry: all joints
  Eigen::VectorXd max_acceleration;  ///< per joint, > 0 [m/s² or rad/s²]; one entry: all joints
  /// Per joint, > 0 [m/s³ or rad/s³]; one entry: all joints; empty: max_acceleration / kDefaultJerkTime.
  Eigen::VectorXd max_jerk;
  /// Number of TOPP-RA grid intervals over the whole path (≥ 2 per stretch between break points).
  int grid_intervals = 400;
  /// Stage-1/stage-2 rounds before the final uniform slow-down (≥ 0).
  int max_iterations = 30;
  /// Share of each joint's jerk limit a blended path's own term q''' ṡ³ may use, in (0, 1); the
  /// rest goes to the filter. A smaller share slows the motion through the blends.
  double path_jerk_share = 0.5;
  /// Smallest width of the jerk filter T_f [s] (0: the width the jerk budget needs). A wider
  /// filter spreads each change of s̈ over a longer time: less jerk, T_f − its default longer.
  double min_filter_time = 0.0;
  /// A caller that can use no timing longer than this [s]: once a round's trajectory (before its
  /// uniform slow-down) is longer, and no earlier round's fits, the rounds stop — later ones only
  /// slow stage 1 down — and the result has gave_up set. Infinite: never.
  double give_up_beyond = std::numeric_limits<double>::infinity();
  /// Least time between the output's knots away from the rests [s], >= 0.1 (the default): each
  /// piece is a quintic Hermite through q(s(t)) and its first two derivatives at its ends, so
  /// wider pieces stray further from the path between them (~1e-5 at 0.1 s on the sand pool's
  /// crossing) but make every later check of the trajectory cheaper (fewer pieces).
  double knot_spacing = 0.1;
  double start_time = 0.0;  ///< time of the first point [s]
};

/// Stage 1: the phase-plane profile ṡ(s) on the TOPP-RA grid.
struct PhaseProfile {
  std::vector<double> s;      ///< grid s_0 = 0 < … < s_N = length() [path units]
  std::vector<double> x;      ///< ṡ² at each grid point (0 at both ends and at break points)
  std::vector<double> u;      ///< s̈ on each interval (N entries)
  std::vector<double> x_max;  ///< upper end of the controllable set K_i
  std::vector<double> t;      ///< time at each grid point, t_0 = 0 [s]
  double duration = 0.0;      ///< t_N [s]
};

/// The result of timeOptimalTrajectory().
struct TimeOptimalResult {
  /// dof() joints, piecewise quintic (C2), from start_time at rest to the goal at rest;
  /// positions, velocities and accelerations of q(s(t)) are matched exactly at every knot.
  JointTrajectory trajectory;
  PhaseProfile phase;                 ///< the stage-1 profile (with stage 2's caps) it was made from
  double topp_duration = 0.0;         ///< stage 1 alone: the time-optimal duration under v, a only [s]
  double duration = 0.0;              ///< trajectory.duration() [s]
  double filter_time = 0.0;           ///< T_f [s]
  int iterations = 0;                 ///< the round it comes from (1: the first)
  double uniform_factor = 1.0;        ///< the final uniform slow-down k ≥ 1 (1: none needed)
  Eigen::VectorXd peak_velocity;      ///< exact per joint [unit/s]
  Eigen::VectorXd peak_acceleration;  ///< exact per joint [unit/s²]
  Eigen::VectorXd peak_jerk;          ///< exact per joint [unit/s³]
  /// A round was longer than give_up_beyond: trajectory is that round's, NOT checked against the
  /// limits (do not use it), and duration its duration.
  bool gave_up = false;
};

/// Stage 1 alone (TOPP-RA, no jerk limit): the time-optimal ṡ(s) under velocity and
/// acceleration limits. max_jerk and max_iterations are ignored.
/// @throws multiarm::Error as timeOptimalTrajectory().
PhaseProfile timeOptimalPhaseProfile(const BlendedPath& path, const TimeOptimalRequest& request);

/// Time-optimal, jerk-limited trajectory along `path` (both stages, see the file comment).
/// @throws multiarm::Error when a limit vector has neither 1 nor path.dof() entries, a limit is
/// not finite or ≤ 0, grid_intervals < 2 or max_iterations < 0; the message names the field,
/// the index and the value.
TimeOptimalResult timeOptimalTrajectory(const BlendedPath& path, const TimeOptimalRequest& request);

}  // namespace multiarm::trajectory
