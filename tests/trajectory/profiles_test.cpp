#include "multiarm/trajectory/profiles.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "multiarm/core/error.hpp"

namespace tr = multiarm::trajectory;

namespace {

// ---- An independent solution of the same boundary conditions, written differently:
// all coefficients at once in GLOBAL time (monomials of τ − c, with c the middle of the
// motion), every condition written as a row of explicit derivative values, solved by
// Householder QR with full pivoting.
struct Reference {
  std::vector<double> times;  // point times τ_0..τ_S
  std::vector<int> degrees;   // per segment
  Eigen::VectorXd x;          // all coefficients
  std::vector<int> offset;
  double c = 0.0;

  // d^o/dτ^o of segment s at τ.
  double eval(int s, double t, int o) const {
    double v = 0.0;
    for (int k = o; k <= degrees[s]; ++k) {
      double f = 1.0;
      for (int j = 0; j < o; ++j) f *= k - j;
      v += f * x[offset[s] + k] * std::pow(t - c, k - o);
    }
    return v;
  }
  int segmentAt(double t) const {
    int s = 0;
    while (s + 1 < static_cast<int>(degrees.size()) && t >= times[s + 1]) ++s;
    return s;
  }
};

/// positions[i] = NaN marks a free point.
Reference solveReference(const std::vector<int>& degrees, const std::vector<double>& durations,
                         const std::vector<double>& positions, const tr::BoundaryConditions& bc, bool end_acc) {
  Reference r;
  r.degrees = degrees;
  r.times = {0.0};
  for (double d : durations) r.times.push_back(r.times.back() + d);
  r.c = 0.5 * r.times.back();
  int n = 0;
  for (int d : degrees) {
    r.offset.push_back(n);
    n += d + 1;
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  int row = 0;
  const auto put = [&](int s, double t, int o, double sign) {
    for (int k = o; k <= degrees[s]; ++k) {
      double f = 1.0;
      for (int j = 0; j < o; ++j) f *= k - j;
      A(row, r.offset[s] + k) += sign * f * std::pow(t - r.c, k - o);
    }
  };
  const int S = static_cast<int>(degrees.size());
  for (int i = 0; i <= S; ++i) {
    const double t = r.times[i];
    const bool free = std::isnan(positions[i]);
    if (i > 0 && !free) {
      put(i - 1, t, 0, 1);
      b[row++] = positions[i];
    }
    if (i < S && !free) {
      put(i, t, 0, 1);
      b[row++] = positions[i];
    }
    if (i > 0 && i < S) {
      for (int o = free ? 0 : 1; o <= 2; ++o) {
        put(i - 1, t, o, 1);
        put(i, t, o, -1);
        b[row++] = 0.0;
      }
    }
  }
  put(0, 0.0, 1, 1);
  b[row++] = bc.v0;
  put(S - 1, r.times.back(), 1, 1);
  b[row++] = bc.vf;
  if (end_acc) {
    put(0, 0.0, 2, 1);
    b[row++] = bc.a0;
    put(S - 1, r.times.back(), 2, 1);
    b[row++] = bc.af;
  }
  EXPECT_EQ(row, n);
  r.x = A.fullPivHouseholderQr().solve(b);
  return r;
}

struct Case {
  tr::ProfileType type;
  std::vector<int> degrees;
  std::vector<double> durations;
  std::vector<double> knots;      // the request's knots
  std::vector<double> positions;  // per point, NaN = free
  tr::BoundaryConditions bc;
};

Case randomCase(std::mt19937& rng, tr::ProfileType type) {
  std::uniform_real_distribution<double> pos(-3.0, 3.0), dur(0.3, 2.5), bnd(-1.0, 1.0);
  Case c;
  c.type = type;
  int knots = 4;
  switch (type) {
    case tr::ProfileType::FourThreeFour:
      c.degrees = {4, 3, 4};
      break;
    case tr::ProfileType::ThreeFiveThree:
      c.degrees = {3, 5, 3};
      break;
    case tr::ProfileType::FiveCubic:
      c.degrees = {3, 3, 3, 3, 3};
      break;
    case tr::ProfileType::CubicSpline:
      knots = std::uniform_int_distribution<int>(2, 9)(rng);
      c.degrees.assign(knots - 1, 3);
      break;
    case tr::ProfileType::TimeOptimal:
      ADD_FAILURE() << "time-optimal has no polynomial system";
      break;
  }
  for (int k = 0; k < knots; ++k) c.knots.push_back(pos(rng));
  for (size_t s = 0; s < c.degrees.size(); ++s) c.durations.push_back(dur(rng));
  c.positions = c.knots;
  if (type == tr::ProfileType::FiveCubic) c.positions = {c.knots[0], c.knots[1], NAN, NAN, c.knots[2], c.knots[3]};
  c.bc.v0 = bnd(rng);
  c.bc.vf = bnd(rng);
  if (type != tr::ProfileType::CubicSpline) {
    c.bc.a0 = bnd(rng);
    c.bc.af = bnd(rng);
  }
  return c;
}

tr::PiecewisePolynomial solve(const Case& c) {
  return tr::solveProfile(c.type, Eigen::Map<const Eigen::VectorXd>(c.knots.data(), c.knots.size()),
                          Eigen::Map<const Eigen::VectorXd>(c.durations.data(), c.durations.size()), c.bc);
}

class ProfileSweep : public ::testing::TestWithParam<tr::ProfileType> {};

}  // namespace

TEST_P(ProfileSweep, BoundaryConditionsAndC2ContinuityAtEveryKnot) {
  std::mt19937 rng(1234 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 200; ++trial) {
    const Case c = randomCase(rng, GetParam());
    const auto p = solve(c);
    const int S = static_cast<int>(c.degrees.size());
    ASSERT_EQ(p.segmentCount(), S);
    double T_min = 1e9;
    for (double d : c.durations) T_min = std::min(T_min, d);
    // Relative tolerances: the scale of each quantity.
    const double pos_scale = 3.0 + p.maxAbsDerivative(0);
    const double tol[3] = {1e-9 * pos_scale, 1e-9 * (pos_scale / T_min + p.maxAbsDerivative(1)),
                           1e-9 * (pos_scale / (T_min * T_min) + p.maxAbsDerivative(2))};
    for (int s = 0; s < S; ++s) {
      EXPECT_EQ(p.coefficients(s).size(), c.degrees[s] + 1);
      EXPECT_NEAR(p.segmentDuration(s), c.durations[s], 1e-12);
    }
    // Ends.
    const double t0 = p.startTime(), tf = p.endTime();
    EXPECT_NEAR(p.position(t0), c.knots.front(), tol[0]);
    EXPECT_NEAR(p.position(tf), c.knots.back(), tol[0]);
    const int last = S - 1;
    const Eigen::VectorXd& cl = p.coefficients(last);
    const double Tl = p.segmentDuration(last);
    EXPECT_NEAR(p.coefficients(0)[1], c.bc.v0, tol[1]);
    EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(cl, 1), Tl), c.bc.vf, tol[1]);
    if (c.type != tr::ProfileType::CubicSpline) {
      EXPECT_NEAR(2.0 * p.coefficients(0)[2], c.bc.a0, tol[2]);
      EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(cl, 2), Tl), c.bc.af, tol[2]);
    }
    // Interior knots: the left segment's end equals the right segment's start in position,
    // velocity and acceleration; prescribed knots are hit.
    for (int i = 1; i < S; ++i) {
      for (int o = 0; o <= 2; ++o) {
        const double left =
            tr::poly::evaluate(tr::poly::derivative(p.coefficients(i - 1), o), p.segmentDuration(i - 1));
        const double right = tr::poly::derivative(p.coefficients(i), o)[0];
        EXPECT_NEAR(left, right, tol[o]) << "knot " << i << " order " << o;
      }
      if (!std::isnan(c.positions[i])) {
        EXPECT_NEAR(p.position(p.segmentStart(i)), c.positions[i], tol[0]);
      }
    }
  }
}

