#include "multiarm/planning/time_adjustment/schedule.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::time_adjustment {

namespace tr = multiarm::trajectory;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMinStep = 1e-5;  // [s] smallest step of scheduleFree()
// [m] clearance a refined delay keeps, so that the final certification's steps stay reasonable.
constexpr double kRefineMargin = 1e-3;

void checkAxes(const AxisTiming& a1, const AxisTiming& a2, const char* who) {
  for (const AxisTiming* a : {&a1, &a2})
    if (!(a->duration_s > 0.0) || !std::isfinite(a->duration_s))
      throw Error(std::string(who) + ": axis duration_s must be finite and > 0, got " + formatValue(a->duration_s));
}

struct Interval {
  double lo, hi;
};

// Least Δ >= 0 delaying axis "late" while axis "early" keeps its timing (see schedule.hpp);
// rectangles are the blocked leaves in nominal-time coordinates (early, late). +inf if none.
double leastDelay(const std::vector<std::array<double, 4>>& rects, const std::vector<std::array<bool, 4>>& touches,
                  double t_early, double t_late) {
  std::vector<Interval> forbidden;
  forbidden.reserve(rects.size() * 2);
  for (std::size_t k = 0; k < rects.size(); ++k) {
    const auto& r = rects[k];    // a1, b1, a2, b2: early axis [a1,b1], late axis [a2,b2]
    const auto& e = touches[k];  // bottom (late = 0), top (late = T_late), right (early = T_early)
    // The late robot waiting at its start while the early one moves.
    if (e[0]) forbidden.push_back({r[0], kInf});
    // Both moving: points (x, x - Δ).
    forbidden.push_back({r[0] - r[3], r[1] - r[2]});
    // The early robot done, the late one still moving (Δ >= T_early - T_late).
    if (e[2]) forbidden.push_back({std::max(t_early - r[3], t_early - t_late), kInf});
    // The late robot done first (Δ <= T_early - T_late), the early one still moving.
    if (e[1]) {
      const double hi = std::min(r[1] - t_late, t_early - t_late);
      if (hi >= 0.0) forbidden.push_back({0.0, hi});
    }
  }
  std::sort(forbidden.begin(), forbidden.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  // Open complement: step just past a closed forbidden interval.
  const double eps = 1e-9 * (t_early + t_late) + 1e-9;
  double cand = 0.0;
  for (const Interval& f : forbidden) {
    if (f.hi < 0.0) continue;
    if (f.lo > cand) break;
    if (f.hi >= cand) cand = f.hi + eps;
    if (!std::isfinite(cand)) return kInf;
  }
  return cand;
}

Schedule delayPolyline(double t_early, double t_late, double delay, bool late_is_axis2) {
  Schedule s;
  s.found = true;
  s.method = "delay";
  s.delay_s = delay;
  s.delayed_axis = late_is_axis2 ? 1 : 0;
  s.makespan_s = std::max(t_early, t_late + delay);
  std::vector<double> times{0.0, delay, t_early, t_late + delay};
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::abs(a - b) < 1e-12; }),
              times.end());
  for (double t : times) {
    const double early = std::min(t, t_early), late = std::clamp(t - delay, 0.0, t_late);
    s.t.push_back(t);
    s.tau1.push_back(late_is_axis2 ? early : late);
    s.tau2.push_back(late_is_axis2 ? late : early);
  }
  return s;
}

}  // namespace

MapCurve Schedule::curve(const AxisTiming& axis1, const AxisTiming& axis2) const {
  MapCurve c;
  for (std::size_t k = 0; k < t.size(); ++k) {
    c.s1.push_back(tau1[k] / axis1.duration_s);
    c.s2.push_back(tau2[k] / axis2.duration_s);
  }
  return c;
}

