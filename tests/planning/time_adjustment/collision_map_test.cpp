// Collision map and schedules on a hand-built case with an analytic obstacle region: two square
// boxes moving on crossing straight lines (A along x, B along y, both through the origin).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/schedule.hpp"
#include "multiarm/trajectory/profiles.hpp"

namespace mp = multiarm::planning;
namespace tr = multiarm::trajectory;

namespace {

// Box A (half edge ra) centred at (-L + 2 L s1, 0), box B (half edge rb) at (0, -L + 2 L s2).
struct Crossing {
  double L = 1.0, ra = 0.1, rb = 0.15, safety = 0.05;
  // Axis-aligned boxes: per-axis gaps, Euclidean distance (0 when overlapping, as FCL gives).
  double distance(double s1, double s2) const {
    const double ax = -L + 2 * L * s1, by = -L + 2 * L * s2;
    const double gx = std::max(0.0, std::abs(ax) - (ra + rb)), gy = std::max(0.0, std::abs(by) - (ra + rb));
    return std::hypot(gx, gy);
  }
  double clearance(double s1, double s2) const { return distance(s1, s2) - safety; }
  mp::time_adjustment::CollisionMap map(int depth, long* calls = nullptr) const {
    mp::time_adjustment::CollisionMapRequest req;
    req.max_depth = depth;
    return mp::time_adjustment::CollisionMap::compute(
        [this, calls](double s1, double s2, double) {
          if (calls) ++*calls;
          return clearance(s1, s2);
        },
        mp::time_adjustment::DisplacementBound::linear(2 * L), mp::time_adjustment::DisplacementBound::linear(2 * L),
        req);
  }
};

// Piecewise-linear interpolation of a schedule's polyline at time t.
double interpolate(const std::vector<double>& ts, const std::vector<double>& v, double t) {
  if (t <= ts.front()) return v.front();
  for (std::size_t k = 0; k + 1 < ts.size(); ++k)
    if (t <= ts[k + 1]) return v[k] + (v[k + 1] - v[k]) * (t - ts[k]) / (ts[k + 1] - ts[k]);
  return v.back();
}

bool pointBlocked(const mp::time_adjustment::CollisionMap& m, double s1, double s2) {
  // A point is free when it lies in some free closed leaf.
  for (const mp::time_adjustment::MapCell& c : m.leaves()) {
    const double h = m.cellSize();
    if (c.free && s1 >= c.i * h && s1 <= (c.i + c.size) * h && s2 >= c.j * h && s2 <= (c.j + c.size) * h) return false;
  }
  return true;
}

}  // namespace

TEST(CollisionMap, SoundAgainstAnalyticRegion) {
  const Crossing cx;
  const mp::time_adjustment::CollisionMap m = cx.map(7);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int colliding = 0;
  for (int k = 0; k < 20000; ++k) {
    const double s1 = u(rng), s2 = u(rng);
    if (cx.clearance(s1, s2) <= 0.0) {
      ++colliding;
      ASSERT_TRUE(pointBlocked(m, s1, s2)) << "colliding point (" << s1 << ", " << s2 << ") lies in a free cell";
    }
  }
  EXPECT_GT(colliding, 100);  // the case does have an obstacle region
  // Every free leaf is free at its corners and centre too (exact check of what was certified).
  for (const mp::time_adjustment::MapCell& c : m.leaves()) {
    if (!c.free) continue;
    const double h = m.cellSize();
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0}) EXPECT_GT(cx.clearance((c.i + fx * c.size) * h, (c.j + fy * c.size) * h), 0.0);
  }
}

TEST(CollisionMap, TightAgainstAnalyticRegion) {
  const Crossing cx;
  long calls = 0;
  const int depth = 7;
  const mp::time_adjustment::CollisionMap m = cx.map(depth, &calls);
  const int n = m.resolution();
  const double h = m.cellSize();
  // Analytic region: |ax| <= R + rho(|by|) ... measured by fine sampling of the exact clearance.
  const int fine = 1024;
  long inside = 0;
  for (int j = 0; j < fine; ++j)
    for (int i = 0; i < fine; ++i)
      if (cx.clearance((i + 0.5) / fine, (j + 0.5) / fine) <= 0.0) ++inside;
  const double analytic_area = static_cast<double>(inside) / (double(fine) * fine);
  // Every obstacle cell is close to the region: its centre clearance is at most what the
  // two boxes can move within one finest cell (r1 + r2 = 2 L h) — no needless obstacle cells.
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      if (m.blocked(i, j)) {
        EXPECT_LE(cx.clearance((i + 0.5) * h, (j + 0.5) * h), 2.0 * cx.L * h + 1e-12);
      }
  // The obstacle area exceeds the analytic one by at most a band of ~2 cells around its boundary.
  const double side = std::sqrt(analytic_area);
  EXPECT_GE(m.obstacleFraction(), analytic_area - 1e-3);
  EXPECT_LE(m.obstacleFraction(), analytic_area + 4 * side * 2 * h);
  // Adaptive: far fewer evaluations than the n² cells of a grid.
  EXPECT_LT(calls, n * n / 4);
  RecordProperty("evaluations", static_cast<int>(calls));
  EXPECT_EQ(calls, m.evaluations());
}

