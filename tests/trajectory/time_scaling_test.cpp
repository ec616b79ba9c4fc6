#include "multiarm/trajectory/time_scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multiarm/core/error.hpp"

namespace tr = multiarm::trajectory;

namespace {

/// Dense-sampled max |v|/vmax and max |a|/amax over all joints (independent of the exact peaks).
std::pair<double, double> sampledRatios(const tr::JointTrajectory& traj, const Eigen::VectorXd& vmax,
                                        const Eigen::VectorXd& amax) {
  double rv = 0.0, ra = 0.0;
  tr::JointState s;
  for (int seg = 0; seg < traj.segmentCount(); ++seg) {
    const double t0 = traj.knots()[seg], t1 = traj.knots()[seg + 1];
    const int n = 3000;
    for (int i = 0; i <= n; ++i) {
      traj.evaluate(t0 + (t1 - t0) * i / n - (i == n ? 1e-12 * (t1 - t0) : 0.0), s);
      rv = std::max(rv, s.velocities.cwiseAbs().cwiseQuotient(vmax).maxCoeff());
      ra = std::max(ra, s.accelerations.cwiseAbs().cwiseQuotient(amax).maxCoeff());
    }
  }
  return {rv, ra};
}

tr::ProfileRequest randomRequest(std::mt19937& rng, tr::ProfileType type, int dof) {
  std::uniform_real_distribution<double> pos(-2.0, 2.0), dur(0.2, 1.5);
  tr::ProfileRequest r;
  r.type = type;
  const int K = type == tr::ProfileType::CubicSpline ? 6 : 4;
  r.knots.resize(dof, K);
  for (int j = 0; j < dof; ++j)
    for (int k = 0; k < K; ++k) r.knots(j, k) = pos(rng);
  r.durations.resize(tr::segmentCountFor(type, K));
  for (Eigen::Index s = 0; s < r.durations.size(); ++s) r.durations[s] = dur(rng);
  return r;
}

tr::TimeScalingRequest randomLimits(std::mt19937& rng, int dof) {
  std::uniform_real_distribution<double> v(0.2, 1.0), a(0.3, 2.0);
  tr::TimeScalingRequest l;
  l.max_velocity.resize(dof);
  l.max_acceleration.resize(dof);
  for (int j = 0; j < dof; ++j) l.max_velocity[j] = v(rng), l.max_acceleration[j] = a(rng);
  return l;
}

const tr::ProfileType kTypes[] = {tr::ProfileType::FourThreeFour, tr::ProfileType::ThreeFiveThree,
                                  tr::ProfileType::FiveCubic, tr::ProfileType::CubicSpline};

}  // namespace

TEST(TimeScaling, UniformRespectsEveryLimitAndOnePercentLessBreaksOne) {
  std::mt19937 rng(2024);
  for (auto type : kTypes) {
    for (int trial = 0; trial < 15; ++trial) {
      const auto req = randomRequest(rng, type, 3);
      const auto limits = randomLimits(rng, 3);
      const auto traj = tr::solveProfile(req);
      const auto res = tr::scaleUniformly(traj, limits);
      ASSERT_EQ(res.status, tr::TimeScalingStatus::Ok);
      const auto [rv, ra] = sampledRatios(res.trajectory, limits.max_velocity, limits.max_acceleration);
      EXPECT_LE(rv, 1.0 + 1e-12);
      EXPECT_LE(ra, 1.0 + 1e-12);
      EXPECT_NEAR(res.durations.sum(), res.factor * req.durations.sum(), 1e-9);
      // Reported peaks are those of the scaled trajectory and within the limits.
      EXPECT_TRUE(((res.peak_velocity - limits.max_velocity).array() <= 1e-12).all());
      EXPECT_TRUE(((res.peak_acceleration - limits.max_acceleration).array() <= 1e-12).all());
      if (res.factor > 1.0) {
        // Shrinking the stretch by 1% breaks a limit (seen by dense sampling, not the exact peaks).
        const auto tighter = traj.timeScaled(res.factor * 0.99);
        const auto [tv, ta] = sampledRatios(tighter, limits.max_velocity, limits.max_acceleration);
        EXPECT_GT(std::max(tv, ta), 1.0) << tr::profileTypeName(type) << " trial " << trial;
      }
    }
  }
}

TEST(TimeScaling, SpeedsUpOnlyWhenAllowed) {
  const auto traj =
      tr::solveProfile(tr::ProfileType::FourThreeFour, Eigen::Vector4d(0, 0.1, 0.9, 1.0), Eigen::Vector3d(2, 10, 2));
  tr::TimeScalingRequest limits;
  limits.max_velocity = Eigen::VectorXd::Constant(1, 1.0);
  limits.max_acceleration = Eigen::VectorXd::Constant(1, 1.0);
  const tr::JointTrajectory jt({traj});
  const auto keep = tr::scaleUniformly(jt, limits);
  EXPECT_DOUBLE_EQ(keep.factor, 1.0);
  EXPECT_NEAR(keep.trajectory.duration(), 14.0, 1e-12);
  limits.allow_speed_up = true;
  const auto fast = tr::scaleUniformly(jt, limits);
  EXPECT_LT(fast.factor, 1.0);
  EXPECT_NEAR(std::max(fast.peak_velocity[0], std::sqrt(fast.peak_acceleration[0])), 1.0, 1e-9);
}

