#include "multiarm/trajectory/time_optimal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "multiarm/core/error.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"
#include "path_test_util.hpp"

namespace tr = multiarm::trajectory;
using multiarm::test::distanceToPolyline;
using multiarm::test::randomWaypoints;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

tr::BlendedPath makePath(const Eigen::MatrixXd& w, double tol) {
  tr::BlendedPathRequest r;
  r.waypoints = w;
  r.tolerance = tol;
  return tr::BlendedPath(r);
}

tr::TimeOptimalRequest limits(const Eigen::VectorXd& v, const Eigen::VectorXd& a) {
  tr::TimeOptimalRequest r;
  r.max_velocity = v;
  r.max_acceleration = a;
  return r;
}

/// Independent reference: minimum time by dynamic programming over a fine grid of (s, x = ṡ²).
/// A transition (s_i, x_k) → (s_{i+1}, x_m) moves at the constant s̈ = (x_m − x_k)/(2Δs) and is
/// allowed when the velocity and acceleration limits hold at BOTH ends (stricter than TOPP-RA,
/// which checks the interval's start only); x is restricted to V + 1 levels, so the DP's time is
/// an upper bound that tightens as the grid is refined. The levels span [0, x_top]: an x_top
/// below what the optimum needs can only make the DP slower (the comparison stricter). Paths
/// without break points.
double dpMinimumTime(const tr::BlendedPath& path, const Eigen::VectorXd& v, const Eigen::VectorXd& a, int M, int V,
                     double x_top) {
  std::vector<double> s(M + 1), xcap(M + 1, kInf);
  std::vector<Eigen::VectorXd> dq(M + 1), ddq(M + 1);
  for (int i = 0; i <= M; ++i) {
    s[i] = path.length() * i / M;
    const tr::PathPoint p = path.evaluate(s[i]);
    dq[i] = p.dq;
    ddq[i] = p.ddq;
    for (int j = 0; j < path.dof(); ++j) {
      if (std::abs(p.dq[j]) > 1e-12) xcap[i] = std::min(xcap[i], std::pow(v[j] / p.dq[j], 2));
    }
  }
  const double dx = x_top / V;
  // u interval at (i, level k); empty (lo > hi) when the level breaks a limit by itself.
  std::vector<std::vector<double>> ulo(M + 1, std::vector<double>(V + 1)), uhi = ulo;
  double u_abs = 0.0;
  for (int i = 0; i <= M; ++i) {
    for (int k = 0; k <= V; ++k) {
      const double x = dx * k;
      double lo = -kInf, hi = kInf;
      if (x > xcap[i] * (1 + 1e-12)) lo = kInf, hi = -kInf;
      for (int j = 0; j < path.dof(); ++j) {
        const double p = dq[i][j], c = ddq[i][j] * x;
        if (std::abs(p) < 1e-12) {
          if (std::abs(c) > a[j]) lo = kInf, hi = -kInf;
          continue;
        }
        const double b1 = (-a[j] - c) / p, b2 = (a[j] - c) / p;
        lo = std::max(lo, std::min(b1, b2));
        hi = std::min(hi, std::max(b1, b2));
      }
      ulo[i][k] = lo;
      uhi[i][k] = hi;
      if (lo <= hi) u_abs = std::max({u_abs, std::abs(lo), std::abs(hi)});
    }
  }
  std::vector<double> T(V + 1, kInf), next(V + 1);
  T[0] = 0.0;
  for (int i = 0; i < M; ++i) {
    const double d = s[i + 1] - s[i];
    const int band = static_cast<int>(std::ceil(u_abs * 2 * d / dx)) + 1;
    std::fill(next.begin(), next.end(), kInf);
    for (int k = 0; k <= V; ++k) {
      if (T[k] == kInf) continue;
      for (int m = std::max(0, k - band); m <= std::min(V, k + band); ++m) {
        if (k + m == 0) continue;
        const double u = (m - k) * dx / (2 * d);
        const double eps = 1e-12 * (1 + std::abs(u));
        if (u < ulo[i][k] - eps || u > uhi[i][k] + eps || u < ulo[i + 1][m] - eps || u > uhi[i + 1][m] + eps) continue;
        next[m] = std::min(next[m], T[k] + 2 * d / (std::sqrt(dx * k) + std::sqrt(dx * m)));
      }
    }
    T.swap(next);
  }
  return T[0];
}