TEST(CollisionMap, EmptyWhenFarApart) {
  mp::time_adjustment::CollisionMapRequest req;
  req.max_depth = 6;
  const mp::time_adjustment::CollisionMap m = mp::time_adjustment::CollisionMap::compute(
      [](double, double, double) { return 10.0; }, mp::time_adjustment::DisplacementBound::linear(1.0),
      mp::time_adjustment::DisplacementBound::linear(1.0), req);
  EXPECT_TRUE(m.empty());
  EXPECT_TRUE(m.segmentFree(0, 0, 1, 1));
  EXPECT_LE(m.evaluations(), 16 + 5);  // min_depth 2: 16 cells, all certified at once
}

TEST(CollisionMap, RejectsBadRequests) {
  mp::time_adjustment::CollisionMapRequest req;
  req.max_depth = 0;
  auto f = [](double, double, double) { return 1.0; };
  EXPECT_THROW(mp::time_adjustment::CollisionMap::compute(f, mp::time_adjustment::DisplacementBound::linear(1),
                                                          mp::time_adjustment::DisplacementBound::linear(1), req),
               multiarm::Error);
  EXPECT_THROW(mp::time_adjustment::DisplacementBound::linear(-1.0), multiarm::Error);
  EXPECT_THROW(mp::time_adjustment::DisplacementBound::fromSamples({0.0, 1.0, 0.5}), multiarm::Error);
}

TEST(DisplacementBound, SamplesAndRadius) {
  const mp::time_adjustment::DisplacementBound b =
      mp::time_adjustment::DisplacementBound::fromSamples({0.0, 1.0, 1.0, 3.0});
  EXPECT_DOUBLE_EQ(b(0.0), 0.0);
  EXPECT_DOUBLE_EQ(b(1.0 / 6.0), 0.5);
  EXPECT_DOUBLE_EQ(b(0.5), 1.0);
  EXPECT_DOUBLE_EQ(b.total(), 3.0);
  EXPECT_DOUBLE_EQ(b.radius(0.0, 0.5, 1.0), 2.0);
}

TEST(Schedule, MinimumDelayMatchesAnalytic) {
  Crossing cx;
  cx.safety = 0.0;  // squares: collision iff both boxes are within R of the origin at once
  const mp::time_adjustment::CollisionMap m = cx.map(8);
  const double T = 2.0;
  const mp::time_adjustment::AxisTiming a{T, true}, b{T, true};
  const mp::time_adjustment::Schedule s = mp::time_adjustment::minimumDelaySchedule(m, a, b);
  ASSERT_TRUE(s.found) << s.reason;
  // A is inside |x| <= R on [(L-R)/v, (L+R)/v], B likewise shifted by Δ: Δ_min = 2R/v.
  const double R = cx.ra + cx.rb, v = 2 * cx.L / T;
  const double exact = 2 * R / v;
  EXPECT_GE(s.delay_s, exact - 1e-9);                  // never below the true minimum (sound)
  EXPECT_LE(s.delay_s, exact + 3 * T * m.cellSize());  // within a few cells
  EXPECT_NEAR(s.makespan_s, T + s.delay_s, 1e-12);
  // The schedule's line is free on the map, and the analytic clearance along it is >= 0.
  for (std::size_t k = 0; k + 1 < s.t.size(); ++k)
    EXPECT_TRUE(m.segmentFree(s.tau1[k] / T, s.tau2[k] / T, s.tau1[k + 1] / T, s.tau2[k + 1] / T));
  for (int k = 0; k <= 2000; ++k) {
    const double t = s.makespan_s * k / 2000.0;
    EXPECT_GT(cx.distance(interpolate(s.t, s.tau1, t) / T, interpolate(s.t, s.tau2, t) / T), 0.0) << "t = " << t;
  }
}

TEST(Schedule, SpaceTimeNoWorseThanDelayAndFree) {
  const Crossing cx;
  const mp::time_adjustment::CollisionMap m = cx.map(7);
  const mp::time_adjustment::AxisTiming a{2.0, true}, b{3.0, true};
  const mp::time_adjustment::Schedule d = mp::time_adjustment::minimumDelaySchedule(m, a, b);
  mp::time_adjustment::SpaceTimeRequest req;
  req.margin_cells = 0;
  const mp::time_adjustment::Schedule st = mp::time_adjustment::spaceTimeSchedule(m, a, b, req);
  ASSERT_TRUE(d.found);
  ASSERT_TRUE(st.found) << st.reason;
  // The delay line is one of the monotone paths (up to a grid step per axis).
  EXPECT_LE(st.makespan_s, d.makespan_s + 2 * st.grid_step_s);
  EXPECT_GE(st.makespan_s, std::max(a.duration_s, b.duration_s) - 1e-9);
  for (std::size_t k = 0; k + 1 < st.t.size(); ++k) {
    EXPECT_TRUE(m.segmentFree(st.tau1[k] / a.duration_s, st.tau2[k] / b.duration_s, st.tau1[k + 1] / a.duration_s,
                              st.tau2[k + 1] / b.duration_s));
    // Rates within [0, 1]: no robot faster than its nominal timing.
    const double dt = st.t[k + 1] - st.t[k];
    EXPECT_LE(st.tau1[k + 1] - st.tau1[k], dt + 1e-9);
    EXPECT_LE(st.tau2[k + 1] - st.tau2[k], dt + 1e-9);
    EXPECT_GE(st.tau1[k + 1] - st.tau1[k], -1e-12);
    EXPECT_GE(st.tau2[k + 1] - st.tau2[k], -1e-12);
  }
}