TEST_P(ProfileSweep, AgreesWithAnIndependentGlobalTimeSolve) {
  std::mt19937 rng(99 + static_cast<int>(GetParam()));
  for (int trial = 0; trial < 100; ++trial) {
    const Case c = randomCase(rng, GetParam());
    const auto p = solve(c);
    const Reference ref =
        solveReference(c.degrees, c.durations, c.positions, c.bc, c.type != tr::ProfileType::CubicSpline);
    const double scale = 3.0 + p.maxAbsDerivative(0) + p.maxAbsDerivative(1) + p.maxAbsDerivative(2);
    for (int i = 0; i <= 200; ++i) {
      const double t = i == 200 ? p.endTime() : p.duration() * i / 200.0;
      const int s = ref.segmentAt(t);
      for (int o = 0; o <= 2; ++o) {
        EXPECT_NEAR(p.derivative(t, o), ref.eval(s, t, o), 1e-8 * scale) << "t " << t << " order " << o;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllProfiles, ProfileSweep,
                         ::testing::Values(tr::ProfileType::FourThreeFour, tr::ProfileType::ThreeFiveThree,
                                           tr::ProfileType::FiveCubic, tr::ProfileType::CubicSpline),
                         [](const auto& info) {
                           std::string n = tr::profileTypeName(info.param);
                           return n == "434"          ? std::string("P434")
                                  : n == "353"        ? std::string("P353")
                                  : n == "five-cubic" ? std::string("FiveCubic")
                                                      : std::string("Spline");
                         });

TEST(Profiles, RestToRestIsSymmetricForSymmetricKnots) {
  // θ: 0, 1, 9, 10 with durations 1, 4, 1: the motion is point-symmetric about its middle.
  for (auto type : {tr::ProfileType::FourThreeFour, tr::ProfileType::ThreeFiveThree}) {
    const auto p = tr::solveProfile(type, Eigen::Vector4d(0, 1, 9, 10), Eigen::Vector3d(1, 4, 1));
    for (double t = 0.0; t <= 6.0; t += 0.25) {
      EXPECT_NEAR(p.position(t) + p.position(6.0 - t), 10.0, 1e-10);
      EXPECT_NEAR(p.velocity(t), p.velocity(6.0 - t), 1e-10);
    }
    EXPECT_NEAR(p.velocity(0.0), 0.0, 1e-12);
    EXPECT_NEAR(p.acceleration(6.0 - 1e-12), 0.0, 1e-9);
  }
}

TEST(Profiles, LongSplineUsesTheSameConditions) {
  // 40 waypoints take the sparse path; it must satisfy the same conditions.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> pos(-1, 1), dur(0.2, 1.0);
  Eigen::VectorXd w(40), d(39);
  for (int i = 0; i < 40; ++i) w[i] = pos(rng);
  for (int i = 0; i < 39; ++i) d[i] = dur(rng);
  const auto p = tr::cubicSpline(w, d, 0.3, -0.2);
  EXPECT_NEAR(p.velocity(p.startTime()), 0.3, 1e-9);
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(p.position(p.knots()[i]), w[i], 1e-9);
    if (i > 0 && i < 39) {
      const auto& cl = p.coefficients(i - 1);
      const double Tl = p.segmentDuration(i - 1);
      EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(cl, 1), Tl), p.coefficients(i)[1], 1e-8);
      EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(cl, 2), Tl), 2 * p.coefficients(i)[2], 1e-7);
    }
  }
}