struct DenseCheck {
  double rv = 0, ra = 0, rj = 0, tube = 0;  // worst ratios to the limits, worst tube distance
};

/// 1 ms samples of the trajectory against the limits and the waypoint polyline.
DenseCheck denseCheck(const tr::JointTrajectory& traj, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                      const Eigen::VectorXd& jmax, const Eigen::MatrixXd& w) {
  DenseCheck c;
  tr::JointState st;
  const int n = static_cast<int>(std::ceil(traj.duration() / 1e-3));
  for (int i = 0; i <= n; ++i) {
    const double t = traj.startTime() + std::min(i * 1e-3, traj.duration());
    traj.evaluate(t, st);
    for (int j = 0; j < traj.dof(); ++j) {
      c.rv = std::max(c.rv, std::abs(st.velocities[j]) / v[j]);
      c.ra = std::max(c.ra, std::abs(st.accelerations[j]) / a[j]);
      c.rj = std::max(c.rj, std::abs(traj.joint(j).jerk(t)) / jmax[j]);
    }
    c.tube = std::max(c.tube, distanceToPolyline(st.positions, w));
  }
  return c;
}

TEST(TimeOptimal, SingleSegmentMatchesTheClosedFormTrapezoid) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> lim(0.2, 2.0);
  for (int trial = 0; trial < 10; ++trial) {
    const int dof = 1 + trial % 4;
    const Eigen::MatrixXd w = randomWaypoints(rng, dof, 2);
    Eigen::VectorXd v(dof), a(dof);
    for (int j = 0; j < dof; ++j) v[j] = lim(rng), a[j] = lim(rng);
    const tr::BlendedPath path = makePath(w, 0.1);
    const Eigen::VectorXd u = (w.col(1) - w.col(0)) / path.length();
    const double vs = (v.array() / u.array().abs()).minCoeff(), as = (a.array() / u.array().abs()).minCoeff();
    const double L = path.length();
    const double exact = L >= vs * vs / as ? L / vs + vs / as : 2 * std::sqrt(L / as);
    const tr::PhaseProfile P = tr::timeOptimalPhaseProfile(path, limits(v, a));
    EXPECT_NEAR(P.duration, exact, 0.01 * exact) << trial;
  }
}

TEST(TimeOptimal, ReachabilityTimeMatchesADynamicProgramOverTheSdotGrid) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> lim(0.3, 1.5);
  for (int trial = 0; trial < 4; ++trial) {
    const int dof = 2 + trial;
    const Eigen::MatrixXd w = randomWaypoints(rng, dof, 4 + trial % 2);
    Eigen::VectorXd v(dof), a(dof);
    for (int j = 0; j < dof; ++j) v[j] = lim(rng), a[j] = lim(rng);
    const tr::BlendedPath path = makePath(w, 0.15);
    ASSERT_TRUE(path.breakPoints().empty());
    tr::TimeOptimalRequest r = limits(v, a);
    r.grid_intervals = 800;
    const tr::PhaseProfile P = tr::timeOptimalPhaseProfile(path, r);
    const double topp = P.duration;
    // Levels up to 1.5 × the TOPP-RA peak: where a blend's |q'| is small the velocity limit
    // allows a huge ṡ² that acceleration never reaches, and spanning it would waste the levels.
    const double dp = dpMinimumTime(path, v, a, 300, 3000, 1.5 * *std::max_element(P.x.begin(), P.x.end()));
    EXPECT_NEAR(topp, dp, 0.02 * dp) << trial << " TOPP-RA " << topp << " s, DP " << dp << " s";
  }
}

