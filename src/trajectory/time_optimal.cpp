#include "multiarm/trajectory/time_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTinyTangent = 1e-12;  // |q'_j| below this: the joint does not move with s
constexpr double kMinSegment = 1e-3;    // rest instants closer than this are merged [s]
// Output knots are at least this far apart by default [s] (TimeOptimalRequest::knot_spacing; rest
// instants excepted): a quintic Hermite piece
// across several of the filtered motion's cubic pieces strays from the path by ~1e-5 (2e-5 at
// 0.2 s, 1.2e-6 at 1 ms, on the sand pool's crossing), inside the 1e-4 that interior waypoints keep
// from the joint limits, with 174 pieces instead of 787: the limit checks, the certification and
// the report's figures all go over every piece.
constexpr double kKnotSpacing = 0.1;
constexpr double kUniformSlack = 0.01;  // worst limit ratio left to the final uniform slow-down
constexpr double kCapFloor = 0.3;       // a stage-2 round lowers ṡ² by at most this factor ...
constexpr double kCapCeiling = 0.95;    // ... and at least by this one
constexpr double kFloorShare = 0.5;     // x_floor: this share of one step's reach from rest

struct Limits {
  Eigen::VectorXd v, a, j;
};

Eigen::VectorXd expandLimit(const Eigen::VectorXd& given, int dof, const char* name) {
  if (given.size() != 1 && given.size() != dof) {
    throw Error(std::string("time-optimal profile: ") + name + " has " + std::to_string(given.size()) +
                " entries, expected 1 or " + std::to_string(dof) + " (one per joint)");
  }
  for (Eigen::Index i = 0; i < given.size(); ++i) {
    if (!std::isfinite(given[i]) || given[i] <= 0.0) {
      throw Error(std::string("time-optimal profile: ") + name + "[" + std::to_string(i) +
                  "] = " + formatValue(given[i]) + ": must be finite and > 0");
    }
  }
  return given.size() == dof ? given : Eigen::VectorXd::Constant(dof, given[0]);
}

Limits validate(const BlendedPath& path, const TimeOptimalRequest& r) {
  Limits L;
  L.v = expandLimit(r.max_velocity, path.dof(), "max_velocity");
  L.a = expandLimit(r.max_acceleration, path.dof(), "max_acceleration");
  L.j = r.max_jerk.size() == 0 ? Eigen::VectorXd(L.a / kDefaultJerkTime)
                               : expandLimit(r.max_jerk, path.dof(), "max_jerk");
  if (r.grid_intervals < 2) {
    throw Error("time-optimal profile: grid_intervals = " + std::to_string(r.grid_intervals) + ": must be >= 2");
  }
  if (r.max_iterations < 0) {
    throw Error("time-optimal profile: max_iterations = " + std::to_string(r.max_iterations) + ": must be >= 0");
  }
  if (!(r.path_jerk_share > 0.0 && r.path_jerk_share < 1.0)) {
    throw Error("time-optimal profile: path_jerk_share = " + formatValue(r.path_jerk_share) + ": must be in (0, 1)");
  }
  if (!(r.min_filter_time >= 0.0 && std::isfinite(r.min_filter_time))) {
    throw Error("time-optimal profile: min_filter_time = " + formatValue(r.min_filter_time) +
                ": must be finite and >= 0");
  }
  if (!(r.knot_spacing >= kKnotSpacing && std::isfinite(r.knot_spacing))) {
    throw Error("time-optimal profile: knot_spacing = " + formatValue(r.knot_spacing) +
                ": must be finite and >= " + formatValue(kKnotSpacing));
  }
  if (!(r.give_up_beyond > 0.0)) {
    throw Error("time-optimal profile: give_up_beyond = " + formatValue(r.give_up_beyond) + ": must be > 0");
  }
  if (!std::isfinite(r.start_time)) throw Error("time-optimal profile: start_time = " + formatValue(r.start_time));
  return L;
}