TEST(Profiles, SplineWithFreeEndPointsImposesEndAccelerations) {
  // Two free points (first and last interval halved; one interval in thirds) make room for
  // a0 and af: the spline passes through every knot, is C2 everywhere, and starts and ends with
  // the accelerations asked for.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-1, 1), dur(0.3, 2.0), bnd(-0.5, 0.5);
  for (int K : {2, 3, 4, 7}) {
    tr::ProfileRequest r;
    r.type = tr::ProfileType::CubicSpline;
    r.spline_end_accelerations = true;
    r.knots.resize(1, K);
    for (int k = 0; k < K; ++k) r.knots(0, k) = pos(rng);
    r.durations.resize(K - 1);
    for (int k = 0; k + 1 < K; ++k) r.durations[k] = dur(rng);
    const tr::BoundaryConditions bc{bnd(rng), bnd(rng), bnd(rng), bnd(rng)};
    r.boundary = {bc};
    const tr::PiecewisePolynomial p = tr::solveProfile(r).joint(0);
    ASSERT_EQ(p.segmentCount(), K + 1) << K;
    const double t0 = p.startTime(), tf = p.endTime();
    EXPECT_NEAR(tf - t0, r.durations.sum(), 1e-12) << K;
    EXPECT_NEAR(p.velocity(t0), bc.v0, 1e-9) << K;
    EXPECT_NEAR(p.acceleration(t0), bc.a0, 1e-9) << K;
    EXPECT_NEAR(p.velocity(tf), bc.vf, 1e-9) << K;
    EXPECT_NEAR(p.acceleration(tf), bc.af, 1e-9) << K;
    // Every knot at its time (the sums of the given durations).
    double t = t0;
    for (int k = 0; k < K; ++k) {
      EXPECT_NEAR(p.position(t), r.knots(0, k), 1e-9) << K << " knot " << k;
      if (k + 1 < K) t += r.durations[k];
    }
    // C2 at every segment joint, free points included.
    for (int s = 0; s + 1 < p.segmentCount(); ++s) {
      const auto& c = p.coefficients(s);
      const double T = p.segmentDuration(s);
      EXPECT_NEAR(tr::poly::evaluate(c, T), p.coefficients(s + 1)[0], 1e-9);
      EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(c, 1), T), p.coefficients(s + 1)[1], 1e-8);
      EXPECT_NEAR(tr::poly::evaluate(tr::poly::derivative(c, 2), T), 2 * p.coefficients(s + 1)[2], 1e-7);
    }
  }
  // Without the flag the clamped spline from rest has an end acceleration in general.
  const auto clamped = tr::cubicSpline(Eigen::Vector3d(0, 1, 0.5), Eigen::Vector2d(1, 1));
  EXPECT_GT(std::abs(clamped.acceleration(0.0)), 0.1);
}

