#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kinematics_test_util.hpp"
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
  EXPECT_EQ(chain.jointNames(),
            (std::vector<std::string>{"x_axis", "y_axis", "z_axis", "wrist_roll", "wrist_pitch", "wrist_yaw"}));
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

/// The joint frames alone (collision posing's variant), and the link and tip poses derived from
/// them, against the chain composed by hand with Eigen's own transforms (frame_i = frame_{i-1}
/// * parent_offset * motion(q_i)), on random configurations of every shipped robot; and they are
/// what the full forward kinematics stores, bit for bit.
TEST(ForwardKinematics, JointFramesAloneAgreeWithTheComposedChain) {
  std::mt19937 rng(7);
  for (const char* urdf : {"gantry.urdf", "low_gantry.urdf", "portal.urdf", "thesis_robot1.urdf", "thesis_robot2.urdf",
                           "gantry_row_4.urdf"}) {
    SCOPED_TRACE(urdf);
    const Chain chain = Chain::fromUrdfFile(sourcePath(std::string("environments/robots/") + urdf));
    std::vector<Eigen::Isometry3d> frames(static_cast<std::size_t>(chain.dof()), Eigen::Isometry3d::Identity());
    ForwardKinematicsResult full = makeForwardKinematicsResult(chain);
    for (int k = 0; k < 50; ++k) {
      const Eigen::VectorXd q = test::randomConfiguration(chain, rng);
      forwardKinematicsJointFrames(chain, q, frames);
      Eigen::Isometry3d expected = Eigen::Isometry3d::Identity();
      for (int i = 0; i < chain.dof(); ++i) {
        const DofJoint& d = chain.dofJoints()[static_cast<std::size_t>(i)];
        expected = expected * d.parent_offset;
        if (d.prismatic) {
          expected = expected * Eigen::Translation3d(d.local_axis * q[i]);
        } else {
          expected = expected * Eigen::AngleAxisd(q[i], d.local_axis);
        }
        EXPECT_TRUE(matrixNear(frames[static_cast<std::size_t>(i)].matrix(), expected.matrix(), 1e-12))
            << "joint " << i;
      }
      forwardKinematics(chain, q, full);
      for (int i = 0; i < chain.dof(); ++i) {
        EXPECT_TRUE(matrixNear(full.dof_frames[static_cast<std::size_t>(i)].matrix(),
                               frames[static_cast<std::size_t>(i)].matrix(), 0.0));
      }
      for (int l = 0; l < static_cast<int>(chain.links().size()); ++l) {
        const ChainLink& link = chain.links()[static_cast<std::size_t>(l)];
        const Eigen::Isometry3d by_hand =
            link.dof < 0 ? link.dof_offset : frames[static_cast<std::size_t>(link.dof)] * link.dof_offset;
        const Eigen::Isometry3d derived = linkPoseFromJointFrames(chain, frames, l);
        EXPECT_TRUE(matrixNear(derived.matrix(), by_hand.matrix(), 1e-12)) << "link " << link.name;
        EXPECT_TRUE(matrixNear(full.link_poses[static_cast<std::size_t>(l)].matrix(), derived.matrix(), 0.0));
      }
      const Eigen::Isometry3d tip = tipPoseFromJointFrames(chain, frames);
      EXPECT_TRUE(matrixNear(tip.matrix(), (frames.back() * chain.tipOffset()).matrix(), 1e-12));
      EXPECT_TRUE(matrixNear(full.tip_pose.matrix(), tip.matrix(), 0.0));
    }
  }
}

TEST(ForwardKinematics, WrongSizeThrows) {
  const Chain chain = Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf"));
  EXPECT_THROW(forwardKinematics(chain, Eigen::VectorXd::Zero(5)), Error);
}