/// The TOPP-RA grid: uniform within each stretch between break points (≥ 2 intervals each),
/// break points on the grid.
std::vector<double> makeGrid(const BlendedPath& path, int intervals, std::vector<char>& is_break) {
  std::vector<double> ends{0.0};
  for (double b : path.breakPoints()) ends.push_back(b);
  ends.push_back(path.length());
  std::vector<double> grid{0.0};
  is_break.assign(1, 0);
  for (size_t k = 0; k + 1 < ends.size(); ++k) {
    const double len = ends[k + 1] - ends[k];
    const int n = std::max(2, static_cast<int>(std::ceil(intervals * len / path.length())));
    for (int i = 1; i <= n; ++i) {
      grid.push_back(i == n ? ends[k + 1] : ends[k] + len * i / n);
      is_break.push_back(i == n && k + 2 < ends.size() ? 1 : 0);
    }
  }
  return grid;
}

/// The path's first and second derivatives at each grid point and the x-only bound there.
struct GridData {
  std::vector<double> s;
  std::vector<char> is_break;
  Eigen::MatrixXd dq, ddq;      // dof × (N+1)
  std::vector<double> x_bound;  // velocity limits, x-only acceleration limits, 0 at breaks
};

GridData gridData(const BlendedPath& path, const Limits& L, int intervals, double path_jerk_share) {
  GridData g;
  g.s = makeGrid(path, intervals, g.is_break);
  const auto n = static_cast<Eigen::Index>(g.s.size());
  g.dq.resize(path.dof(), n);
  g.ddq.resize(path.dof(), n);
  g.x_bound.assign(static_cast<size_t>(n), kInf);
  PathPoint pt, probe;
  Eigen::VectorXd jerk_probe(path.dof());
  for (Eigen::Index i = 0; i < n; ++i) {
    path.evaluate(g.s[static_cast<size_t>(i)], pt);
    g.dq.col(i) = pt.dq;
    g.ddq.col(i) = pt.ddq;
    double& xb = g.x_bound[static_cast<size_t>(i)];
    for (int j = 0; j < path.dof(); ++j) {
      const double p = std::abs(pt.dq[j]), c = std::abs(pt.ddq[j]);
      if (p > kTinyTangent)
        xb = std::min(xb, (L.v[j] / p) * (L.v[j] / p));
      else if (c > 0.0)
        xb = std::min(xb, L.a[j] / c);
    }
    // The jerk term q''' ṡ³ depends on the speed alone: |q'''_j| ṡ³ ≤ share · j_j bounds x a
    // priori. q''' jumps where a blend begins or ends: take the largest over the neighbouring intervals.
    if (g.is_break[static_cast<size_t>(i)] || i == 0 || i + 1 == n) xb = 0.0;
    if (path_jerk_share <= 0.0) continue;
    const double mid = g.s[static_cast<size_t>(i)];
    const double lo = g.s[static_cast<size_t>(std::max<Eigen::Index>(i - 1, 0))];
    const double hi = g.s[static_cast<size_t>(std::min<Eigen::Index>(i + 1, n - 1))];
    jerk_probe.setZero();
    for (double s : {lo, 0.5 * (lo + mid), mid, 0.5 * (hi + mid), hi}) {
      path.evaluate(s, probe);
      jerk_probe = jerk_probe.cwiseMax(probe.dddq.cwiseAbs());
    }
    for (int j = 0; j < path.dof(); ++j) {
      if (jerk_probe[j] > 0.0) xb = std::min(xb, std::pow(path_jerk_share * L.j[j] / jerk_probe[j], 2.0 / 3.0));
    }
  }
  return g;
}

/// u bounds at grid point i as affine functions of x: lower u ≥ α x + β, upper u ≤ γ x + δ.
struct Affine {
  double slope, offset;
  double at(double x) const { return slope * x + offset; }
};

void accelerationBounds(const GridData& g, const Limits& L, Eigen::Index i, std::vector<Affine>& lower,
                        std::vector<Affine>& upper) {
  lower.clear();
  upper.clear();
  for (Eigen::Index j = 0; j < g.dq.rows(); ++j) {
    const double p = g.dq(j, i), c = g.ddq(j, i), a = L.a[j];
    if (std::abs(p) <= kTinyTangent) continue;  // an x-only bound, in x_bound
    const double slope = -c / p, lo = (p > 0.0 ? -a : a) / p, hi = (p > 0.0 ? a : -a) / p;
    lower.push_back({slope, lo});
    upper.push_back({slope, hi});
  }
}

