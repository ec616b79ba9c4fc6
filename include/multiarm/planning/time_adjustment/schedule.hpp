#pragma once
/// @file
/// Schedules on a collision map: how two robots (or a robot and a group whose timing is
/// already fixed) traverse their fixed paths in time without entering the map's obstacles.
///
/// Coordinates. Axis i of the map is robot i's path parameter s_i = τ_i / T_i, where τ_i is the
/// robot's *nominal time*: its own time-optimal trajectory P_i(τ), τ ∈ [0, T_i], respects its
/// velocity and acceleration limits. A schedule gives τ_i(t) with 0 ≤ dτ_i/dt ≤ 1 (a robot may
/// wait or move slower than nominal, never faster), so q_i(t) = P_i(τ_i(t)) never exceeds the
/// nominal velocity. The time to go from (τ1, τ2) to (τ1', τ2') is then at least
/// max(|τ1' − τ1|, |τ2' − τ2|): least-makespan scheduling is a shortest path in the L∞ metric.
///
/// - minimumDelaySchedule(): Chang's minimum time delay — both robots keep their nominal timing
///   and one starts Δ later; Δ is the exact least value (for the certified map) that keeps the
///   line τ_later = τ_other − Δ (with both ends at rest) out of every obstacle cell.
/// - spaceTimeSchedule(): Wu's space/time graph — the least-makespan monotone path from (0,0)
///   to (T1,T2) through the free cells, robots moving forward, waiting, or slower. The graph
///   over a uniform grid in nominal time is a DAG (moves only increase τ), so one dynamic-
///   programming sweep gives the exact optimum on the grid in O(cells), with no priority queue.
/// - smoothTiming(): the C2 velocity profile τ_s(t) of a schedule (see there).

#include <string>
#include <vector>

#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::planning::time_adjustment {

/// One axis of a map as a schedule sees it.
struct AxisTiming {
  double duration_s = 0.0;  ///< T_i: nominal time to traverse the whole path, > 0 [s]
  /// false: this axis keeps its nominal timing τ(t) = t (a group whose trajectories are already
  /// fixed in prioritized planning); only the other axis waits, slows or is delayed.
  bool adjustable = true;
};

/// A schedule: the polyline of both axes' nominal times against real time.
struct Schedule {
  bool found = false;
  std::string reason;       ///< why not found
  std::string method;       ///< "delay" or "space-time"
  double makespan_s = 0.0;  ///< real time when both axes reach their ends [s]
  /// Polyline vertices: real time t_k [s] and nominal times τ1_k, τ2_k [s]; linear in between.
  std::vector<double> t, tau1, tau2;
  /// Minimum delay only: the delayed axis (0 or 1, -1 none) and its delay Δ [s].
  int delayed_axis = -1;
  double delay_s = 0.0;
  /// Space-time only: grid step in nominal time [s] and cells kept free around the path.
  double grid_step_s = 0.0;
  int margin_cells = 0;

  /// The curve in map coordinates (s_i = τ_i / T_i), for writeCollisionMapImage().
  MapCurve curve(const AxisTiming& axis1, const AxisTiming& axis2) const;
};

/// Chang's minimum time delay (see file comment). Tries delaying axis 2 and, when axis 1 is
/// adjustable too, axis 1; keeps the shorter makespan (the smaller delay on a tie).
/// Not found when no delay works (e.g. one robot's start or goal pose blocks the other's path).
/// @throws multiarm::Error on a non-positive duration.
Schedule minimumDelaySchedule(const CollisionMap& map, const AxisTiming& axis1, const AxisTiming& axis2);

/// The delay schedule with a given delay: axis @p delayed_axis (0 or 1) starts @p delay_s later,
/// both keep their nominal timing. @throws multiarm::Error on a bad axis, delay or duration.
Schedule delaySchedule(const AxisTiming& axis1, const AxisTiming& axis2, int delayed_axis, double delay_s);

/// Continuous-time check of a schedule's polyline against the clearance function itself, not
/// the map's cells: distance stepping along t, each step no longer than the clearance divided by
/// the fastest rate at which the displacement bounds let it change (so nothing between the
/// evaluations is missed). False at the first evaluation with clearance <= min_clearance [m],
/// or when a step would have to be shorter than 10 µs.
bool scheduleFree(const Schedule& schedule, const AxisTiming& axis1, const AxisTiming& axis2,
                  const ClearanceFunction& clearance, const DisplacementBound& bound1, const DisplacementBound& bound2,
                  double min_clearance = 1e-6, double max_step_s = 0.25);

/// Shrinks a minimum-delay schedule's delay below the map's cell resolution: bisection on Δ in
/// [Δ_map − lower_cells cells, Δ_map] with scheduleFree() as the oracle (sound: every accepted Δ
/// is checked in continuous time, keeping 1 mm of clearance). Returns the schedule with the least accepted Δ (the input
/// when nothing smaller passes). @p iterations bisection steps.
Schedule refineDelay(const Schedule& delay, const AxisTiming& axis1, const AxisTiming& axis2, int map_resolution,
                     const ClearanceFunction& clearance, const DisplacementBound& bound1,
                     const DisplacementBound& bound2, int iterations = 5, int lower_cells = 4);

/// Settings of spaceTimeSchedule().
struct SpaceTimeRequest {
  /// Grid step in nominal time = min(T1, T2) / cells_per_short_axis (default: the map's resolution).
  int cells_per_short_axis = 0;
  /// The path keeps this many grid cells (Chebyshev) of free space around it, so that
  /// smoothTiming() with window = margin_cells · grid step keeps it inside free cells.
  int margin_cells = 2;
};

/// Wu's space/time search (see file comment). Not found when no monotone free path exists.
/// @throws multiarm::Error on a non-positive duration or bad request values.
Schedule spaceTimeSchedule(const CollisionMap& map, const AxisTiming& axis1, const AxisTiming& axis2,
                           const SpaceTimeRequest& request = {});

/// The C2 nominal-time profile τ_s(t) of one axis of a schedule: the polyline τ(t) filtered by
/// a causal triangular kernel of support [0, window] (two box filters of window/2). Each point
/// of the smoothed 2-D curve is a weighted mean of polyline points of the last `window` seconds,
/// so it stays within L∞ distance `window` (in nominal time) of the polyline — inside the
/// free cells when the path keeps margin_cells ≥ window / grid step. τ_s starts at 0 with zero
/// rate, reaches the polyline's last value with zero rate `window` after the polyline's end,
/// and 0 ≤ dτ_s/dt ≤ 1. window = 0 returns the polyline itself (piecewise linear).
/// @throws multiarm::Error on fewer than 2 vertices, decreasing times or a negative window.
trajectory::PiecewisePolynomial smoothTiming(const std::vector<double>& t, const std::vector<double>& tau,
                                             double window);

/// The joint trajectory q(t) = P(τ(t)) of a robot whose nominal trajectory is @p nominal
/// (knots from 0 to T) run with the nominal-time profile @p timing (values within [0, T]),
/// as exact piecewise polynomials (coefficients composed, so peaks and jerk stay exact).
/// @throws multiarm::Error when timing leaves [0, T] by more than 1e-9 s.
trajectory::PiecewisePolynomial composeTiming(const trajectory::PiecewisePolynomial& nominal,
                                              const trajectory::PiecewisePolynomial& timing);

}  // namespace multiarm::planning::time_adjustment
