// planning::verifyTrajectories: sampled trajectories against the scene's limits and collision
// model, independently of any planner (what `multiarm check --trajectory` runs).
#include <gtest/gtest.h>

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/verify_trajectories.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace multiarm {
namespace {

using planning::certification::SampledTrajectory;

using multiarm::test::sandPool;

/// Rest-to-rest quintic from a to b in T seconds, sampled every dt, starting at t0.
SampledTrajectory quintic(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double T, double dt, double t0 = 0.0) {
  SampledTrajectory s;
  const int n = static_cast<int>(std::round(T / dt));
  for (int k = 0; k <= n; ++k) {
    const double u = k * dt / T;
    const double p = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    const double dp = (30 * u * u - 60 * u * u * u + 30 * std::pow(u, 4)) / T;
    const double ddp = (60 * u - 180 * u * u + 120 * u * u * u) / (T * T);
    s.t.push_back(t0 + k * dt);
    s.positions.push_back(a + p * (b - a));
    s.velocities.push_back(dp * (b - a));
    s.accelerations.push_back(ddp * (b - a));
  }
  return s;
}

/// `second` appended to `first` (its first sample dropped, shifted to start where `first` ends).
SampledTrajectory then(SampledTrajectory first, const SampledTrajectory& second) {
  const double t0 = first.t.back();
  for (std::size_t k = 1; k < second.t.size(); ++k) {
    first.t.push_back(t0 + second.t[k]);
    first.positions.push_back(second.positions[k]);
    first.velocities.push_back(second.velocities[k]);
    first.accelerations.push_back(second.accelerations[k]);
  }
  return first;
}

/// The crossing solved by taking turns: the receiver scans its line while the transmitter waits,
/// then the transmitter scans (each move 4 m in 16 s, within the limits).
std::vector<SampledTrajectory> takingTurns() {
  // The receiver's girder sweeps the whole pool (issue 12's rig): the transmitter lifts its antenna
  // to its lift-off knot over the girder, the receiver passes, then the transmitter goes on.
  const scene::Problem& p = sandPool().problem("crossing");
  const double T = 16.0, dt = 0.1;
  const auto& tx = p.arms[0];
  const auto& rx = p.arms[1];
  const Eigen::VectorXd& lifted = *tx.lift_off;
  return {then(then(quintic(tx.start, lifted, T, dt), quintic(lifted, lifted, T, dt)), quintic(lifted, tx.goal, T, dt)),
          then(then(quintic(rx.start, rx.start, T, dt), quintic(rx.start, rx.goal, T, dt)),
               quintic(rx.goal, rx.goal, T, dt))};
}

planning::certification::VerificationSettings crossing() {
  planning::certification::VerificationSettings s;
  s.problem = "crossing";
  return s;
}

TEST(VerifyTrajectories, TakingTurnsOnTheCrossingHolds) {
  const auto v = planning::certification::verifyTrajectories(sandPool(), takingTurns(), crossing());
  EXPECT_TRUE(v.ok);
  EXPECT_TRUE(v.endpoints_checked);
  EXPECT_DOUBLE_EQ(v.duration_s, 48.0);
  EXPECT_EQ(v.collision.samples, 481u);
  EXPECT_EQ(v.collision.segments_certified, 480);
  EXPECT_GT(v.collision.distance_queries, 480);
  EXPECT_GT(v.collision.min_robot_distance_m, sandPool().safetyDistance());
  // The receiver's girder rides 0.1 m over the short walls (issue 12's rig), closer than the antennas' 0.15 m over the
  // sand.
  EXPECT_NEAR(v.collision.min_obstacle_distance_m, 0.10, 1e-6);
}

TEST(VerifyTrajectories, ARobotParkedOnTheOthersLineCollides) {
  const scene::Problem& p = sandPool().problem("crossing");
  Eigen::VectorXd parked = p.arms[0].start;
  parked.head(3) << 6.5, 2.5, 1.0;  // transmitter antenna at (7, 3), on the receiver's line
  const std::vector<SampledTrajectory> t = {quintic(parked, parked, 16.0, 0.1),
                                            quintic(p.arms[1].start, p.arms[1].goal, 16.0, 0.1)};
  const auto v = planning::certification::verifyTrajectories(sandPool(), t);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.endpoints_checked);
  EXPECT_FALSE(v.collision.ok());
  EXPECT_TRUE(v.position_limits.ok());
  ASSERT_TRUE(v.collision.first.has_value());
  EXPECT_GT(v.collision.first->t, 0.0);
  EXPECT_LT(v.collision.first->t, 8.0);  // before the receiver reaches the line's middle
  EXPECT_TRUE(v.collision.first->pair.has_value() || v.collision.first->segment_t.has_value());
}

TEST(VerifyTrajectories, LimitContinuityAndEndpointViolationsAreCountedWithTheFirst) {
  auto t = takingTurns();
  t[1].velocities[80][0] = 0.9;  // above the 0.5 m/s limit
  t[1].positions[40][1] += 0.6;  // a jump
  const auto v = planning::certification::verifyTrajectories(sandPool(), t, crossing());
  EXPECT_FALSE(v.ok);
  ASSERT_FALSE(v.velocity_limits.ok());
  EXPECT_EQ(v.velocity_limits.first->robot, "receiver");
  EXPECT_EQ(v.velocity_limits.first->joint, "x_axis");
  EXPECT_NEAR(v.velocity_limits.first->t, 8.0, 1e-9);
  EXPECT_DOUBLE_EQ(*v.velocity_limits.first->value, 0.9);
  EXPECT_FALSE(v.continuity.ok());
  EXPECT_TRUE(v.position_limits.ok());

  planning::certification::VerificationSettings acute;
  acute.problem = "acute";
  EXPECT_FALSE(planning::certification::verifyTrajectories(sandPool(), takingTurns(), acute).endpoints.ok());
}

TEST(VerifyTrajectories, TimeThatDoesNotIncreaseSkipsTheCollisionCheck) {
  auto t = takingTurns();
  t[0].t[10] = t[0].t[9];
  const auto v = planning::certification::verifyTrajectories(sandPool(), t);
  EXPECT_FALSE(v.ok);
  EXPECT_FALSE(v.continuity.ok());
  EXPECT_FALSE(v.collision.ok());
  EXPECT_EQ(v.collision.skipped, "time stamps do not increase");
}

TEST(VerifyTrajectories, BadInputThrows) {
  auto one = takingTurns();
  one.pop_back();
  EXPECT_THROW(planning::certification::verifyTrajectories(sandPool(), one), Error);
  auto empty = takingTurns();
  empty[1] = SampledTrajectory{};
  EXPECT_THROW(planning::certification::verifyTrajectories(sandPool(), empty), Error);
  auto short_vector = takingTurns();
  short_vector[0].accelerations[3] = Eigen::VectorXd::Zero(5);
  EXPECT_THROW(planning::certification::verifyTrajectories(sandPool(), short_vector), Error);
  planning::certification::VerificationSettings nowhere;
  nowhere.problem = "nowhere";
  EXPECT_THROW(planning::certification::verifyTrajectories(sandPool(), takingTurns(), nowhere), Error);
}

}  // namespace
}  // namespace multiarm