Schedule minimumDelaySchedule(const CollisionMap& map, const AxisTiming& axis1, const AxisTiming& axis2) {
  checkAxes(axis1, axis2, "minimumDelaySchedule");
  const double T1 = axis1.duration_s, T2 = axis2.duration_s;
  const int n = map.resolution();
  const double h = map.cellSize();
  // Blocked leaves in (axis1, axis2) nominal time and their contacts with the map's edges.
  std::vector<std::array<double, 4>> r12, r21;
  std::vector<std::array<bool, 4>> e12, e21;
  for (const MapCell& c : map.leaves()) {
    if (c.free) continue;
    const double a1 = c.i * h * T1, b1 = (c.i + c.size) * h * T1, a2 = c.j * h * T2, b2 = (c.j + c.size) * h * T2;
    const bool left = c.i == 0, right = c.i + c.size == n, bottom = c.j == 0, top = c.j + c.size == n;
    r12.push_back({a1, b1, a2, b2});
    e12.push_back({bottom, top, right, false});
    r21.push_back({a2, b2, a1, b1});
    e21.push_back({left, right, top, false});
  }
  const double d2 = leastDelay(r12, e12, T1, T2);  // axis 2 waits
  const double d1 = axis1.adjustable && axis2.adjustable ? leastDelay(r21, e21, T2, T1) : kInf;
  if (!axis2.adjustable) {
    if (!std::isfinite(d1)) {
      Schedule s;
      s.method = "delay";
      s.reason = "no start delay of either robot avoids the collision map's obstacles";
      return s;
    }
  }
  if (!std::isfinite(d1) && !std::isfinite(d2)) {
    Schedule s;
    s.method = "delay";
    s.reason = axis1.adjustable ? "no start delay of either robot avoids the collision map's obstacles"
                                : "no start delay of the robot avoids the fixed robots (collision map)";
    return s;
  }
  const double m2 = std::isfinite(d2) ? std::max(T1, T2 + d2) : kInf;
  const double m1 = std::isfinite(d1) ? std::max(T2, T1 + d1) : kInf;
  if (m2 < m1 || (m2 == m1 && d2 <= d1)) return delayPolyline(T1, T2, d2, true);
  return delayPolyline(T2, T1, d1, false);
}

Schedule delaySchedule(const AxisTiming& axis1, const AxisTiming& axis2, int delayed_axis, double delay_s) {
  checkAxes(axis1, axis2, "delaySchedule");
  if (delayed_axis != 0 && delayed_axis != 1)
    throw Error("delaySchedule: delayed_axis must be 0 or 1, got " + std::to_string(delayed_axis));
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s))
    throw Error("delaySchedule: delay must be finite and >= 0, got " + formatValue(delay_s));
  return delayed_axis == 1 ? delayPolyline(axis1.duration_s, axis2.duration_s, delay_s, true)
                           : delayPolyline(axis2.duration_s, axis1.duration_s, delay_s, false);
}

bool scheduleFree(const Schedule& schedule, const AxisTiming& axis1, const AxisTiming& axis2,
                  const ClearanceFunction& clearance, const DisplacementBound& bound1, const DisplacementBound& bound2,
                  double min_clearance, double max_step_s) {
  if (!schedule.found || schedule.t.size() < 2) return false;
  const double T1 = axis1.duration_s, T2 = axis2.duration_s;
  // Fastest change of the clearance per second: both bounds' largest slopes per second of
  // nominal time (rates dτ/dt <= 1).
  const double rate = bound1.maxRate() / T1 + bound2.maxRate() / T2;
  const std::vector<double>& ts = schedule.t;
  std::size_t seg = 0;
  auto at = [&](double t, double& u1, double& u2) {
    while (seg + 2 < ts.size() && t > ts[seg + 1]) ++seg;
    const double dt = ts[seg + 1] - ts[seg];
    const double f = dt > 0 ? std::clamp((t - ts[seg]) / dt, 0.0, 1.0) : 1.0;
    u1 = (schedule.tau1[seg] + f * (schedule.tau1[seg + 1] - schedule.tau1[seg])) / T1;
    u2 = (schedule.tau2[seg] + f * (schedule.tau2[seg + 1] - schedule.tau2[seg])) / T2;
  };
  const double t_end = ts.back();
  for (double t = ts.front();;) {
    double u1, u2;
    at(t, u1, u2);
    const double c = clearance(u1, u2, rate * max_step_s + min_clearance);
    if (c <= min_clearance) return false;
    if (t >= t_end) return true;
    const double step = rate > 0 ? std::min(max_step_s, (c - min_clearance) / rate) : max_step_s;
    if (step < kMinStep) return false;  // too close to certify in reasonable steps: treat as blocked
    t = std::min(t_end, t + step);
  }
}

