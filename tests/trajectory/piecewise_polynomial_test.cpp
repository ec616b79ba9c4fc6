#include "multiarm/trajectory/piecewise_polynomial.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "multiarm/core/error.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace tr = multiarm::trajectory;

namespace {

tr::PiecewisePolynomial randomPolynomial(std::mt19937& rng, int segments, int degree) {
  std::uniform_real_distribution<double> c(-2.0, 2.0), d(0.3, 2.0);
  std::vector<double> knots{c(rng)};
  std::vector<Eigen::VectorXd> coeffs;
  for (int s = 0; s < segments; ++s) {
    knots.push_back(knots.back() + d(rng));
    Eigen::VectorXd v(degree + 1);
    for (int k = 0; k <= degree; ++k) v[k] = c(rng);
    coeffs.push_back(v);
  }
  return tr::PiecewisePolynomial(knots, coeffs);
}

}  // namespace

TEST(PiecewisePolynomial, EvaluatesAscendingPowersOfLocalTime) {
  // Segment 0 on [1, 3]: 1 + 2x + 3x²; segment 1 on [3, 4]: 5 − x³, x = τ − τ_s.
  tr::PiecewisePolynomial p({1.0, 3.0, 4.0}, {Eigen::Vector3d(1, 2, 3), Eigen::Vector4d(5, 0, 0, -1)});
  EXPECT_EQ(p.segmentCount(), 2);
  EXPECT_DOUBLE_EQ(p.duration(), 3.0);
  EXPECT_DOUBLE_EQ(p.position(2.0), 1 + 2 + 3);
  EXPECT_DOUBLE_EQ(p.velocity(2.0), 2 + 6);
  EXPECT_DOUBLE_EQ(p.acceleration(2.0), 6);
  EXPECT_DOUBLE_EQ(p.jerk(2.0), 0);
  EXPECT_DOUBLE_EQ(p.position(3.0), 5.0);  // the knot belongs to the segment starting there
  EXPECT_DOUBLE_EQ(p.position(3.5), 5.0 - 0.125);
  EXPECT_DOUBLE_EQ(p.velocity(3.5), -3 * 0.25);
  EXPECT_DOUBLE_EQ(p.acceleration(3.5), -6 * 0.5);
  EXPECT_DOUBLE_EQ(p.jerk(3.5), -6);
  EXPECT_DOUBLE_EQ(p.position(4.0), 4.0);  // end value of the last segment
  // Clamped outside: held position, zero derivatives.
  EXPECT_DOUBLE_EQ(p.position(0.0), 1.0);
  EXPECT_DOUBLE_EQ(p.velocity(0.0), 0.0);
  EXPECT_DOUBLE_EQ(p.position(9.0), 4.0);
  EXPECT_DOUBLE_EQ(p.acceleration(9.0), 0.0);
  EXPECT_EQ(p.segmentIndex(-5.0), 0);
  EXPECT_EQ(p.segmentIndex(2.999), 0);
  EXPECT_EQ(p.segmentIndex(3.0), 1);
  EXPECT_EQ(p.segmentIndex(99.0), 1);
  EXPECT_EQ(p.coefficients(1)[3], -1.0);
}

TEST(PiecewisePolynomial, RejectsBadConstruction) {
  EXPECT_THROW(tr::PiecewisePolynomial({0.0}, {}), multiarm::Error);
  EXPECT_THROW(tr::PiecewisePolynomial({0.0, 1.0, 2.0}, {Eigen::Vector2d(1, 1)}), multiarm::Error);
  EXPECT_THROW(tr::PiecewisePolynomial({0.0, 0.0}, {Eigen::Vector2d(1, 1)}), multiarm::Error);
  EXPECT_THROW(tr::PiecewisePolynomial({0.0, NAN}, {Eigen::Vector2d(1, 1)}), multiarm::Error);
  EXPECT_THROW(tr::PiecewisePolynomial({0.0, 1.0}, {Eigen::VectorXd()}), multiarm::Error);
  EXPECT_THROW(tr::PiecewisePolynomial({0.0, 1.0}, {Eigen::Vector2d(1, INFINITY)}), multiarm::Error);
}