TEST(TimeOptimal, JerkLimitedTrajectoryHoldsEveryLimitOnDenseSamples) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> lim(0.3, 2.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 12; ++trial) {
    const int dof = 1 + trial % 6, K = 2 + trial % 5;
    const Eigen::MatrixXd w = randomWaypoints(rng, dof, K);
    Eigen::VectorXd v(dof), a(dof);
    for (int j = 0; j < dof; ++j) v[j] = lim(rng), a[j] = lim(rng);
    const double tol = trial % 4 == 3 ? 0.0 : 0.1 * unit(rng) + 0.01;
    const tr::BlendedPath path = makePath(w, tol);
    tr::TimeOptimalRequest r = limits(v, a);
    if (trial % 2) r.max_jerk = Eigen::VectorXd::Constant(1, 1.0 + 3 * unit(rng));
    r.start_time = trial * 0.5;
    const tr::TimeOptimalResult res = tr::timeOptimalTrajectory(path, r);
    const Eigen::VectorXd jmax =
        r.max_jerk.size() ? Eigen::VectorXd::Constant(dof, r.max_jerk[0]) : Eigen::VectorXd(a / 0.25);
    const tr::JointTrajectory& traj = res.trajectory;
    EXPECT_DOUBLE_EQ(traj.startTime(), r.start_time);
    const DenseCheck c = denseCheck(traj, v, a, jmax, w);
    EXPECT_LE(c.rv, 1 + 1e-9) << trial;
    EXPECT_LE(c.ra, 1 + 1e-9) << trial;
    EXPECT_LE(c.rj, 1 + 1e-9) << trial;
    EXPECT_LE(c.tube, tol + 1e-6) << trial;
    // Rest to rest, exactly through start and goal; acceleration continuous at every knot.
    const tr::JointState s0 = traj.evaluate(traj.startTime()), s1 = traj.evaluate(traj.endTime());
    EXPECT_EQ(s0.positions, Eigen::VectorXd(w.col(0)));
    EXPECT_LT((s1.positions - w.col(K - 1)).norm(), 1e-12);
    EXPECT_LT(s0.velocities.norm() + s0.accelerations.norm() + s1.velocities.norm() + s1.accelerations.norm(), 1e-9);
    for (size_t k = 1; k + 1 < traj.knots().size(); ++k) {
      const double t = traj.knots()[k];
      for (int j = 0; j < dof; ++j) {
        const auto& p = traj.joint(j);
        const int seg = static_cast<int>(k);
        const double before =
            tr::poly::evaluate(tr::poly::derivative(p.coefficients(seg - 1), 2), p.segmentDuration(seg - 1));
        const double after = p.acceleration(t);
        EXPECT_NEAR(before, after, 1e-6 * (1 + a[j])) << trial << " knot " << k;
      }
    }
    // Jerk limiting costs time but never makes the motion faster than the time-optimal one.
    EXPECT_GE(res.duration, 0.99 * res.topp_duration) << trial;
    EXPECT_NEAR(res.duration, traj.duration(), 1e-12);
    for (int j = 0; j < dof; ++j) {
      EXPECT_LE(res.peak_velocity[j], v[j] * (1 + 1e-9));
      EXPECT_LE(res.peak_acceleration[j], a[j] * (1 + 1e-9));
      EXPECT_LE(res.peak_jerk[j], jmax[j] * (1 + 1e-9));
    }
  }
}

