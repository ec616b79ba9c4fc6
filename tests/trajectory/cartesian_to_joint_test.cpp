#include "multiarm/trajectory/cartesian_to_joint.hpp"

#include <gtest/gtest.h>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/trajectory/profiles.hpp"
#include "support/test_support.hpp"

namespace tr = multiarm::trajectory;
namespace kin = multiarm::kinematics;
using multiarm::test::sourcePath;

namespace {

kin::Chain gantry() { return kin::Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf")); }

}  // namespace

TEST(CartesianToJoint, FollowsBlendedStraightLinesInPositionAndOrientation) {
  const kin::Chain chain = gantry();
  Eigen::VectorXd q0(6);
  q0 << 2.0, 2.0, 0.4, 0.1, -0.1, 0.2;
  const Eigen::Isometry3d F0 = kin::forwardKinematics(chain, q0).tip_pose;
  Eigen::Isometry3d F1 = F0, F2 = F0;
  F1.translation() += Eigen::Vector3d(0.8, 0.5, -0.2);
  F1.linear() = F0.linear() * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  F2.translation() += Eigen::Vector3d(1.5, -0.3, -0.1);
  F2.linear() = F1.linear() * Eigen::AngleAxisd(-0.2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const tr::CartesianPath path({F0, F1, F2}, {4.0, 4.0}, 0.5);
  tr::CartesianToJointRequest req;
  req.q0 = q0;
  req.dt = 0.001;
  const auto r = tr::cartesianToJoint(chain, path, req);
  ASSERT_EQ(r.times.size(), r.joints.positions.size());
  EXPECT_DOUBLE_EQ(r.times.back(), path.duration());
  EXPECT_TRUE(r.joints.reachable);
  // Forward-Euler drift (eq. 5.4) is first order in dt.
  EXPECT_LT(r.max_position_error, 5e-3);
  const Eigen::Isometry3d end = kin::forwardKinematics(chain, r.joints.positions.back()).tip_pose;
  EXPECT_LT((end.translation() - F2.translation()).norm(), 5e-3);
  EXPECT_LT(Eigen::Quaterniond(end.linear()).angularDistance(Eigen::Quaterniond(F2.linear())), 5e-3);
}

TEST(CartesianToJoint, TipProfileMovesTheGantryAxes) {
  // Thesis section 5.3.1 on the gantry: a 4-3-4 profile on the tip's x, y, z.
  const kin::Chain chain = gantry();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  q0.head(3) << 1.0, 1.0, 0.2;
  const Eigen::Vector3d p0 = kin::forwardKinematics(chain, q0).tip_pose.translation();
  tr::ProfileRequest pr;
  pr.type = tr::ProfileType::FourThreeFour;
  pr.knots.resize(3, 4);
  pr.knots.row(0) << 0, 0.1, 0.9, 1.0;
  pr.knots.row(1) << 0, 0.04, 0.36, 0.4;
  pr.knots.row(2) << 0, -0.06, -0.54, -0.6;
  for (int a = 0; a < 3; ++a) pr.knots.row(a).array() += p0[a];
  pr.durations = Eigen::Vector3d(1, 3, 1);
  const auto tip = tr::solveProfile(pr);
  tr::CartesianToJointRequest req;
  req.q0 = q0;
  req.dt = 0.002;
  const auto r = tr::cartesianToJoint(chain, tip, req);
  EXPECT_LT(r.max_position_error, 1e-3);
  const Eigen::VectorXd& qf = r.joints.positions.back();
  // The gantry's x and y axes follow the tip directly; the mast axis points down (−z).
  EXPECT_NEAR(qf[0] - q0[0], 1.0, 1e-3);
  EXPECT_NEAR(qf[1] - q0[1], 0.4, 1e-3);
  EXPECT_NEAR(qf[2] - q0[2], 0.6, 1e-3);
  EXPECT_LT(qf.tail(3).cwiseAbs().maxCoeff(), 1e-9);  // no wrist motion for a pure translation
}

TEST(CartesianToJoint, RejectsAStartOffThePathAndBadSizes) {
  const kin::Chain chain = gantry();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  Eigen::Isometry3d F0 = kin::forwardKinematics(chain, q0).tip_pose, F1 = F0;
  F1.translation().x() += 1.0;
  F0.translation().x() += 0.1;  // the path starts 0.1 m away from FK(q0)
  tr::CartesianToJointRequest req;
  req.q0 = q0;
  EXPECT_THROW(tr::cartesianToJoint(chain, tr::CartesianPath({F0, F1}, {1.0}), req), multiarm::Error);
  req.q0 = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(tr::cartesianToJoint(chain, tr::CartesianPath({F0, F1}, {1.0}), req), multiarm::Error);
  req.q0 = q0;
  req.dt = 0.0;
  EXPECT_THROW(tr::cartesianToJoint(chain, tr::CartesianPath({F0, F1}, {1.0}), req), multiarm::Error);
  const tr::JointTrajectory two(
      {tr::PiecewisePolynomial::constant(0, 0, 1), tr::PiecewisePolynomial::constant(0, 0, 1)});
  req.dt = 0.01;
  EXPECT_THROW(tr::cartesianToJoint(chain, two, req), multiarm::Error);
}