TEST(Profiles, MultiJointEqualsPerJointSolves) {
  tr::ProfileRequest r;
  r.type = tr::ProfileType::FourThreeFour;
  r.knots.resize(3, 4);
  r.knots << 0, 0.1, 0.9, 1, 2, 2.5, -1, -1.2, 0.3, 0.3, 0.4, 5;
  r.durations = Eigen::Vector3d(0.5, 2.0, 0.7);
  r.boundary = {{0.1, 0.0, 0.0, 0.0}, {0.0, 0.2, 0.0, 0.0}, {0.0, 0.0, -0.3, 0.4}};
  r.start_time = 2.0;
  const auto traj = tr::solveProfile(r);
  EXPECT_EQ(traj.dof(), 3);
  EXPECT_DOUBLE_EQ(traj.startTime(), 2.0);
  for (int j = 0; j < 3; ++j) {
    const auto p = tr::solveProfile(r.type, r.knots.row(j).transpose(), r.durations, r.boundary[j], 2.0);
    for (double t = 2.0; t <= traj.endTime(); t += 0.1)
      EXPECT_NEAR(traj.evaluate(t).positions[j], p.position(t), 1e-12);
  }
}

TEST(Profiles, BadInputThrowsNamingTheField) {
  const auto expectError = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error, expected one mentioning " << needle;
    } catch (const multiarm::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  using T = tr::ProfileType;
  expectError([] { tr::solveProfile(T::FourThreeFour, Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(1, 1, 1)); }, "knots");
  expectError([] { tr::solveProfile(T::ThreeFiveThree, Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector2d(1, 1)); },
              "durations");
  expectError([] { tr::solveProfile(T::FiveCubic, Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector3d(1, 1, 1)); },
              "durations");
  expectError([] { tr::solveProfile(T::FourThreeFour, Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector3d(1, 0, 1)); },
              "durations[1]");
  expectError([] { tr::solveProfile(T::FourThreeFour, Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector3d(1, -2, 1)); },
              "durations[1]");
  expectError([] { tr::solveProfile(T::FourThreeFour, Eigen::Vector4d(0, NAN, 2, 3), Eigen::Vector3d(1, 1, 1)); },
              "knots[0][1]");
  expectError([] { tr::solveProfile(T::CubicSpline, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd()); }, "knots");
  expectError([] { tr::solveProfile(T::CubicSpline, Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(1, 1, 1)); },
              "durations");
  expectError(
      [] {
        tr::solveProfile(T::CubicSpline, Eigen::Vector3d(0, 1, 2), Eigen::Vector2d(1, 1), {0, 1.0, 0, 0});
      },
      "a0");
  expectError(
      [] {
        tr::solveProfile(T::FourThreeFour, Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector3d(1, 1, 1), {NAN, 0, 0, 0});
      },
      "v0");
  expectError([] { tr::parseProfileType("4-3-4"); }, "4-3-4");
}
