#include "multiarm/trajectory/cartesian_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "multiarm/core/error.hpp"

namespace tr = multiarm::trajectory;

namespace {

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  F.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;
  return F;
}

tr::CartesianPath randomPath(std::mt19937& rng, int lines, double tau) {
  std::uniform_real_distribution<double> d(1.0, 2.0);
  std::vector<Eigen::Isometry3d> poses;
  std::vector<double> durations;
  for (int i = 0; i <= lines; ++i) poses.push_back(randomPose(rng));
  for (int i = 0; i < lines; ++i) durations.push_back(d(rng));
  return tr::CartesianPath(poses, durations, tau);
}

/// ω from the orientation by central differences: q(t+h) q(t−h)⁻¹ ≈ rotation by 2hω.
Eigen::Vector3d fdAngularVelocity(const tr::CartesianPath& p, double t, double h) {
  const Eigen::AngleAxisd aa(p.evaluate(t + h).orientation * p.evaluate(t - h).orientation.inverse());
  return aa.axis() * aa.angle() / (2 * h);
}

bool inBlend(const tr::CartesianPath& p, double t) {
  for (int i = 1; i < p.lineCount(); ++i)
    if (std::abs(t - p.knotTimes()[i]) <= p.blendHalfWidth()) return true;
  return false;
}

}  // namespace

TEST(CartesianPath, OutsideBlendsTheTipStaysOnTheSegmentAndTurnsAboutOneAxis) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 10; ++trial) {
    const auto path = randomPath(rng, 3, 0.3);
    for (int line = 0; line < path.lineCount(); ++line) {
      const Eigen::Vector3d p0 = path.poses()[line].translation(), p1 = path.poses()[line + 1].translation();
      const Eigen::Matrix3d R0 = path.poses()[line].linear();
      const Eigen::Vector3d n = path.lineAxis(line);
      EXPECT_NEAR(n.norm(), 1.0, 1e-12);
      for (int i = 0; i <= 50; ++i) {
        const double t = path.knotTimes()[line] + path.durations()[line] * i / 50.0;
        if (inBlend(path, t)) continue;
        const auto s = path.evaluate(t);
        // On the segment: p = p0 + u (p1 − p0) with u ∈ [0, 1] and no perpendicular offset.
        const Eigen::Vector3d d = p1 - p0;
        const double u = (s.position - p0).dot(d) / d.squaredNorm();
        EXPECT_GE(u, -1e-12);
        EXPECT_LE(u, 1 + 1e-12);
        EXPECT_LT((s.position - (p0 + u * d)).norm(), 1e-12);
        EXPECT_NEAR(u, i / 50.0, 1e-9);  // uniform motion, λ(t) = (T − t)/T
        // Orientation: a unit quaternion, R0⁻¹R(t) a rotation about n by u·θ.
        EXPECT_NEAR(s.orientation.norm(), 1.0, 1e-12);
        const Eigen::AngleAxisd rel(R0.transpose() * s.orientation.toRotationMatrix());
        if (rel.angle() > 1e-9) {
          EXPECT_NEAR(std::abs(rel.axis().dot(n)), 1.0, 1e-9);
        }
        EXPECT_NEAR(rel.angle(), u * path.lineAngle(line), 1e-9);
      }
    }
    // The ends are the given poses.
    EXPECT_LT((path.evaluate(0).position - path.poses().front().translation()).norm(), 1e-12);
    EXPECT_LT((path.evaluate(path.duration()).position - path.poses().back().translation()).norm(), 1e-12);
    EXPECT_LT(
        path.evaluate(path.duration()).orientation.angularDistance(Eigen::Quaterniond(path.poses().back().linear())),
        1e-9);
  }
}