TEST(PiecewisePolynomial, DerivativesMatchFiniteDifferences) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto p = randomPolynomial(rng, 3, 5);
    const double h = 1e-5;
    for (double t = p.startTime() + 0.01; t < p.endTime() - 0.01; t += 0.037) {
      if (p.segmentIndex(t - h) != p.segmentIndex(t + h)) continue;
      for (int o = 0; o < 3; ++o) {
        const double fd = (p.derivative(t + h, o) - p.derivative(t - h, o)) / (2 * h);
        EXPECT_NEAR(fd, p.derivative(t, o + 1), 1e-5 * (1 + std::abs(fd)));
      }
    }
  }
}

TEST(PiecewisePolynomial, ExactPeaksBoundDenseSamplingAndAreAttained) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const auto p = randomPolynomial(rng, 3, 2 + trial % 4);
    for (int order = 0; order <= 2; ++order) {
      double sampled = 0.0;
      for (int s = 0; s < p.segmentCount(); ++s) {
        const int n = 4000;
        for (int i = 0; i <= n; ++i) {
          const double x = p.segmentDuration(s) * i / n;
          sampled = std::max(sampled, std::abs(tr::poly::evaluate(tr::poly::derivative(p.coefficients(s), order), x)));
        }
      }
      const double exact = p.maxAbsDerivative(order);
      EXPECT_GE(exact, sampled * (1 - 1e-12));
      EXPECT_LE(exact, sampled * (1 + 1e-5) + 1e-12) << "order " << order;
    }
  }
}

TEST(PiecewisePolynomial, RealRootsOfKnownPolynomials) {
  // (x − 0.5)(x − 1.5)(x − 2.5)(x + 3) = expand via convolution.
  Eigen::VectorXd c = Eigen::VectorXd::Constant(1, 1.0);
  for (double r : {0.5, 1.5, 2.5, -3.0}) {
    Eigen::VectorXd next = Eigen::VectorXd::Zero(c.size() + 1);
    next.head(c.size()) -= r * c;
    next.tail(c.size()) += c;
    c = next;
  }
  auto roots = tr::poly::realRootsIn(c, 0.0, 2.0);
  std::sort(roots.begin(), roots.end());
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(roots[0], 0.5, 1e-10);
  EXPECT_NEAR(roots[1], 1.5, 1e-10);
  EXPECT_TRUE(tr::poly::realRootsIn(Eigen::Vector3d(1, 0, 1), -5, 5).empty());  // 1 + x²
}

// Roots by bracketing between the derivative's roots, checked against polynomials built from
// known roots (degrees 3 to 9, clustered roots 1e-4 apart, a double root, roots on the ends).
TEST(PiecewisePolynomial, RealRootsOfRandomPolynomialsWithKnownRoots) {
  const auto fromRoots = [](const std::vector<double>& roots, double lead) {
    Eigen::VectorXd c = Eigen::VectorXd::Constant(1, lead);
    for (double r : roots) {
      Eigen::VectorXd next = Eigen::VectorXd::Zero(c.size() + 1);
      next.head(c.size()) -= r * c;
      next.tail(c.size()) += c;
      c = next;
    }
    return c;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 3.0), lead(0.1, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int degree = 3 + trial % 7;
    std::vector<double> roots;
    for (int k = 0; k < degree; ++k) roots.push_back(u(rng));
    if (trial % 5 == 0) roots[1] = roots[0] + 1e-4;  // a close pair
    const Eigen::VectorXd c = fromRoots(roots, (trial % 2 ? 1.0 : -1.0) * lead(rng));
    std::vector<double> expected;
    for (double r : roots) {
      if (r >= 0.0 && r <= 2.0) expected.push_back(r);
    }
    std::sort(expected.begin(), expected.end());
    std::vector<double> found = tr::poly::realRootsIn(c, 0.0, 2.0);
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < found.size(); ++i) EXPECT_NEAR(found[i], expected[i], 1e-7) << "trial " << trial;
  }
  // A double root at 1 (touching zero) and roots exactly on the interval's ends.
  const std::vector<double> twice = tr::poly::realRootsIn(fromRoots({1.0, 1.0, 4.0}, 1.0), 0.0, 2.0);
  ASSERT_FALSE(twice.empty());
  for (double x : twice) EXPECT_NEAR(x, 1.0, 1e-6);
  std::vector<double> ends = tr::poly::realRootsIn(fromRoots({0.0, 2.0, 5.0}, 1.0), 0.0, 2.0);
  std::sort(ends.begin(), ends.end());
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(ends[0], 0.0);
  EXPECT_NEAR(ends[1], 2.0, 1e-12);
}