// Three revolutes whose origins do not coincide stay three revolute bodies; a fixed joint in
// the middle of the chain is folded into the next joint's offset; joints come in kinematic
// order even when their names sort differently.
TEST(Chain, RevolutesWithDistinctOriginsAreNotSpherical) {
  const std::string xml = R"(<robot name="arm">
    <link name="base"/><link name="a"/><link name="b"/><link name="bb"/><link name="c"/><link name="tip"/>
    <joint name="z_first" type="revolute"><parent link="base"/><child link="a"/>
      <origin xyz="0 0 1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="m_second" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
    <joint name="fixed_mid" type="fixed"><parent link="b"/><child link="bb"/><origin xyz="0.25 0 0"/></joint>
    <joint name="a_third" type="continuous"><parent link="bb"/><child link="c"/>
      <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/></joint>
    <joint name="tool" type="fixed"><parent link="c"/><child link="tip"/><origin xyz="0.1 0 0"/></joint>
  </robot>)";
  const Chain chain = Chain::fromUrdfString(xml, "arm.urdf");
  ASSERT_EQ(chain.dof(), 3);
  ASSERT_EQ(chain.bodyCount(), 3);
  EXPECT_EQ(chain.jointNames(), (std::vector<std::string>{"z_first", "m_second", "a_third"}));
  for (const auto& b : chain.joints()) EXPECT_EQ(b.type, JointType::Revolute);
  EXPECT_TRUE(matrixNear(chain.joints()[1].link_to_next, Eigen::Vector3d(0.5, 0, 0), 1e-15));
  EXPECT_TRUE(matrixNear(chain.joints()[2].link_to_next, Eigen::Vector3d(0.1, 0, 0), 1e-15));
  EXPECT_TRUE(std::isinf(chain.upperLimits()[2]));  // continuous
  EXPECT_EQ(chain.links().size(), 6u);
  EXPECT_EQ(chain.links()[chain.linkIndex("bb")].body, 1);
}

TEST(Chain, RootAndTipCanBeChosen) {
  const Chain chain = Chain::fromUrdfFile(sourcePath("environments/robots/gantry.urdf"), "carriage", "wrist");
  EXPECT_EQ(chain.dof(), 4);
  EXPECT_EQ(chain.bodyCount(), 2);
  EXPECT_TRUE(matrixNear(chain.tipOffset().matrix(), Eigen::Matrix4d::Identity(), 0.0));
}

TEST(Chain, BadInputThrowsNamingTheProblem) {
  const std::string gantry = sourcePath("environments/robots/gantry.urdf");
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { Chain::fromUrdfFile(gantry, "", "nope"); }).find("tip link 'nope'"), std::string::npos);
  EXPECT_NE(message([&] { Chain::fromUrdfFile(gantry, "nope", ""); }).find("root link 'nope'"), std::string::npos);
  EXPECT_NE(message([&] { Chain::fromUrdfFile(gantry, "mast", "carriage"); }).find("not below"), std::string::npos);
  EXPECT_NE(message([&] { Chain::fromUrdfFile("/nonexistent/robot.urdf"); }).find("/nonexistent/robot.urdf"),
            std::string::npos);
  EXPECT_NE(message([&] {
              Chain::fromUrdfString("<robot name='x'><link name='a'/>", "bad.urdf");
            }).find("bad.urdf: malformed URDF"),
            std::string::npos);
  EXPECT_NE(message([&] {
              Chain::fromUrdfString("<robot name='x'><link name='a'/></robot>", "one.urdf");
            }).find("no movable joint"),
            std::string::npos);
  const std::string forked = R"(<robot name="fork"><link name="r"/><link name="a"/><link name="b"/>
    <joint name="ja" type="prismatic"><parent link="r"/><child link="a"/><axis xyz="1 0 0"/>
      <limit lower="0" upper="1" velocity="1" effort="1"/></joint>
    <joint name="jb" type="fixed"><parent link="r"/><child link="b"/></joint></robot>)";
  EXPECT_NE(message([&] { Chain::fromUrdfString(forked, "fork.urdf"); }).find("several leaves"), std::string::npos);
  EXPECT_EQ(Chain::fromUrdfString(forked, "fork.urdf", "", "a").dof(), 1);
}

}  // namespace
}  // namespace multiarm::kinematics