TEST(CartesianPath, BlendIsContinuousInPositionAndVelocityWithConstantAcceleration) {
  std::mt19937 rng(32);
  for (int trial = 0; trial < 10; ++trial) {
    const double tau = 0.4;
    const auto path = randomPath(rng, 3, tau);
    for (int i = 1; i < path.lineCount(); ++i) {
      const double ti = path.knotTimes()[i];
      for (double edge : {ti - tau, ti + tau}) {
        const double e = 1e-9;
        const auto a = path.evaluate(edge - e), b = path.evaluate(edge + e);
        EXPECT_LT((a.position - b.position).norm(), 1e-8);
        EXPECT_LT((a.linear_velocity - b.linear_velocity).norm(), 1e-7);
        EXPECT_LT((a.angular_velocity - b.angular_velocity).norm(), 1e-7);
        EXPECT_LT(a.orientation.angularDistance(b.orientation), 1e-8);
      }
      // Eqs. 3.65–3.68 at the blend's edges.
      const Eigen::Vector3d pi = path.poses()[i].translation();
      const Eigen::Vector3d dp1 = pi - path.poses()[i - 1].translation();
      const Eigen::Vector3d dp2 = path.poses()[i + 1].translation() - pi;
      const double T1 = path.durations()[i - 1], T2 = path.durations()[i];
      EXPECT_LT((path.evaluate(ti - tau).position - (pi - tau * dp1 / T1)).norm(), 1e-12);
      EXPECT_LT((path.evaluate(ti + tau).position - (pi + tau * dp2 / T2)).norm(), 1e-12);
      // Constant acceleration inside the blend.
      const Eigen::Vector3d acc = path.evaluate(ti).linear_acceleration;
      EXPECT_LT((path.evaluate(ti - 0.5 * tau).linear_acceleration - acc).norm(), 1e-12);
      EXPECT_LT((acc - (dp2 / T2 - dp1 / T1) / (2 * tau)).norm(), 1e-12);
    }
  }
}

TEST(CartesianPath, VelocitiesAndAccelerationsMatchFiniteDifferences) {
  std::mt19937 rng(33);
  const auto path = randomPath(rng, 3, 0.35);
  const double h = 1e-5;
  for (double t = 0.05; t < path.duration() - 0.05; t += 0.0731) {
    const auto s = path.evaluate(t);
    const Eigen::Vector3d fd_v = (path.evaluate(t + h).position - path.evaluate(t - h).position) / (2 * h);
    EXPECT_LT((fd_v - s.linear_velocity).norm(), 1e-6) << t;
    EXPECT_LT((fdAngularVelocity(path, t, h) - s.angular_velocity).norm(), 1e-5) << t;
    const bool near_edge = [&] {
      for (int i = 1; i < path.lineCount(); ++i)
        if (std::abs(std::abs(t - path.knotTimes()[i]) - path.blendHalfWidth()) < 2 * h) return true;
      return false;
    }();
    if (near_edge) continue;  // the acceleration jumps at the blend's edges
    const Eigen::Vector3d fd_a =
        (path.evaluate(t + h).linear_velocity - path.evaluate(t - h).linear_velocity) / (2 * h);
    EXPECT_LT((fd_a - s.linear_acceleration).norm(), 1e-5) << t;
    const Eigen::Vector3d fd_w =
        (path.evaluate(t + h).angular_velocity - path.evaluate(t - h).angular_velocity) / (2 * h);
    EXPECT_LT((fd_w - s.angular_acceleration).norm(), 1e-5) << t;
  }
}

TEST(CartesianPath, RejectsBadInput) {
  std::mt19937 rng(34);
  const auto F0 = randomPose(rng), F1 = randomPose(rng), F2 = randomPose(rng);
  EXPECT_THROW(tr::CartesianPath({F0}, {}), multiarm::Error);
  EXPECT_THROW(tr::CartesianPath({F0, F1}, {1.0, 2.0}), multiarm::Error);
  EXPECT_THROW(tr::CartesianPath({F0, F1}, {0.0}), multiarm::Error);
  EXPECT_THROW(tr::CartesianPath({F0, F1}, {NAN}), multiarm::Error);
  EXPECT_THROW(tr::CartesianPath({F0, F1, F2}, {1.0, 1.0}, 1.5), multiarm::Error);  // τ > T
  EXPECT_THROW(tr::CartesianPath({F0, F1, F2}, {1.0, 1.0}, -0.1), multiarm::Error);
  Eigen::Isometry3d bad = F1;
  bad.linear() *= 1.1;
  EXPECT_THROW(tr::CartesianPath({F0, bad}, {1.0}), multiarm::Error);
}