TEST(PiecewisePolynomial, IntegratedSquaredJerkMatchesQuadrature) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const auto p = randomPolynomial(rng, 2, 5);
    double sum = 0.0;
    for (int s = 0; s < p.segmentCount(); ++s) {
      const int n = 20000;
      const double T = p.segmentDuration(s), h = T / n;
      for (int i = 0; i < n; ++i) {
        const double j = p.jerk(p.segmentStart(s) + (i + 0.5) * h);
        sum += j * j * h;  // midpoint rule
      }
    }
    EXPECT_NEAR(p.integratedSquaredJerk(), sum, 1e-6 * sum);
  }
}

TEST(PiecewisePolynomial, TimeScalingSlowsDownTheSameMotion) {
  std::mt19937 rng(5);
  const auto p = randomPolynomial(rng, 3, 4);
  const double k = 1.7;
  const auto q = p.timeScaled(k);
  EXPECT_NEAR(q.duration(), k * p.duration(), 1e-12);
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    const double t = p.startTime() + u * p.duration();
    const double tq = q.startTime() + u * q.duration();
    EXPECT_NEAR(q.position(tq), p.position(t), 1e-9);
    EXPECT_NEAR(q.velocity(tq), p.velocity(t) / k, 1e-9);
    EXPECT_NEAR(q.acceleration(tq), p.acceleration(t) / (k * k), 1e-9);
  }
  EXPECT_THROW(p.timeScaled(0.0), multiarm::Error);
  EXPECT_THROW(p.timeScaled(NAN), multiarm::Error);
}

TEST(SampleTimes, EveryDtPlusEveryKnot) {
  const std::vector<double> knots{0.0, 0.25, 1.0, 1.33};
  const auto t = tr::sampleTimes(knots, 0.1);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 1.33);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
  for (double k : knots) EXPECT_NE(std::find(t.begin(), t.end(), k), t.end()) << k;
  for (int i = 0; i <= 13; ++i) {
    const double g = 0.1 * i;
    EXPECT_TRUE(std::any_of(t.begin(), t.end(), [&](double x) { return std::abs(x - g) < 1e-12; })) << g;
  }
  EXPECT_EQ(t.size(), 14u + 2u);  // 0, 0.1..1.3 and the knots 0.25, 1.33 (0 and 1.0 coincide)
  EXPECT_THROW(tr::sampleTimes(knots, 0.0), multiarm::Error);
  EXPECT_THROW(tr::sampleTimes(knots, -1.0), multiarm::Error);
}

// sampleTimes merges the grid and the knots in one pass: the same times, to the bit, as sorting
// their union and dropping each time within 1e-9 dt of the one kept before it (a knot value
// replacing a grid value a rounding away from it), also with knots on, next to and between grid
// points, knots that nearly coincide, and knots out of order.
TEST(SampleTimes, OnePassMergeIsTheSortedUnion) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 400; ++trial) {
    const double dt = trial % 3 == 0 ? 1e-3 : 0.01 + 0.2 * unit(rng);
    const double t0 = -1.0 + 2.0 * unit(rng);
    std::vector<double> knots{t0};
    const int count = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < count; ++k) {
      const double step = dt * (0.1 + 20.0 * unit(rng));
      switch (rng() % 4) {
        case 0:  // on a grid point
          knots.push_back(t0 + std::round((knots.back() + step - t0) / dt) * dt);
          break;
        case 1:  // a rounding away from a grid point
          knots.push_back(t0 + std::round((knots.back() + step - t0) / dt) * dt + dt * 1e-12);
          break;
        case 2:  // next to the knot before
          knots.push_back(knots.back() + dt * 1e-10);
          break;
        default:
          knots.push_back(knots.back() + step);
      }
    }
    if (trial % 10 == 0) std::shuffle(knots.begin() + 1, knots.end() - 1, rng);
    std::vector<double> all;
    const double last = knots.back();
    const long steps = static_cast<long>(std::floor((last - t0) / dt));
    for (long k = 0; k <= steps; ++k) all.push_back(t0 + static_cast<double>(k) * dt);
    all.insert(all.end(), knots.begin(), knots.end());
    std::sort(all.begin(), all.end());
    std::vector<double> sorted_knots = knots;
    std::sort(sorted_knots.begin(), sorted_knots.end());
    std::vector<double> expected;
    for (double t : all) {
      if (t > last) continue;
      if (!expected.empty() && t - expected.back() <= 1e-9 * dt) {
        if (std::binary_search(sorted_knots.begin(), sorted_knots.end(), t)) expected.back() = t;
        continue;
      }
      expected.push_back(t);
    }
    const std::vector<double> got = tr::sampleTimes(knots, dt);
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], expected[i]) << "trial " << trial << " sample " << i;
  }
}