/// {x ∈ [0, x_hi] : max_k lower_k(x) ≤ min_m upper_m(x)}: the projection of the 2-D LP on x
/// (Fourier–Motzkin elimination of u). Returns the upper end (≥ 0: x = 0 is always feasible
/// for a rest-to-rest path, u = 0).
double projectedUpper(const std::vector<Affine>& lower, const std::vector<Affine>& upper, double x_hi) {
  double hi = x_hi;
  for (const Affine& l : lower) {
    for (const Affine& r : upper) {
      const double d = l.slope - r.slope, rhs = r.offset - l.offset;
      if (d > 0.0) hi = std::min(hi, rhs / d);
    }
  }
  return std::max(hi, 0.0);
}

/// Stage 1 with extra caps on x (stage 2's; empty: none).
PhaseProfile topp(const GridData& g, const Limits& L, const std::vector<double>& cap) {
  const size_t n = g.s.size(), N = n - 1;
  PhaseProfile P;
  P.s = g.s;
  P.x_max.assign(n, 0.0);
  std::vector<Affine> lower, upper;
  // Backward: controllable sets K_i = [0, x_max_i], K_N = {0}. A step may not land below
  // x_floor_{i+1} > 0 where the motion does not rest: the upper end of K_i can be the x whose
  // only admissible s̈ (the acceleration limit with a large q'' x term, deep in a tight blend)
  // lands exactly on x = 0 at an interior point, and the step from there to a rest point has
  // ṡ = 0 at both ends — the forward pass stalled (three_way seed 1, and ~1 % of random paths
  // whose last segment is short). The floor is a share of what one step from rest reaches,
  // so x = 0 stays in every K_i.
  std::vector<double> x_floor(n, 0.0);
  for (size_t i = N; i-- > 0;) {
    const double two_d = 2.0 * (g.s[i + 1] - g.s[i]);
    accelerationBounds(g, L, static_cast<Eigen::Index>(i), lower, upper);
    double reach = P.x_max[i + 1];  // the largest x_{i+1} one step from x_i = 0
    for (const Affine& r : upper) reach = std::min(reach, two_d * r.offset);
    x_floor[i + 1] = kFloorShare * std::max(reach, 0.0);
    lower.push_back({-1.0 / two_d, x_floor[i + 1] / two_d});  // x + 2Δu ≥ x_floor_{i+1}
    upper.push_back({-1.0 / two_d, P.x_max[i + 1] / two_d});  // x + 2Δu ≤ x_max_{i+1}
    P.x_max[i] = projectedUpper(lower, upper, cap.empty() ? g.x_bound[i] : std::min(g.x_bound[i], cap[i]));
  }
  // Forward: the greedy largest u that stays controllable.
  P.x.assign(n, 0.0);
  P.u.assign(N, 0.0);
  P.t.assign(n, 0.0);
  for (size_t i = 0; i < N; ++i) {
    const double two_d = 2.0 * (g.s[i + 1] - g.s[i]), x = P.x[i];
    accelerationBounds(g, L, static_cast<Eigen::Index>(i), lower, upper);
    double u_hi = (P.x_max[i + 1] - x) / two_d, u_lo = (x_floor[i + 1] - x) / two_d;
    for (const Affine& r : upper) u_hi = std::min(u_hi, r.at(x));
    for (const Affine& l : lower) u_lo = std::max(u_lo, l.at(x));
    const double u = std::max(u_hi, u_lo);  // u_hi ≥ u_lo up to round-off, since x ∈ K_i
    P.x[i + 1] = std::clamp(x + two_d * u, 0.0, P.x_max[i + 1]);
    P.u[i] = (P.x[i + 1] - x) / two_d;
    const double speed = std::sqrt(P.x[i]) + std::sqrt(P.x[i + 1]);
    if (!(speed > 0.0)) {
      throw Error("time-optimal profile: the phase-plane profile stalls at s = " + formatValue(g.s[i]) +
                  " (a grid stretch without room to move)");
    }
    P.t[i + 1] = P.t[i] + two_d / speed;
  }
  P.duration = P.t.back();
  return P;
}