TEST(TimeOptimal, ComesToRestAtEveryUnblendedCorner) {
  Eigen::MatrixXd w(2, 4);
  w << 0, 1, 1, 2, 0, 0, 1, 1;
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(4);
  scale[2] = 0.0;  // corner 2 shrunk to nothing (as planning does where a blend fails certification)
  tr::BlendedPathRequest pr;
  pr.waypoints = w;
  pr.tolerance = 0.05;
  pr.blend_scale = scale;
  const tr::BlendedPath path(pr);
  const tr::TimeOptimalResult res =
      tr::timeOptimalTrajectory(path, limits(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5)));
  const auto restsAt = [&](const Eigen::VectorXd& q) {
    for (double t : res.trajectory.knots()) {
      const tr::JointState s = res.trajectory.evaluate(t);
      if ((s.positions - q).norm() < 1e-9 && s.velocities.norm() < 1e-9) return true;
    }
    return false;
  };
  EXPECT_TRUE(restsAt(w.col(2)));
  EXPECT_FALSE(restsAt(w.col(1)));  // blended: flows through
  const DenseCheck c =
      denseCheck(res.trajectory, Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(2, 2), w);
  EXPECT_LE(std::max({c.rv, c.ra, c.rj}), 1 + 1e-9);
  // The blended corner is cheaper than the stop: a path stopping at both takes longer.
  const tr::TimeOptimalResult stops =
      tr::timeOptimalTrajectory(makePath(w, 0.0), limits(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5)));
  EXPECT_GT(stops.duration, res.duration);
  EXPECT_GT(stops.topp_duration, res.topp_duration);
}

TEST(TimeOptimal, DefaultJerkLimitIsTheAccelerationLimitOverAQuarterSecond) {
  EXPECT_DOUBLE_EQ(tr::kDefaultJerkTime, 0.25);
  Eigen::MatrixXd w(1, 2);
  w << 0, 3;
  const tr::TimeOptimalResult res = tr::timeOptimalTrajectory(
      makePath(w, 0.0), limits(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, 0.5)));
  EXPECT_DOUBLE_EQ(res.filter_time, 0.25);
  EXPECT_LE(res.peak_jerk[0], 2.0 * (1 + 1e-9));
  EXPECT_GT(res.peak_jerk[0], 1.0);  // the limit is used, not far undercut
}

TEST(TimeOptimal, BadInputThrowsNamingTheField) {
  Eigen::MatrixXd w(2, 3);
  w << 0, 1, 1, 0, 0, 1;
  const tr::BlendedPath path = makePath(w, 0.1);
  const auto message = [&](const tr::TimeOptimalRequest& r) {
    try {
      tr::timeOptimalTrajectory(path, r);
    } catch (const multiarm::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const Eigen::Vector2d ok(1, 1);
  EXPECT_NE(message(limits(Eigen::Vector3d(1, 1, 1), ok)).find("max_velocity has 3 entries, expected 1 or 2"),
            std::string::npos);
  EXPECT_NE(message(limits(ok, Eigen::Vector2d(1, 0))).find("max_acceleration[1] = 0"), std::string::npos);
  EXPECT_NE(message(limits(Eigen::Vector2d(-1, 1), ok)).find("max_velocity[0] = -1"), std::string::npos);
  EXPECT_NE(message(limits(Eigen::Vector2d(1, NAN), ok)).find("max_velocity[1] = nan"), std::string::npos);
  tr::TimeOptimalRequest r = limits(ok, ok);
  r.max_jerk = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
  EXPECT_NE(message(r).find("max_jerk[0] = inf"), std::string::npos) << message(r);
  r.max_jerk = Eigen::Vector3d(1, 1, 1);
  EXPECT_NE(message(r).find("max_jerk has 3 entries"), std::string::npos) << message(r);
  r.max_jerk.resize(0);
  r.grid_intervals = 1;
  EXPECT_NE(message(r).find("grid_intervals = 1"), std::string::npos) << message(r);
  r.grid_intervals = 100;
  r.max_iterations = -1;
  EXPECT_NE(message(r).find("max_iterations = -1"), std::string::npos) << message(r);
  r.max_iterations = 30;
  r.path_jerk_share = 1.0;
  EXPECT_NE(message(r).find("path_jerk_share = 1: must be in (0, 1)"), std::string::npos) << message(r);
  r.path_jerk_share = 0.5;
  r.min_filter_time = NAN;
  EXPECT_NE(message(r).find("min_filter_time = nan"), std::string::npos) << message(r);
  EXPECT_THROW(tr::timeOptimalPhaseProfile(path, limits(Eigen::VectorXd(), ok)), multiarm::Error);
}

}  // namespace

namespace {

/// Random 3-joint paths through 4 waypoints whose last segment is short (1-20 % of a random
/// one): the blend at the last corner is then tight, and deep in it the acceleration limit with
/// its large q'' ṡ² term can leave a single admissible s̈ that brakes to ṡ = 0 one grid point
/// before the goal. Before the floor on x, 202 of 20000 such paths stalled there (trial 91 first).
std::vector<Eigen::MatrixXd> shortLastSegmentPaths(int count) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> coordinate(-1, 1), fraction(0.001, 0.2);
  std::vector<Eigen::MatrixXd> out;
  for (int n = 0; n < count; ++n) {
    Eigen::MatrixXd w(3, 4);
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 3; ++j) w(j, k) = coordinate(rng);
    const double f = fraction(rng);
    w.col(3) = w.col(2) + f * (w.col(3) - w.col(2));
    out.push_back(w);
  }
  return out;
}

}  // namespace

