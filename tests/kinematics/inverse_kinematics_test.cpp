#include <gtest/gtest.h>

#include <random>

#include "kinematics_test_util.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/inverse_kinematics.hpp"
#include "multiarm/kinematics/jacobian.hpp"
#include "support/test_support.hpp"

namespace multiarm::kinematics {
namespace {

using multiarm::test::matrixNear;
using multiarm::test::sourcePath;

Chain gantry() { return Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf")); }

// θ̇ = J⁻¹ (J θ̇) at random configurations of the three robots, away from the wrist
// singularity (pitch = ±π/2; the margin keeps pitch inside about ±1.3 rad).
TEST(ResolvedRate, RoundTripAtRandomRegularConfigurations) {
  for (const char* file : {"environments/robots/gantry.urdf", "environments/robots/thesis_robot1.urdf",
                           "environments/robots/thesis_robot2.urdf"}) {
    const Chain chain = Chain::fromUrdfFile(sourcePath(file));
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(chain, rng, 0.1);
      Eigen::VectorXd qd(6);
      for (int i = 0; i < 6; ++i) qd[i] = normal(rng);
      const SpatialVector twist = jacobian(chain, q) * qd;
      const ResolvedRateResult r = resolvedRate(chain, q, twist);
      ASSERT_FALSE(r.damped) << file << " trial " << trial << " sigma_min " << r.min_singular_value;
      EXPECT_TRUE(r.reachable);
      EXPECT_LT(r.residual, 1e-9);
      ASSERT_TRUE(matrixNear(r.joint_velocity, qd, 1e-8)) << file << " trial " << trial;
    }
  }
}

// At wrist pitch π/2 the roll and yaw axes are parallel: J is singular. The damped solver
// stays bounded by |V| / (2λ) and says the twist along the lost direction is unreachable.
TEST(ResolvedRate, DampedNearSingularityStaysBounded) {
  const Chain chain = gantry();
  Eigen::VectorXd q(6);
  q << 1.0, 1.0, 0.5, 0.3, 1.5707, 0.2;  // pitch at the URDF limit, 1e-4 rad from π/2
  SpatialVector twist;
  twist << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  const ForwardKinematicsResult fk = forwardKinematics(chain, q);
  const Eigen::Vector3d roll_axis = fk.dof_frames[3].linear() * chain.dofJoints()[3].local_axis;
  const Eigen::Vector3d pitch_axis = fk.dof_frames[4].linear() * chain.dofJoints()[4].local_axis;
  const Eigen::Vector3d lost = roll_axis.cross(pitch_axis).normalized();  // no wrist axis spans it
  twist.head<3>() = lost;
  ResolvedRateRequest request;
  request.damping = 0.05;
  const ResolvedRateResult r = resolvedRate(chain, q, twist, request);
  EXPECT_TRUE(r.damped);
  EXPECT_LT(r.min_singular_value, request.singular_threshold);
  EXPECT_LE(r.joint_velocity.norm(), twist.norm() / (2.0 * request.damping) + 1e-12);
  EXPECT_FALSE(r.reachable);
  // An undamped inverse would need a huge rate: the damped one is orders smaller.
  const Eigen::VectorXd exact = jacobian(chain, q).colPivHouseholderQr().solve(twist);
  EXPECT_GT(exact.norm(), 100.0 * r.joint_velocity.norm());
}

TEST(ResolvedRate, ExactlySingularDoesNotThrowAndBadInputDoes) {
  const Chain chain = gantry();
  Eigen::VectorXd q(6);
  q << 1.0, 1.0, 0.5, 0.0, M_PI / 2, 0.0;
  SpatialVector twist = SpatialVector::Zero();
  twist[3] = 0.1;  // a pure linear twist stays reachable with the prismatic axes
  const ResolvedRateResult r = resolvedRate(chain, q, twist);
  EXPECT_TRUE(r.damped);
  EXPECT_TRUE(r.joint_velocity.allFinite());
  EXPECT_LT(r.min_singular_value, 1e-12);
  EXPECT_NEAR(r.joint_velocity[0], 0.1, 1e-3);
  EXPECT_THROW(resolvedRate(chain, Eigen::VectorXd::Zero(5), twist), Error);
  twist[0] = std::nan("");
  EXPECT_THROW(resolvedRate(chain, q, twist), Error);
}

// A straight tip line at constant speed with the wrist still: Euler integration (eq. 5.4) is
// exact for the prismatic axes, so the tip ends where the line ends.
TEST(TipPath, StraightLineEndsAtTheLineEnd) {
  const Chain chain = gantry();
  TipPathRequest request;
  request.q0 = Eigen::VectorXd::Zero(6);
  request.q0 << 1.0, 1.0, 0.2, 0.0, 0.0, 0.0;
  request.dt = 0.01;
  SpatialVector twist = SpatialVector::Zero();
  twist.tail<3>() << 0.2, 0.1, -0.05;
  request.tip_twists.assign(100, twist);
  request.acceleration_limits = Eigen::VectorXd::Constant(6, 1.0);
  const TipPathResult r = followTipPath(chain, request);
  ASSERT_EQ(r.positions.size(), 101u);
  ASSERT_EQ(r.velocities.size(), 100u);
  ASSERT_EQ(r.accelerations.size(), 99u);
  EXPECT_TRUE(r.reachable);
  EXPECT_FALSE(r.damped);
  EXPECT_TRUE(r.within_acceleration_limits);
  EXPECT_TRUE(r.within_joint_limits);
  EXPECT_TRUE(r.within_velocity_limits);
  const Eigen::Vector3d start = forwardKinematics(chain, request.q0).tip_pose.translation();
  const Eigen::Vector3d end = forwardKinematics(chain, r.positions.back()).tip_pose.translation();
  EXPECT_TRUE(matrixNear(end - start, Eigen::Vector3d(0.2, 0.1, -0.05), 1e-12));
  EXPECT_TRUE(matrixNear(r.accelerations[50], Eigen::VectorXd::Zero(6), 1e-9));
}

// A step in the commanded speed gives θ̈ = Δθ̇ / dt at the step (eq. 5.5), flagged when above the limit.
TEST(TipPath, AccelerationLimitViolationIsReportedAtTheStep) {
  const Chain chain = gantry();
  TipPathRequest request;
  request.q0 = Eigen::VectorXd::Zero(6);
  request.q0 << 1.0, 1.0, 0.2, 0.0, 0.0, 0.0;
  request.dt = 0.01;
  SpatialVector slow = SpatialVector::Zero(), fast = SpatialVector::Zero();
  slow[3] = 0.1;
  fast[3] = 0.2;
  request.tip_twists.assign(10, slow);
  request.tip_twists.insert(request.tip_twists.end(), 10, fast);
  request.acceleration_limits = Eigen::VectorXd::Constant(6, 5.0);  // the step needs 0.1 / 0.01 = 10 m/s²
  const TipPathResult r = followTipPath(chain, request);
  EXPECT_FALSE(r.within_acceleration_limits);
  EXPECT_EQ(r.first_acceleration_violation, 9);
  EXPECT_NEAR(r.accelerations[9][0], 10.0, 1e-9);
  request.acceleration_limits = Eigen::VectorXd::Constant(6, 20.0);
  EXPECT_TRUE(followTipPath(chain, request).within_acceleration_limits);
}

TEST(TipPath, BadRequestsThrow) {
  const Chain chain = gantry();
  TipPathRequest request;
  request.q0 = Eigen::VectorXd::Zero(6);
  request.tip_twists.assign(3, SpatialVector::Zero());
  request.dt = 0.0;
  EXPECT_THROW(followTipPath(chain, request), Error);
  request.dt = 0.01;
  request.acceleration_limits = Eigen::VectorXd::Constant(5, 1.0);
  EXPECT_THROW(followTipPath(chain, request), Error);
  request.acceleration_limits.reset();
  request.q0 = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(followTipPath(chain, request), Error);
  request.q0 = Eigen::VectorXd::Zero(6);
  request.tip_twists.clear();
  EXPECT_THROW(followTipPath(chain, request), Error);
}

}  // namespace
}  // namespace multiarm::kinematics