/// Stage 1's s(t) (piecewise quadratic, resting filter_time at each break point) and its
/// moving average of width T (piecewise cubic, C2).
class FilteredMotion {
 public:
  FilteredMotion(const PhaseProfile& P, const std::vector<char>& is_break, double T, double length, double knot_spacing)
      : T_(T), length_(length), spacing_(knot_spacing) {
    double t = 0.0, S = 0.0;
    for (size_t i = 0; i + 1 < P.s.size(); ++i) {
      if (is_break[i]) {          // rest T at the break point, so the average rests there too
        rests_.push_back(t + T);  // the filtered motion passes the corner at rest at this instant
        pieces_.push_back({t, T, P.s[i], 0.0, 0.0, S});
        S += P.s[i] * T;
        t += T;
      }
      const double dt = P.t[i + 1] - P.t[i], v = std::sqrt(P.x[i]), u = P.u[i];
      pieces_.push_back({t, dt, P.s[i], v, u, S});
      S += P.s[i] * dt + v * dt * dt / 2.0 + u * dt * dt * dt / 6.0;
      t += dt;
    }
    raw_end_ = t;
    S_end_ = S;
  }

  double rawDuration() const { return raw_end_; }
  double duration() const { return raw_end_ + T_; }
  /// The start, the end and every instant the motion passes a break point at rest (a piece
  /// must end there, at the corner of the path), and between them raw knot times t_k and
  /// t_k + T at least kKnotSpacing apart (kMinSegment near the rests).
  std::vector<double> knots() const {
    std::vector<double> must{0.0};
    for (double t : rests_) {
      if (t - must.back() >= kMinSegment) must.push_back(t);
    }
    if (must.size() > 1 && duration() - must.back() < kMinSegment) must.pop_back();
    must.push_back(duration());
    std::vector<double> k;
    for (const Piece& p : pieces_) k.insert(k.end(), {p.t0, p.t0 + T_});
    k.push_back(raw_end_);
    std::sort(k.begin(), k.end());
    std::vector<double> merged{0.0};
    auto next = k.begin();
    // Within T + kKnotSpacing of a rest (the start, the goal, a break point) s is within ~1e-2 of
    // where it rests, and a Hermite piece spanning several cubic pieces could step back past it
    // (the transmitter's z, resting on its end stop at the start, went 8e-8 below it): dense there.
    const double spacing = spacing_;
    const double dense = T_ + kKnotSpacing;
    for (size_t m = 1; m < must.size(); ++m) {
      for (; next != k.end() && *next < must[m]; ++next) {
        const double gap = *next - merged.back(), near = std::min(*next - must[m - 1], must[m] - *next);
        if (near < dense ? gap >= kMinSegment && must[m] - *next >= kMinSegment
                         : gap >= spacing && must[m] - *next >= spacing)
          merged.push_back(*next);
      }
      merged.push_back(must[m]);
    }
    return merged;
  }
  /// Raw s at time t.
  double rawS(double t) const { return raw(t).s; }
  /// Filtered s, ṡ, s̈ at t: (S(t) − S(t−T))/T and its derivatives.
  void filtered(double t, double& s, double& sd, double& sdd) const {
    const State a = raw(t), b = raw(t - T_);
    s = std::clamp((a.S - b.S) / T_, 0.0, length_);
    sd = std::max((a.s - b.s) / T_, 0.0);
    sdd = (a.v - b.v) / T_;
  }

 private:
  struct Piece {
    double t0, dt, s0, v0, u, S0;
  };
  struct State {
    double s, v, S;
  };
  State raw(double t) const {
    if (t <= 0.0) return {0.0, 0.0, 0.0};
    if (t >= raw_end_) return {length_, 0.0, S_end_ + length_ * (t - raw_end_)};
    const auto it =
        std::upper_bound(pieces_.begin(), pieces_.end(), t, [](double x, const Piece& p) { return x < p.t0; });
    const Piece& p = *(it - 1);
    const double x = t - p.t0;
    return {p.s0 + p.v0 * x + p.u * x * x / 2.0, p.v0 + p.u * x,
            p.S0 + p.s0 * x + p.v0 * x * x / 2.0 + p.u * x * x * x / 6.0};
  }