// The forward pass never comes to rest before the goal on a blended path: every interior grid
// point keeps ṡ > 0, the duration is finite, and both stages build (three_way seed 1 on the
// three gantries stalled so, "the phase-plane profile stalls at s = 13.904").
TEST(TimeOptimal, ForwardPassNeverStallsBeforeTheGoal) {
  const Eigen::Vector3d v(0.5, 0.5, 0.5), a(0.5, 0.5, 0.5);
  int trial = 0;
  for (const Eigen::MatrixXd& w : shortLastSegmentPaths(1000)) {
    SCOPED_TRACE(trial++);
    const tr::BlendedPath path = makePath(w, 0.05);
    ASSERT_TRUE(path.breakPoints().empty());
    tr::PhaseProfile P;
    ASSERT_NO_THROW(P = tr::timeOptimalPhaseProfile(path, limits(v, a)));
    ASSERT_TRUE(std::isfinite(P.duration));
    for (size_t i = 1; i + 1 < P.x.size(); ++i) ASSERT_GT(P.x[i], 0.0) << "s = " << P.s[i];
  }
}

// The floor on x costs (almost) no time: on the first path that stalled without it, TOPP-RA
// is within 2 % of the independent dynamic program, and the jerk-limited stage holds every
// limit at 1 ms.
TEST(TimeOptimal, FlooredProfileOfATightLastBlendMatchesTheDynamicProgram) {
  const Eigen::Vector3d v(0.5, 0.5, 0.5), a(0.5, 0.5, 0.5);
  const Eigen::MatrixXd w = shortLastSegmentPaths(92).back();  // trial 91
  const tr::BlendedPath path = makePath(w, 0.05);
  tr::TimeOptimalRequest r = limits(v, a);
  r.grid_intervals = 800;
  const tr::PhaseProfile P = tr::timeOptimalPhaseProfile(path, r);
  const double dp = dpMinimumTime(path, v, a, 300, 3000, 1.5 * *std::max_element(P.x.begin(), P.x.end()));
  EXPECT_LE(P.duration, 1.02 * dp) << "TOPP-RA " << P.duration << " s, DP " << dp << " s";
  const tr::TimeOptimalResult res = tr::timeOptimalTrajectory(path, limits(v, a));
  const DenseCheck c = denseCheck(res.trajectory, v, a, a / 0.25, w);
  EXPECT_LE(std::max({c.rv, c.ra, c.rj}), 1 + 1e-9);
}

