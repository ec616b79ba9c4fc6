#include <gtest/gtest.h>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "support/test_support.hpp"

namespace multiarm::kinematics {
namespace {

using multiarm::test::matrixNear;
using multiarm::test::sourcePath;

TEST(Chain, GantryHasThreePrismaticAndOneSphericalBody) {
  const Chain chain = Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf"));
  ASSERT_EQ(chain.dof(), 6);
  ASSERT_EQ(chain.bodyCount(), 4);
  EXPECT_EQ(chain.rootLink(), "base_link");
  EXPECT_EQ(chain.tipLink(), "tool");
  EXPECT_EQ(chain.jointNames(), (std::vector<std::string>{"x_axis", "y_axis", "z_axis", "wrist_roll",
                                                          "wrist_pitch", "wrist_yaw"}));
  EXPECT_EQ(chain.joints()[0].type, JointType::Prismatic);
  EXPECT_EQ(chain.joints()[2].type, JointType::Prismatic);
  EXPECT_TRUE(matrixNear(chain.joints()[2].axis, Eigen::Vector3d(0, 0, -1), 1e-15));
  EXPECT_EQ(chain.joints()[3].type, JointType::Spherical);
  EXPECT_EQ(chain.joints()[3].first_dof, 3);
  EXPECT_TRUE(matrixNear(chain.joints()[3].spherical_axes, Eigen::Matrix3d::Identity(), 1e-15));
  // Fixed joints folded: l_{4,t} is the antenna mount plus the tool mount.
  EXPECT_TRUE(matrixNear(chain.joints()[3].link_to_next, Eigen::Vector3d(0, 0, -0.45), 1e-12));
  EXPECT_TRUE(matrixNear(chain.joints()[1].link_to_next, Eigen::Vector3d(0, 0, -0.9), 1e-12));
  EXPECT_DOUBLE_EQ(chain.upperLimits()[0], 9.0);
  EXPECT_DOUBLE_EQ(chain.velocityLimits()[2], 0.3);
}

TEST(ForwardKinematics, GantryTipAndLinks) {
  const Chain chain = Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf"));
  Eigen::VectorXd q(6);
  q << 1.0, 2.0, 0.5, 0.0, 0.0, 0.0;
  const ForwardKinematicsResult fk = forwardKinematics(chain, q);
  EXPECT_TRUE(matrixNear(fk.tip_pose.translation(), Eigen::Vector3d(1.0, 2.0, 3.0 - 0.9 - 0.5 - 0.45), 1e-12));
  const int antenna = chain.linkIndex("antenna");
  ASSERT_GE(antenna, 0);
  EXPECT_TRUE(matrixNear(fk.link_poses[antenna].translation(), Eigen::Vector3d(1.0, 2.0, 1.6 - 0.275), 1e-12));
  // A yaw of π/2 turns the antenna about the vertical through the wrist; pitch swings the tip.
  q << 0.0, 0.0, 0.0, 0.0, 0.5, 0.0;
  const ForwardKinematicsResult pitched = forwardKinematics(chain, q);
  EXPECT_TRUE(matrixNear(pitched.tip_pose.translation(),
                         Eigen::Vector3d(-0.45 * std::sin(0.5), 0.0, 2.1 - 0.45 * std::cos(0.5)), 1e-12));
  // The hot-path overload fills a preallocated result identically.
  ForwardKinematicsResult hot = makeForwardKinematicsResult(chain);
  forwardKinematics(chain, q, hot);
  EXPECT_TRUE(matrixNear(hot.tip_pose.matrix(), pitched.tip_pose.matrix(), 0.0));
}

TEST(ForwardKinematics, WrongSizeThrows) {
  const Chain chain = Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf"));
  EXPECT_THROW(forwardKinematics(chain, Eigen::VectorXd::Zero(5)), Error);
}

}  // namespace
}  // namespace multiarm::kinematics