  std::vector<Piece> pieces_;
  std::vector<double> rests_;
  double T_, length_, spacing_, raw_end_ = 0.0, S_end_ = 0.0;
};

/// q(s(t)) as piecewise quintics on the filtered motion's knots.
JointTrajectory jointTrajectory(const BlendedPath& path, const FilteredMotion& motion, double start_time,
                                std::vector<double>& knots) {
  knots = motion.knots();
  const size_t K = knots.size();
  const int dof = path.dof();
  Eigen::MatrixXd q(dof, K), qd(dof, K), qdd(dof, K);
  PathPoint pt;
  for (size_t k = 0; k < K; ++k) {
    double s, sd, sdd;
    motion.filtered(knots[k], s, sd, sdd);
    if (k == 0 || k + 1 == K) s = k == 0 ? 0.0 : path.length(), sd = 0.0, sdd = 0.0;
    path.evaluate(s, pt);
    q.col(static_cast<Eigen::Index>(k)) = pt.q;
    qd.col(static_cast<Eigen::Index>(k)) = pt.dq * sd;
    qdd.col(static_cast<Eigen::Index>(k)) = pt.ddq * (sd * sd) + pt.dq * sdd;
  }
  std::vector<double> times(K);
  for (size_t k = 0; k < K; ++k) times[k] = start_time + knots[k];
  std::vector<PiecewisePolynomial> joints;
  for (int j = 0; j < dof; ++j) {
    std::vector<Eigen::VectorXd> coeffs;
    coeffs.reserve(K - 1);
    for (size_t k = 0; k + 1 < K; ++k) {
      const auto a = static_cast<Eigen::Index>(k), b = a + 1;
      coeffs.push_back(
          poly::quinticHermite(q(j, a), qd(j, a), qdd(j, a), q(j, b), qd(j, b), qdd(j, b), knots[k + 1] - knots[k]));
    }
    joints.emplace_back(times, std::move(coeffs));
  }
  return JointTrajectory(std::move(joints));
}

/// Worst ratio peak/limit of each segment over velocity, acceleration and jerk (with which).
struct SegmentCheck {
  std::vector<double> rv, ra, rj;  // per segment, max over joints
  Eigen::VectorXd pv, pa, pj;      // per joint, max over segments
  double worst = 0.0;
};

SegmentCheck check(const JointTrajectory& traj, const Limits& L) {
  SegmentCheck c;
  const int S = traj.segmentCount();
  c.rv.assign(static_cast<size_t>(S), 0.0);
  c.ra = c.rv;
  c.rj = c.rv;
  c.pv = Eigen::VectorXd::Zero(traj.dof());
  c.pa = c.pv;
  c.pj = c.pv;
  for (int j = 0; j < traj.dof(); ++j) {
    const PiecewisePolynomial& p = traj.joint(j);
    for (int s = 0; s < S; ++s) {
      const auto k = static_cast<size_t>(s);
      const double v = p.maxAbsDerivative(1, s), a = p.maxAbsDerivative(2, s), jerk = p.maxAbsDerivative(3, s);
      c.pv[j] = std::max(c.pv[j], v);
      c.pa[j] = std::max(c.pa[j], a);
      c.pj[j] = std::max(c.pj[j], jerk);
      c.rv[k] = std::max(c.rv[k], v / L.v[j]);
      c.ra[k] = std::max(c.ra[k], a / L.a[j]);
      c.rj[k] = std::max(c.rj[k], jerk / L.j[j]);
    }
  }
  for (int s = 0; s < S; ++s) {
    const auto k = static_cast<size_t>(s);
    c.worst = std::max({c.worst, c.rv[k], std::sqrt(c.ra[k]), std::cbrt(c.rj[k])});
  }
  return c;
}

}  // namespace

PhaseProfile timeOptimalPhaseProfile(const BlendedPath& path, const TimeOptimalRequest& request) {
  const Limits L = validate(path, request);
  const GridData g = gridData(path, L, request.grid_intervals, 0.0);
  return topp(g, L, {});
}