// give_up_beyond: with a bound below what the first round takes, gave_up (its rounds stop); with
// one above the time the unbounded request returns, the same trajectory.
TEST(TimeOptimal, GivesUpBeyondTheDurationTheCallerCanUse) {
  Eigen::MatrixXd w(2, 4);
  w << 0, 1, 1, 2, 0, 0, 1, 1;
  const tr::BlendedPath path = makePath(w, 0.05);
  tr::TimeOptimalRequest r = limits(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5));
  const tr::TimeOptimalResult free = tr::timeOptimalTrajectory(path, r);
  ASSERT_FALSE(free.gave_up);
  r.give_up_beyond = 0.9 * free.topp_duration;
  const tr::TimeOptimalResult none = tr::timeOptimalTrajectory(path, r);
  EXPECT_TRUE(none.gave_up);
  EXPECT_GT(none.duration, r.give_up_beyond);
  r.give_up_beyond = 1.01 * free.duration;
  const tr::TimeOptimalResult fits = tr::timeOptimalTrajectory(path, r);
  EXPECT_FALSE(fits.gave_up);
  EXPECT_DOUBLE_EQ(fits.duration, free.duration);
  r.give_up_beyond = NAN;
  EXPECT_THROW(tr::timeOptimalTrajectory(path, r), multiarm::Error);
}

// Wider output pieces (the smooth timings' 0.5 s): every limit still holds at 1 ms, fewer pieces,
// and the pieces stay inside the tolerance tube around the polyline (each is a quintic through
// q(s(t)) and its first two derivatives at its ends only, and could stray). Below the default
// spacing, or not finite: an error naming the field.
TEST(TimeOptimal, WiderKnotSpacingHoldsTheLimitsWithFewerPieces) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> lim(0.3, 2.0);
  for (int trial = 0; trial < 12; ++trial) {
    const int dof = 1 + trial % 6, K = 2 + trial % 5;
    const Eigen::MatrixXd w = randomWaypoints(rng, dof, K);
    Eigen::VectorXd v(dof), a(dof);
    for (int j = 0; j < dof; ++j) v[j] = lim(rng), a[j] = lim(rng);
    const double tol = 0.05;
    const tr::BlendedPath path = makePath(w, tol);
    tr::TimeOptimalRequest r = limits(v, a);
    r.path_jerk_share = 0.8;
    r.min_filter_time = 1.5;
    const tr::TimeOptimalResult fine = tr::timeOptimalTrajectory(path, r);
    r.knot_spacing = 0.5;
    const tr::TimeOptimalResult wide = tr::timeOptimalTrajectory(path, r);
    const DenseCheck c = denseCheck(wide.trajectory, v, a, Eigen::VectorXd(a / 0.25), w);
    EXPECT_LE(c.rv, 1 + 1e-9) << trial;
    EXPECT_LE(c.ra, 1 + 1e-9) << trial;
    EXPECT_LE(c.rj, 1 + 1e-9) << trial;
    EXPECT_LE(c.tube, tol + 1e-6) << trial;
    EXPECT_LE(wide.trajectory.segmentCount(), fine.trajectory.segmentCount()) << trial;
    if (fine.trajectory.duration() > 5.0) {
      EXPECT_LT(wide.trajectory.segmentCount(), fine.trajectory.segmentCount());
    }
    const tr::JointState end = wide.trajectory.evaluate(wide.trajectory.endTime());
    EXPECT_LT((end.positions - w.col(K - 1)).norm(), 1e-12);
  }
  Eigen::MatrixXd w(2, 3);
  w << 0, 1, 1, 0, 0, 1;
  const tr::BlendedPath path = makePath(w, 0.05);
  tr::TimeOptimalRequest r = limits(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.5, 0.5));
  for (const double bad : {0.05, static_cast<double>(NAN), static_cast<double>(INFINITY)}) {
    r.knot_spacing = bad;
    try {
      tr::timeOptimalTrajectory(path, r);
      ADD_FAILURE() << bad;
    } catch (const multiarm::Error& e) {
      EXPECT_NE(std::string(e.what()).find("knot_spacing"), std::string::npos) << e.what();
    }
  }
}