TEST(JointTrajectory, SharedKnotsAndVectorEvaluation) {
  std::mt19937 rng(9);
  const auto a = randomPolynomial(rng, 2, 3);
  const auto b = tr::PiecewisePolynomial(a.knots(), {Eigen::Vector2d(1, 2), Eigen::Vector3d(3, -1, 0.5)});
  const tr::JointTrajectory traj({a, b});
  EXPECT_EQ(traj.dof(), 2);
  const double t = a.startTime() + 0.6 * a.duration();
  const auto s = traj.evaluate(t);
  EXPECT_DOUBLE_EQ(s.positions[0], a.position(t));
  EXPECT_DOUBLE_EQ(s.velocities[1], b.velocity(t));
  EXPECT_DOUBLE_EQ(s.accelerations[1], b.acceleration(t));
  EXPECT_DOUBLE_EQ(traj.peakVelocities()[0], a.maxAbsDerivative(1));
  EXPECT_DOUBLE_EQ(traj.peakAccelerations()[1], b.maxAbsDerivative(2));
  EXPECT_DOUBLE_EQ(traj.integratedSquaredJerk()[0], a.integratedSquaredJerk());
  const auto samples = traj.sample(0.05);
  EXPECT_DOUBLE_EQ(samples.back().t, traj.endTime());
  auto shifted = a.knots();
  shifted[1] += 0.01;
  EXPECT_THROW(
      tr::JointTrajectory({a, tr::PiecewisePolynomial(shifted, {Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 2)})}),
      multiarm::Error);
  EXPECT_THROW(tr::JointTrajectory(std::vector<tr::PiecewisePolynomial>{}), multiarm::Error);
}

TEST(PiecewisePolynomial, FusedEvaluationEqualsSeparateDerivatives) {
  std::mt19937 rng(13);
  const auto p = randomPolynomial(rng, 4, 5);
  for (double t = p.startTime() - 0.5; t <= p.endTime() + 0.5; t += 0.0173) {
    double x, v, a;
    p.evaluate(t, x, v, a);
    EXPECT_NEAR(x, p.position(t), 1e-12 * (1 + std::abs(x)));
    EXPECT_NEAR(v, p.velocity(t), 1e-12 * (1 + std::abs(v)));
    EXPECT_NEAR(a, p.acceleration(t), 1e-12 * (1 + std::abs(a)));
  }
  double x, v, a;
  p.evaluate(p.endTime(), x, v, a);
  EXPECT_DOUBLE_EQ(v, p.velocity(p.endTime()));
}