TimeOptimalResult timeOptimalTrajectory(const BlendedPath& path, const TimeOptimalRequest& request) {
  const Limits L = validate(path, request);
  const double topp_duration = topp(gridData(path, L, request.grid_intervals, 0.0), L, {}).duration;
  // The jerk budget: a blended path spends part of it on its own q''' ṡ³, the rest goes to the
  // filter, whose width keeps a jump of s̈ to zero within the rest.
  bool blended = false;
  for (int k = 0; k < path.waypointCount(); ++k) blended = blended || path.blendHalfLength(k) > 0.0;
  const double path_share = blended ? request.path_jerk_share : 0.0;
  const GridData g = gridData(path, L, request.grid_intervals, path_share);
  const double T = std::max((L.a.array() / ((1.0 - path_share) * L.j.array())).maxCoeff(), request.min_filter_time);
  std::vector<double> cap(g.s.size(), kInf), knots;
  PhaseProfile P = topp(g, L, cap);
  // Every round's trajectory, slowed down uniformly onto its limits, is a valid answer: keep the
  // shortest (a round of caps can cost more than it saves).
  struct Candidate {
    JointTrajectory trajectory;
    PhaseProfile phase;
    int iterations;
    double factor;
    SegmentCheck check;
  };
  std::optional<Candidate> best;
  for (int iterations = 1;; ++iterations) {
    const FilteredMotion motion(P, g.is_break, T, path.length(), request.knot_spacing);
    JointTrajectory traj = jointTrajectory(path, motion, request.start_time, knots);
    if (traj.duration() > request.give_up_beyond) {
      if (best && best->factor * best->trajectory.duration() <= request.give_up_beyond) break;
      TimeOptimalResult none{std::move(traj), std::move(P), topp_duration, 0.0, T, iterations, 1.0, {}, {}, {}};
      none.duration = none.trajectory.duration();
      none.gave_up = true;
      return none;
    }
    const SegmentCheck c = check(traj, L);
    const double k = std::max(1.0, c.worst);
    if (!best || k * traj.duration() < best->factor * best->trajectory.duration()) {
      best = Candidate{traj, P, iterations, k, c};
    }
    if (c.worst <= 1.0 + kUniformSlack || iterations > request.max_iterations) break;
    // Cap ṡ² over the stretch of stage 1 each offending segment averaged.
    for (size_t s = 0; s + 1 < knots.size(); ++s) {
      if (std::max({c.rv[s], std::sqrt(c.ra[s]), std::cbrt(c.rj[s])}) <= 1.0 + kUniformSlack) continue;
      const double f = std::clamp(std::min({1.0 / (c.rv[s] * c.rv[s]), 1.0 / c.ra[s], std::pow(c.rj[s], -2.0 / 3.0)}),
                                  kCapFloor, kCapCeiling);
      const double s_lo = motion.rawS(knots[s] - T), s_hi = motion.rawS(knots[s + 1]);
      auto i0 = static_cast<size_t>(std::upper_bound(g.s.begin(), g.s.end(), s_lo) - g.s.begin());
      auto i1 = static_cast<size_t>(std::lower_bound(g.s.begin(), g.s.end(), s_hi) - g.s.begin());
      i0 = i0 > 0 ? i0 - 1 : 0;
      i1 = std::min(i1, g.s.size() - 1);
      for (size_t i = i0; i <= i1; ++i) cap[i] = std::min(cap[i], f * P.x[i]);
    }
    P = topp(g, L, cap);
  }
  const double k = best->factor;
  TimeOptimalResult result{k > 1.0 ? best->trajectory.timeScaled(k) : std::move(best->trajectory),
                           std::move(best->phase),
                           topp_duration,
                           0.0,
                           T,
                           best->iterations,
                           k,
                           {},
                           {},
                           {}};
  result.duration = result.trajectory.duration();
  // Exact peaks of the checked round, through the uniform slow-down.
  result.peak_velocity = best->check.pv / k;
  result.peak_acceleration = best->check.pa / (k * k);
  result.peak_jerk = best->check.pj / (k * k * k);
  return result;
}

}  // namespace multiarm::trajectory