Schedule refineDelay(const Schedule& delay, const AxisTiming& axis1, const AxisTiming& axis2, int map_resolution,
                     const ClearanceFunction& clearance, const DisplacementBound& bound1,
                     const DisplacementBound& bound2, int iterations, int lower_cells) {
  if (!delay.found || delay.delayed_axis < 0 || delay.delay_s <= 0.0) return delay;
  const double cell = std::max(axis1.duration_s, axis2.duration_s) / std::max(1, map_resolution);
  double hi = delay.delay_s, lo = std::max(0.0, hi - lower_cells * cell);
  auto ok = [&](double d) {
    return scheduleFree(delaySchedule(axis1, axis2, delay.delayed_axis, d), axis1, axis2, clearance, bound1, bound2,
                        kRefineMargin);
  };
  if (ok(lo)) return delaySchedule(axis1, axis2, delay.delayed_axis, lo);
  if (!ok(hi)) return delay;  // the map's (cell-certified) delay stands
  for (int k = 0; k < iterations; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ok(mid) ? hi : lo) = mid;
  }
  return delaySchedule(axis1, axis2, delay.delayed_axis, hi);
}

Schedule spaceTimeSchedule(const CollisionMap& map, const AxisTiming& axis1, const AxisTiming& axis2,
                           const SpaceTimeRequest& request) {
  checkAxes(axis1, axis2, "spaceTimeSchedule");
  if (request.cells_per_short_axis < 0 || request.cells_per_short_axis > 8192)
    throw Error("SpaceTimeRequest.cells_per_short_axis must be in 0..8192, got " +
                std::to_string(request.cells_per_short_axis));
  if (request.margin_cells < 0 || request.margin_cells > 64)
    throw Error("SpaceTimeRequest.margin_cells must be in 0..64, got " + std::to_string(request.margin_cells));
  if (!axis1.adjustable && !axis2.adjustable) throw Error("spaceTimeSchedule: at least one axis must be adjustable");
  const double T1 = axis1.duration_s, T2 = axis2.duration_s;
  const int cells = request.cells_per_short_axis > 0 ? request.cells_per_short_axis : map.resolution();
  const double h = std::min(T1, T2) / cells;
  const int N1 = std::max(1, static_cast<int>(std::ceil(T1 / h - 1e-9)));
  const int N2 = std::max(1, static_cast<int>(std::ceil(T2 / h - 1e-9)));
  auto tau1 = [&](int i) { return std::min(i * h, T1); };
  auto tau2 = [&](int j) { return std::min(j * h, T2); };
  auto idx = [&](int i, int j) { return static_cast<std::size_t>(j) * N1 + i; };

  // Blocked grid cells, then dilated by the margin (separable max filter).
  std::vector<std::uint8_t> blocked(static_cast<std::size_t>(N1) * N2, 0), tmp(blocked.size(), 0);
  // Rasterize the obstacle leaves: a grid cell is blocked when its interior meets one. A cell
  // that only touches obstacle leaves on its border is free: each of its points is a limit of
  // interior points, which lie in the (finitely many, closed) free leaves.
  const double hm = map.cellSize();
  for (const MapCell& c : map.leaves()) {
    if (c.free) continue;
    const double a1 = c.i * hm * T1, b1 = (c.i + c.size) * hm * T1, a2 = c.j * hm * T2, b2 = (c.j + c.size) * hm * T2;
    const int i0 = std::max(0, static_cast<int>(std::floor(a1 / h + 1e-9)));
    const int i1 = std::min(N1 - 1, static_cast<int>(std::ceil(b1 / h - 1e-9)) - 1);
    const int j0 = std::max(0, static_cast<int>(std::floor(a2 / h + 1e-9)));
    const int j1 = std::min(N2 - 1, static_cast<int>(std::ceil(b2 / h - 1e-9)) - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) blocked[idx(i, j)] = 1;
  }
  const int m = request.margin_cells;
  if (m > 0 && !map.empty()) {
    // Dilation by a (2m+1)² window: a cell is blocked when the window holds a blocked cell,
    // counted with a 2-D prefix sum (O(cells), independent of m).
    const std::size_t PW = static_cast<std::size_t>(N1) + 1;
    std::vector<int> sum(PW * (N2 + 1), 0);
    for (int j = 0; j < N2; ++j)
      for (int i = 0; i < N1; ++i)
        sum[(j + 1) * PW + i + 1] = blocked[idx(i, j)] + sum[j * PW + i + 1] + sum[(j + 1) * PW + i] - sum[j * PW + i];
    for (int j = 0; j < N2; ++j)
      for (int i = 0; i < N1; ++i) {
        const int i0 = std::max(0, i - m), i1 = std::min(N1, i + m + 1), j0 = std::max(0, j - m),
                  j1 = std::min(N2, j + m + 1);
        tmp[idx(i, j)] = (sum[j1 * PW + i1] - sum[j0 * PW + i1] - sum[j1 * PW + i0] + sum[j0 * PW + i0]) > 0;
      }
    blocked.swap(tmp);
  }
  auto cellFree = [&](int i, int j) { return i >= 0 && j >= 0 && i < N1 && j < N2 && !blocked[idx(i, j)]; };

  Schedule out;
  out.method = "space-time";
  out.grid_step_s = h;
  out.margin_cells = m;
  if (!cellFree(0, 0) || !cellFree(N1 - 1, N2 - 1)) {
    out.reason = !cellFree(0, 0) ? "the start of the coordination space is blocked (the robots meet at their starts)"
                                 : "the end of the coordination space is blocked (the robots meet at their goals)";
    return out;
  }
  // DP over nodes (i, j), i in 0..N1, j in 0..N2: least time to reach each; moves only increase.
  const std::size_t W = static_cast<std::size_t>(N1) + 1;
  auto nidx = [&](int i, int j) { return static_cast<std::size_t>(j) * W + i; };
  std::vector<double> cost(W * (N2 + 1), kInf);
  std::vector<std::uint8_t> move(cost.size(),
                                 0);  // 1 diagonal, 2 from left (axis 2 waits), 3 from below (axis 1 waits)
  cost[nidx(0, 0)] = 0.0;
  // The loop below runs on every node (some 25 000 on the crossing): the steps' durations and a
  // copy of the grid with a blocked border are made once, so it tests no bounds. Same arithmetic.
  std::vector<double> d1s(static_cast<std::size_t>(N1) + 1, 0.0), d2s(static_cast<std::size_t>(N2) + 1, 0.0);
  for (int i = 1; i <= N1; ++i) d1s[static_cast<std::size_t>(i)] = tau1(i) - tau1(i - 1);
  for (int j = 1; j <= N2; ++j) d2s[static_cast<std::size_t>(j)] = tau2(j) - tau2(j - 1);
  const std::size_t FW = static_cast<std::size_t>(N1) + 2;  // free[(j + 1) * FW + i + 1]: cellFree(i, j)
  std::vector<std::uint8_t> free_cells(FW * (static_cast<std::size_t>(N2) + 2), 0);
  for (int j = 0; j < N2; ++j)
    for (int i = 0; i < N1; ++i) free_cells[(static_cast<std::size_t>(j) + 1) * FW + i + 1] = !blocked[idx(i, j)];
  for (int j = 0; j <= N2; ++j) {
    // Rows j - 1 and j of the padded grid, so that row_below[i] is cellFree(i - 1, j - 1).
    const std::uint8_t* row_below = &free_cells[static_cast<std::size_t>(j) * FW];
    const std::uint8_t* row_here = &free_cells[(static_cast<std::size_t>(j) + 1) * FW];
    const double d2 = d2s[static_cast<std::size_t>(j)];
    for (int i = 0; i <= N1; ++i) {
      if (i == 0 && j == 0) continue;
      double best = kInf;
      std::uint8_t how = 0;
      const double d1 = d1s[static_cast<std::size_t>(i)];
      const bool free_diag = row_below[i] != 0;  // cellFree(i - 1, j - 1)
      if (i > 0 && j > 0 && free_diag) {
        const bool ok = (axis1.adjustable || d2 <= d1 + 1e-12) && (axis2.adjustable || d1 <= d2 + 1e-12);
        const double c = cost[nidx(i - 1, j - 1)] + std::max(d1, d2);
        if (ok && c < best) best = c, how = 1;
      }
      if (i > 0 && (axis2.adjustable || j == N2) && (row_here[i] != 0 || free_diag)) {
        const double c = cost[nidx(i - 1, j)] + d1;
        if (c < best - 1e-12) best = c, how = 2;
      }
      if (j > 0 && (axis1.adjustable || i == N1) && (row_below[i + 1] != 0 || free_diag)) {
        const double c = cost[nidx(i, j - 1)] + d2;
        if (c < best - 1e-12) best = c, how = 3;
      }
      cost[nidx(i, j)] = best;
      move[nidx(i, j)] = how;
    }
  }
  if (!std::isfinite(cost[nidx(N1, N2)])) {
    out.reason =
        "no monotone path through the free part of the collision map (timing alone cannot separate the robots)";
    return out;
  }
  // Back-track, keeping only the vertices where the move type changes.
  std::vector<std::array<int, 2>> nodes;
  std::vector<std::uint8_t> kinds;
  for (int i = N1, j = N2; i > 0 || j > 0;) {
    nodes.push_back({i, j});
    const std::uint8_t how = move[nidx(i, j)];
    kinds.push_back(how);
    if (how == 1)
      --i, --j;
    else if (how == 2)
      --i;
    else
      --j;
  }
  nodes.push_back({0, 0});
  kinds.push_back(0);
  std::reverse(nodes.begin(), nodes.end());
  std::reverse(kinds.begin(), kinds.end());  // kinds[k]: move arriving at nodes[k]
  out.found = true;
  out.makespan_s = cost[nidx(N1, N2)];
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const bool last = k + 1 == nodes.size();
    // Keep a vertex when the next move differs from the one arriving here (or the rate changes at a clamp).
    if (k != 0 && !last && kinds[k + 1] == kinds[k]) {
      const auto [i, j] = nodes[k];
      const bool clamp_edge = (i == N1 - 1 || i == N1 || j == N2 - 1 || j == N2);
      if (!clamp_edge) continue;
    }
    const auto [i, j] = nodes[k];
    out.t.push_back(cost[nidx(i, j)]);
    out.tau1.push_back(tau1(i));
    out.tau2.push_back(tau2(j));
  }
  return out;
}