TEST(TimeScaling, PerSegmentRespectsLimitsAndIsNoLongerThanUniform) {
  std::mt19937 rng(77);
  int strictly_better = 0;
  for (auto type : kTypes) {
    for (int trial = 0; trial < 6; ++trial) {
      const auto req = randomRequest(rng, type, 2);
      const auto limits = randomLimits(rng, 2);
      const auto uni = tr::scaleUniformly(tr::solveProfile(req), limits);
      const auto per = tr::scalePerSegment(req, limits);
      ASSERT_EQ(per.status, tr::TimeScalingStatus::Ok) << per.reason;
      const auto [rv, ra] = sampledRatios(per.trajectory, limits.max_velocity, limits.max_acceleration);
      EXPECT_LE(rv, 1.0 + 1e-9);
      EXPECT_LE(ra, 1.0 + 1e-9);
      EXPECT_LE(per.trajectory.duration(), uni.trajectory.duration() * (1 + 1e-9));
      // Every segment is at least as long as requested (no speed-up by default).
      EXPECT_TRUE(((per.durations - req.durations).array() >= -1e-12).all());
      if (per.trajectory.duration() < 0.98 * uni.trajectory.duration()) ++strictly_better;
      // Knots are still hit after re-solving.
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(per.trajectory.joint(j).position(per.trajectory.startTime()), req.knots(j, 0), 1e-9);
        EXPECT_NEAR(per.trajectory.joint(j).position(per.trajectory.endTime()), req.knots(j, req.knots.cols() - 1),
                    1e-9);
      }
    }
  }
  EXPECT_GT(strictly_better, 0) << "per-segment scaling never beat uniform scaling";
}

TEST(TimeScaling, KeepsBoundaryConditionsAndReportsInfeasible) {
  tr::ProfileRequest req;
  req.type = tr::ProfileType::ThreeFiveThree;
  req.knots = Eigen::RowVector4d(0, 0.5, 2.5, 3);
  req.durations = Eigen::Vector3d(0.5, 1.0, 0.5);
  req.boundary = {{0.4, 0.0, 0.2, 0.0}};
  tr::TimeScalingRequest limits;
  limits.max_velocity = Eigen::VectorXd::Constant(1, 1.0);
  limits.max_acceleration = Eigen::VectorXd::Constant(1, 2.0);
  const auto res = tr::scalePerSegment(req, limits);
  ASSERT_EQ(res.status, tr::TimeScalingStatus::Ok) << res.reason;
  EXPECT_NEAR(res.trajectory.joint(0).velocity(res.trajectory.startTime()), 0.4, 1e-9);
  EXPECT_LE(res.peak_velocity[0], 1.0 + 1e-12);
  EXPECT_LE(res.peak_acceleration[0], 2.0 + 1e-12);

  req.boundary = {{1.5, 0.0, 0.0, 0.0}};  // the initial velocity alone breaks vmax
  const auto bad = tr::scalePerSegment(req, limits);
  EXPECT_EQ(bad.status, tr::TimeScalingStatus::Infeasible);
  EXPECT_NE(bad.reason.find("joint 0"), std::string::npos) << bad.reason;
}

TEST(TimeScaling, RejectsBadLimits) {
  const tr::JointTrajectory traj({tr::profile434(Eigen::Vector4d(0, 1, 2, 3), Eigen::Vector3d(1, 1, 1))});
  tr::TimeScalingRequest limits;
  limits.max_velocity = Eigen::Vector2d(1, 1);  // wrong size
  limits.max_acceleration = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(tr::scaleUniformly(traj, limits), multiarm::Error);
  limits.max_velocity = Eigen::VectorXd::Constant(1, 0.0);
  EXPECT_THROW(tr::scaleUniformly(traj, limits), multiarm::Error);
  limits.max_velocity = Eigen::VectorXd::Constant(1, NAN);
  EXPECT_THROW(tr::scaleUniformly(traj, limits), multiarm::Error);
}

TEST(TimeScaling, PerSegmentWithNonZeroBoundaryIsFeasibleOrSaysInfeasible) {
  // With v0, a0 fixed, long durations make the peaks grow again (a0·T): stretching must not run away.
  std::mt19937 rng(555);
  std::uniform_real_distribution<double> b(-0.3, 0.3);
  int ok = 0;
  for (int trial = 0; trial < 40; ++trial) {
    auto req = randomRequest(rng, kTypes[trial % 4], 2);
    const bool spline = req.type == tr::ProfileType::CubicSpline;
    req.boundary = {{b(rng), spline ? 0.0 : b(rng), b(rng), spline ? 0.0 : b(rng)}};
    tr::TimeScalingRequest limits;
    limits.max_velocity = Eigen::Vector2d(0.5, 1.0);
    limits.max_acceleration = Eigen::Vector2d(0.4, 2.0);
    const auto res = tr::scalePerSegment(req, limits);
    if (res.status != tr::TimeScalingStatus::Ok) {
      EXPECT_FALSE(res.reason.empty());
      continue;
    }
    ++ok;
    const auto [rv, ra] = sampledRatios(res.trajectory, limits.max_velocity, limits.max_acceleration);
    EXPECT_LE(std::max(rv, ra), 1.0 + 1e-9) << "trial " << trial;
    EXPECT_NEAR(res.trajectory.joint(0).velocity(res.trajectory.startTime()), req.boundary[0].v0, 1e-9);
  }
  EXPECT_GT(ok, 10);
}
