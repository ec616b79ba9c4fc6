// countInteriorStops decides runs of samples from bounds on each segment's velocity and
// evaluates only the runs those cannot decide: its count must be the one a plain evaluation of
// every sample (PiecewisePolynomial::evaluate at the 1 ms samples and the knots) gives, also for
// velocities that hover about the stop speed or sit on it exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace mp = multiarm::planning;
namespace mt = multiarm::trajectory;

namespace {

/// The stop count from every sample evaluated, with the run rules of the header spelled out.
int referenceStops(const mt::JointTrajectory& tr) {
  const std::vector<double> times = mt::sampleTimes(tr.knots(), mp::types::kStopSampleStep);
  std::vector<bool> moving;
  for (double t : times) {
    bool any = false;
    for (int j = 0; j < tr.dof(); ++j) {
      double p, v, a;
      tr.joint(j).evaluate(t, p, v, a);
      any = any || std::abs(v) >= mp::types::kStopSpeed;
    }
    moving.push_back(any);
  }
  int first = -1, last = -1;
  for (int k = 0; k < static_cast<int>(times.size()); ++k) {
    if (!moving[k]) continue;
    if (first < 0) first = k;
    last = k;
  }
  int stops = 0;
  for (int k = first + 1; first >= 0 && k < last;) {
    if (moving[k]) {
      ++k;
      continue;
    }
    const int rest = k;
    while (!moving[k]) ++k;  // ends before `last`, which moves
    if (times[k - 1] - times[rest] >= mp::types::kStopDuration - 1e-12) ++stops;
  }
  return stops;
}

/// A segment's coefficients (ascending powers, local time) of one of several kinds: a wait, a
/// rest-to-rest quintic whose peak speed is near the stop speed, a line at or next to the stop
/// speed, or a random polynomial of degree up to 7 scaled to speeds about the stop speed.
Eigen::VectorXd randomSegment(std::mt19937& rng, double duration, double start) {
  std::uniform_int_distribution<int> kind(0, 4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double speed = mp::types::kStopSpeed;
  switch (kind(rng)) {
    case 0:
      return Eigen::VectorXd::Constant(1, start);
    case 1: {  // peak speed 15/8 h / T in [0.5, 2] x the stop speed
      const double peak = speed * (1.25 + 0.75 * unit(rng));
      const double h = peak * duration * 8.0 / 15.0 * (unit(rng) < 0.0 ? -1.0 : 1.0);
      Eigen::VectorXd c = Eigen::VectorXd::Zero(6);
      const double T = duration;
      c << start, 0.0, 0.0, 10.0 * h / std::pow(T, 3), -15.0 * h / std::pow(T, 4), 6.0 * h / std::pow(T, 5);
      return c;
    }
    case 2: {  // a line at the stop speed, or one ulp-scale step either side
      const double factors[] = {1.0, 1.0 + 1e-15, 1.0 - 1e-15, 1.0 + 1e-9, 1.0 - 1e-9};
      Eigen::VectorXd c(2);
      c << start, speed * factors[std::uniform_int_distribution<int>(0, 4)(rng)] * (unit(rng) < 0.0 ? -1.0 : 1.0);
      return c;
    }
    default: {
      const int degree = std::uniform_int_distribution<int>(1, 7)(rng);
      Eigen::VectorXd c(degree + 1);
      c[0] = start;
      for (int i = 1; i <= degree; ++i) c[i] = 3.0 * speed * unit(rng) / std::pow(duration, i - 1) / i;
      return c;
    }
  }
}

TEST(InteriorStops, RunDecisionsCountAsEverySampleEvaluated) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> seg_duration(0.004, 0.9);
  int total_stops = 0, trajectories_with_stops = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int segments = std::uniform_int_distribution<int>(1, 12)(rng);
    const int dof = std::uniform_int_distribution<int>(1, 3)(rng);
    std::vector<double> knots{std::uniform_real_distribution<double>(-0.5, 0.5)(rng)};
    for (int s = 0; s < segments; ++s) knots.push_back(knots.back() + seg_duration(rng));
    std::vector<mt::PiecewisePolynomial> joints;
    for (int j = 0; j < dof; ++j) {
      std::vector<Eigen::VectorXd> coefficients;
      for (int s = 0; s < segments; ++s) coefficients.push_back(randomSegment(rng, knots[s + 1] - knots[s], 0.1 * j));
      joints.emplace_back(knots, coefficients);
    }
    const mt::JointTrajectory tr(joints);
    const int expected = referenceStops(tr);
    EXPECT_EQ(mp::types::countInteriorStops(tr), expected) << "trial " << trial;
    total_stops += expected;
    trajectories_with_stops += expected > 0 ? 1 : 0;
  }
  // The draw exercises the count: many trajectories stop, some several times.
  EXPECT_GT(trajectories_with_stops, 50);
  EXPECT_GT(total_stops, 150);
}

}  // namespace