// ---------------------------------------------------------------- smoothing

namespace {
// (p + q u)^3 in ascending powers of u.
Eigen::Vector4d cube(double p, double q) { return {p * p * p, 3 * p * p * q, 3 * p * q * q, q * q * q}; }
}  // namespace

tr::PiecewisePolynomial smoothTiming(const std::vector<double>& t, const std::vector<double>& tau, double window) {
  if (t.size() < 2 || t.size() != tau.size())
    throw Error("smoothTiming: need >= 2 vertices with one tau each, got " + std::to_string(t.size()) + " times and " +
                std::to_string(tau.size()) + " values");
  if (!(window >= 0.0) || !std::isfinite(window))
    throw Error("smoothTiming: window must be >= 0, got " + formatValue(window));
  // Drop zero-length pieces; slopes of the rest.
  std::vector<double> tk{t[0]}, vk{tau[0]};
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k] < t[k - 1]) throw Error("smoothTiming: times decrease at vertex " + std::to_string(k));
    if (t[k] - tk.back() <= 1e-12) {
      vk.back() = tau[k];
      continue;
    }
    tk.push_back(t[k]);
    vk.push_back(tau[k]);
  }
  if (tk.size() < 2) return tr::PiecewisePolynomial::constant(tau.back(), t.front(), 1e-9);
  const std::size_t K = tk.size();
  std::vector<double> slope(K - 1);
  for (std::size_t k = 0; k + 1 < K; ++k) slope[k] = (vk[k + 1] - vk[k]) / (tk[k + 1] - tk[k]);
  if (window <= 0.0) {
    std::vector<Eigen::VectorXd> coeffs;
    for (std::size_t k = 0; k + 1 < K; ++k) coeffs.push_back(Eigen::Vector2d(vk[k], slope[k]));
    return tr::PiecewisePolynomial(tk, coeffs);
  }
  // τ(t) = τ_0 + Σ_k Δσ_k (t - t_k)_+, filtered term by term: R(x) = ∫ K(u) (x - u)_+ du.
  std::vector<double> dsig(K);
  for (std::size_t k = 0; k < K; ++k) dsig[k] = (k + 1 < K ? slope[k] : 0.0) - (k > 0 ? slope[k - 1] : 0.0);
  const double a = 0.5 * window, inv6a2 = 1.0 / (6.0 * a * a);
  std::vector<double> br;
  for (double x : tk) br.insert(br.end(), {x, x + a, x + 2 * a});
  std::sort(br.begin(), br.end());
  std::vector<double> knots;
  for (double x : br)
    if (knots.empty() || x - knots.back() > 1e-12 * std::max(1.0, std::abs(x))) knots.push_back(x);
  std::vector<Eigen::VectorXd> coeffs;
  for (std::size_t m = 0; m + 1 < knots.size(); ++m) {
    const double b0 = knots[m], mid = 0.5 * (knots[m] + knots[m + 1]);
    Eigen::Vector4d c(vk[0], 0, 0, 0);
    for (std::size_t k = 0; k < K; ++k) {
      if (dsig[k] == 0.0 || tk[k] >= mid) continue;
      const double x0 = b0 - tk[k], xm = mid - tk[k];
      Eigen::Vector4d term = Eigen::Vector4d::Zero();
      if (xm < a)
        term = cube(x0, 1.0) * inv6a2;
      else if (xm < 2 * a)
        term = Eigen::Vector4d(x0 - a, 1.0, 0, 0) + cube(2 * a - x0, -1.0) * inv6a2;
      else
        term = Eigen::Vector4d(x0 - a, 1.0, 0, 0);
      c += dsig[k] * term;
    }
    coeffs.push_back(c);
  }
  return tr::PiecewisePolynomial(knots, coeffs);
}