// range(): exact extremes bound dense sampling of each segment (over its closed interval: the
// random profiles jump at knots), are attained where it says, and the whole range is the segments'.
TEST(PiecewisePolynomial, ExactRangeBoundsDenseSamplingAndIsAttained) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const auto p = randomPolynomial(rng, 3, 1 + trial % 6);
    const tr::ValueRange r = p.range();
    double seg_lo = INFINITY, seg_hi = -INFINITY;
    for (int s = 0; s < p.segmentCount(); ++s) {
      const Eigen::VectorXd& c = p.coefficients(s);
      const double t0 = p.segmentStart(s), T = p.segmentDuration(s);
      double lo = INFINITY, hi = -INFINITY;
      const int n = 12000;
      for (int i = 0; i <= n; ++i) {
        const double v = tr::poly::evaluate(c, T * i / n);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const tr::ValueRange q = p.range(s);
      EXPECT_LE(q.min, lo + 1e-12);
      EXPECT_GE(q.max, hi - 1e-12);
      EXPECT_GE(q.min, lo - 1e-4 * (hi - lo) - 1e-12);
      EXPECT_LE(q.max, hi + 1e-4 * (hi - lo) + 1e-12);
      ASSERT_GE(q.min_time, t0);
      ASSERT_LE(q.max_time, t0 + T);
      EXPECT_NEAR(tr::poly::evaluate(c, q.min_time - t0), q.min, 1e-12);
      EXPECT_NEAR(tr::poly::evaluate(c, q.max_time - t0), q.max, 1e-12);
      seg_lo = std::min(seg_lo, q.min);
      seg_hi = std::max(seg_hi, q.max);
    }
    EXPECT_EQ(seg_lo, r.min);
    EXPECT_EQ(seg_hi, r.max);
  }
}

// The allocation-free helpers agree with the allocating ones.
TEST(PiecewisePolynomial, PointerHelpersMatchTheVectorHelpers) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int n = 0; n <= 20; ++n) {
    Eigen::VectorXd c(n);
    for (int k = 0; k < n; ++k) c[k] = u(rng);
    const double x = u(rng);
    for (int order = 0; order <= 4; ++order) {
      const Eigen::VectorXd d = tr::poly::derivative(c, order);
      const double expected = d.size() ? tr::poly::evaluate(d, x) : 0.0;
      EXPECT_NEAR(tr::poly::derivativeAt(c, order, x), expected, 1e-9 * (1.0 + std::abs(expected)))
          << n << " " << order;
      if (n > 0) {
        std::vector<double> out(static_cast<size_t>(n));
        const int m = tr::poly::derivativeInto(c.data(), n, order, out.data());
        EXPECT_EQ(m, static_cast<int>(d.size()));
        EXPECT_NEAR(tr::poly::evaluate(out.data(), m, x), expected, 1e-9 * (1.0 + std::abs(expected)));
      }
    }
  }
}

// position(t, segment) is position(t) to the bit whatever the hint: times in order (the hint
// moves forward), at random (it jumps), on the knots, before the start and after the end.
TEST(PiecewisePolynomial, HintedPositionIsThePositionForAnyHint) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> coef(-3.0, 3.0), gap(0.01, 2.0);
  long checked = 0, moved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int segments = 1 + trial % 9;
    std::vector<double> knots{coef(rng)};
    std::vector<Eigen::VectorXd> coefficients;
    for (int s = 0; s < segments; ++s) {
      knots.push_back(knots.back() + gap(rng));
      Eigen::VectorXd c(1 + (s + trial) % 6);
      for (Eigen::Index k = 0; k < c.size(); ++k) c[k] = coef(rng);
      coefficients.push_back(c);
    }
    const tr::PiecewisePolynomial p(knots, coefficients);
    std::vector<double> times = knots;
    std::uniform_real_distribution<double> when(p.startTime() - 0.5, p.endTime() + 0.5);
    for (int k = 0; k < 60; ++k) times.push_back(when(rng));
    times.push_back(std::nextafter(p.endTime(), -1e300));
    times.push_back(std::nextafter(p.startTime(), 1e300));
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    for (const std::vector<double>* order : {&times, &sorted}) {
      int hint = trial % 3 == 0 ? -5 : trial % 3 == 1 ? 1000 : 0;  // hints out of range are allowed too
      for (double t : *order) {
        const int before = hint;
        const double v = p.position(t, hint), w = p.position(t);
        ASSERT_EQ(std::memcmp(&v, &w, sizeof v), 0) << "t " << t << " trial " << trial;
        ASSERT_GE(hint, 0);
        ASSERT_LT(hint, p.segmentCount());
        if (t >= p.startTime() && t < p.endTime()) {
          ASSERT_EQ(hint, p.segmentIndex(t));
        }
        moved += hint != before;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 20000);
  EXPECT_GT(moved, 2000);  // the hint was wrong often: the fallbacks were exercised
}