TEST(Schedule, FixedAxisKeepsItsTiming) {
  const Crossing cx;
  const mp::time_adjustment::CollisionMap m = cx.map(7);
  const mp::time_adjustment::AxisTiming fixed{2.0, false}, moving{2.0, true};
  const mp::time_adjustment::Schedule st = mp::time_adjustment::spaceTimeSchedule(m, fixed, moving);
  ASSERT_TRUE(st.found) << st.reason;
  for (std::size_t k = 0; k < st.t.size(); ++k) EXPECT_NEAR(st.tau1[k], std::min(st.t[k], 2.0), 1e-9);
  const mp::time_adjustment::Schedule d = mp::time_adjustment::minimumDelaySchedule(m, fixed, moving);
  ASSERT_TRUE(d.found);
  EXPECT_EQ(d.delayed_axis, 1);
}

TEST(Schedule, BlockedStartHasNoSchedule) {
  // Obstacle over the whole left edge: robot 1 at its start blocks robot 2's whole path, and
  // robot 2 anywhere blocks robot 1 leaving: no timing helps.
  mp::time_adjustment::CollisionMapRequest req;
  req.max_depth = 5;
  const mp::time_adjustment::CollisionMap m = mp::time_adjustment::CollisionMap::compute(
      [](double s1, double, double) { return s1 < 0.3 ? -1.0 : 1.0; },
      mp::time_adjustment::DisplacementBound::linear(1.0), mp::time_adjustment::DisplacementBound::linear(1.0), req);
  const mp::time_adjustment::AxisTiming a{1.0, true}, b{1.0, true};
  EXPECT_FALSE(mp::time_adjustment::minimumDelaySchedule(m, a, b).found);
  const mp::time_adjustment::Schedule st = mp::time_adjustment::spaceTimeSchedule(m, a, b);
  EXPECT_FALSE(st.found);
  EXPECT_FALSE(st.reason.empty());
}

TEST(SmoothTiming, C2MonotoneAndClose) {
  const std::vector<double> t{0.0, 0.5, 1.2, 2.0, 2.4}, tau{0.0, 0.5, 0.5, 1.3, 1.5};
  const double window = 0.2;
  const tr::PiecewisePolynomial s = mp::time_adjustment::smoothTiming(t, tau, window);
  EXPECT_NEAR(s.position(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.velocity(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.endTime(), t.back() + window, 1e-9);
  EXPECT_NEAR(s.position(s.endTime()), 1.5, 1e-9);
  EXPECT_NEAR(s.velocity(s.endTime()), 0.0, 1e-9);
  auto poly = [&](double x) {
    if (x <= 0) return 0.0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k)
      if (x <= t[k + 1]) return tau[k] + (tau[k + 1] - tau[k]) * (x - t[k]) / (t[k + 1] - t[k]);
    return tau.back();
  };
  for (int k = 0; k <= 1000; ++k) {
    const double x = s.endTime() * k / 1000.0;
    EXPECT_GE(s.velocity(x), -1e-9);
    EXPECT_LE(s.velocity(x), 1.0 + 1e-9);
    // A mean of the last `window` seconds of the polyline.
    EXPECT_LE(s.position(x), poly(x) + 1e-9);
    EXPECT_GE(s.position(x), poly(x - window) - 1e-9);
  }
  // C2 at every knot.
  for (int k = 1; k < s.segmentCount(); ++k) {
    const double x = s.segmentStart(k);
    for (int order = 0; order <= 2; ++order)
      EXPECT_NEAR(s.derivative(x - 1e-9, order), s.derivative(x, order), 1e-6) << "order " << order;
  }
}

TEST(ComposeTiming, EqualsNominalAtSmoothedTime) {
  const tr::PiecewisePolynomial p = tr::profile434(Eigen::Vector4d(0.0, 0.2, 0.9, 1.0), Eigen::Vector3d(0.5, 1.0, 0.5));
  const tr::PiecewisePolynomial timing =
      mp::time_adjustment::smoothTiming({0.0, 0.8, 1.5, 2.9}, {0.0, 0.8, 0.8, 2.0}, 0.1);
  const tr::PiecewisePolynomial q = mp::time_adjustment::composeTiming(p, timing);
  for (int k = 0; k <= 500; ++k) {
    const double t = q.endTime() * k / 500.0;
    EXPECT_NEAR(q.position(t), p.position(timing.position(t)), 1e-9);
    EXPECT_NEAR(q.velocity(t), p.velocity(timing.position(t)) * timing.velocity(t), 1e-7);
  }
}