// ---------------------------------------------------------------- composition

namespace {

// Coefficients of c(u + delta) (Taylor shift).
Eigen::VectorXd shifted(const Eigen::VectorXd& c, double delta) {
  const int n = static_cast<int>(c.size());
  Eigen::VectorXd out = c;
  // Repeated synthetic division (Horner's shift), O(n²).
  for (int k = 0; k < n; ++k)
    for (int m = n - 2; m >= k; --m) out[m] += delta * out[m + 1];
  return out;
}

Eigen::VectorXd multiply(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(a.size() + b.size() - 1);
  for (int i = 0; i < a.size(); ++i)
    for (int j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

}  // namespace

tr::PiecewisePolynomial composeTiming(const tr::PiecewisePolynomial& nominal, const tr::PiecewisePolynomial& timing) {
  const double T0 = nominal.startTime(), T1 = nominal.endTime();
  const std::vector<double>& pk = nominal.knots();
  std::vector<double> knots{timing.startTime()};
  std::vector<Eigen::VectorXd> coeffs;
  auto emit = [&](double ta, double tb, int seg_timing) {
    if (tb - ta <= 1e-12) return false;
    const double tmid = 0.5 * (ta + tb);
    const double vmid = timing.position(tmid);
    if (vmid < T0 - 1e-9 || vmid > T1 + 1e-9)
      throw Error("composeTiming: timing value " + formatValue(vmid) + " at t = " + formatValue(tmid) +
                  " s leaves the nominal trajectory's [" + formatValue(T0) + ", " + formatValue(T1) + "]");
    const int s = nominal.segmentIndex(std::clamp(vmid, T0, T1));
    Eigen::VectorXd e = shifted(timing.coefficients(seg_timing), ta - timing.segmentStart(seg_timing));
    e[0] -= nominal.segmentStart(s);
    const Eigen::VectorXd& p = nominal.coefficients(s);
    Eigen::VectorXd r = Eigen::VectorXd::Constant(1, p[p.size() - 1]);
    for (int d = static_cast<int>(p.size()) - 2; d >= 0; --d) {
      r = multiply(r, e);
      r[0] += p[d];
    }
    coeffs.push_back(r);
    knots.push_back(tb);
    return true;
  };
  for (int m = 0; m < timing.segmentCount(); ++m) {
    const double ta = timing.segmentStart(m), tb = ta + timing.segmentDuration(m);
    const double va = timing.position(ta), vb = tr::poly::evaluate(timing.coefficients(m), tb - ta);
    // Split where the timing crosses a nominal knot (monotone timing: bisection).
    std::vector<double> cuts;
    const double lo = std::min(va, vb), hi = std::max(va, vb);
    for (double kappa : pk) {
      if (!(kappa > lo + 1e-12 && kappa < hi - 1e-12)) continue;
      double x0 = 0.0, x1 = tb - ta;
      const bool rising = vb > va;
      for (int it = 0; it < 200 && x1 - x0 > 1e-15 * std::max(1.0, tb); ++it) {
        const double xm = 0.5 * (x0 + x1);
        const double v = tr::poly::evaluate(timing.coefficients(m), xm);
        if ((v < kappa) == rising)
          x0 = xm;
        else
          x1 = xm;
      }
      cuts.push_back(ta + 0.5 * (x0 + x1));
    }
    std::sort(cuts.begin(), cuts.end());
    double start = knots.back();
    for (double c : cuts)
      if (c - start > 1e-12 && tb - c > 1e-12 && emit(start, c, m)) start = c;
    if (!emit(start, tb, m) && !coeffs.empty()) knots.back() = tb;  // absorb a sliver into the previous piece
  }
  if (coeffs.empty())
    return tr::PiecewisePolynomial::constant(nominal.position(timing.position(timing.startTime())), timing.startTime(),
                                             1e-9);
  return tr::PiecewisePolynomial(knots, coeffs);
}

}  // namespace multiarm::planning::time_adjustment
