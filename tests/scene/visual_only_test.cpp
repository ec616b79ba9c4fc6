// The collision model is the rig: a link drawn without collision geometry is a load error unless
// the scene declares it under the robot's `visual_only` with a reason; each bad entry is an error
// naming the robot and the link. And each URDF file is parsed once per scene load.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "multiarm/scene/coverage.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

/// A one-joint arm: `beam` drawn only, `slide` drawn and collidable, `plain` neither.
std::string writeArm() {
  // One file per test case: ctest runs the cases side by side, and a case reading the file while
  // another rewrote it saw it empty ("the URDF file is empty").
  const std::string path =
      ::testing::TempDir() + "/visual_arm_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".urdf";
  std::ofstream out(path);
  out << R"(<robot name="v"><link name="base"/>
<joint name="j" type="prismatic"><parent link="base"/><child link="slide"/><axis xyz="1 0 0"/>
<limit lower="0" upper="1" velocity="1" effort="1"/></joint>
<link name="slide"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
<joint name="f" type="fixed"><parent link="slide"/><child link="beam"/></joint>
<link name="beam"><visual><geometry><box size="1 0.1 0.1"/></geometry></visual></link>
<joint name="g" type="fixed"><parent link="beam"/><child link="plain"/></joint>
<link name="plain"/></robot>)";
  return path;
}

Scene load(const std::string& visual_only) {
  const std::string yaml =
      "units: SI\nrobots:\n  - name: arm\n    urdf: " + writeArm() + "\n    acceleration_limits: 1\n" + visual_only;
  return Scene::fromString(yaml, "vis.yaml", ::testing::TempDir());
}

void expectError(const std::string& visual_only, std::initializer_list<std::string> parts) {
  try {
    load(visual_only);
    ADD_FAILURE() << "no error for:\n" << visual_only;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("vis.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'arm'"), std::string::npos) << msg;  // the robot
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(VisualOnly, UndeclaredVisualOnlyLinkIsRefused) {
  expectError("", {"'beam'", "visual but no collision geometry", "robots[0].visual_only"});
}

TEST(VisualOnly, DeclaredLinkLoadsAndIsReported) {
  const Scene s = load("    visual_only: [{link: beam, reason: \"a drawing only\"}]\n");
  ASSERT_EQ(s.robots()[0].visual_only.size(), 1u);
  EXPECT_EQ(s.robots()[0].visual_only[0].link, "beam");
  EXPECT_EQ(s.robots()[0].visual_only[0].reason, "a drawing only");
  const std::vector<RobotCoverage> c = certificateCoverage(s);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].robot, "arm");
  ASSERT_EQ(c[0].visual_only.size(), 1u);
  EXPECT_EQ(c[0].visual_only[0].link, "beam");
}

TEST(VisualOnly, MissingReason) {
  expectError("    visual_only: [{link: beam}]\n", {"visual_only[0]", "reason", "missing"});
}

TEST(VisualOnly, EmptyReason) {
  expectError("    visual_only: [{link: beam, reason: \"  \"}]\n", {"visual_only[0].reason", "'beam'"});
}

TEST(VisualOnly, MissingLink) {
  expectError("    visual_only: [{reason: x}]\n", {"visual_only[0]", "link", "missing"});
}

TEST(VisualOnly, UnknownLink) {
  expectError("    visual_only: [{link: boom, reason: x}, {link: beam, reason: x}]\n",
              {"visual_only[0].link", "'boom'", "not a link"});
}

TEST(VisualOnly, LinkWithCollisionGeometry) {
  expectError("    visual_only: [{link: beam, reason: x}, {link: slide, reason: x}]\n",
              {"visual_only[1].link", "'slide'", "has collision geometry"});
}

TEST(VisualOnly, LinkWithoutVisualGeometry) {
  expectError("    visual_only: [{link: beam, reason: x}, {link: plain, reason: x}]\n",
              {"visual_only[1].link", "'plain'", "no visual geometry"});
}

TEST(VisualOnly, DuplicateEntry) {
  expectError("    visual_only: [{link: beam, reason: x}, {link: beam, reason: y}]\n",
              {"visual_only[1].link", "'beam'", "twice"});
}

TEST(VisualOnly, UnknownKeyAndNotAList) {
  expectError("    visual_only: [{link: beam, reason: x, colour: red}]\n", {"visual_only[0].colour", "unknown key"});
  try {
    load("    visual_only: beam\n");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("visual_only"), std::string::npos) << e.what();
  }
}

TEST(VisualOnly, NoShippedRobotHasAnUndeclaredVisualOnlyLink) {
  // Every shipped scene loads (the loader refuses undeclared ones) and every declaration has a reason.
  for (const char* f : {"sand_pool.yaml", "thesis_robots.yaml", "three_gantries.yaml", "portal_cell.yaml"}) {
    const Scene s = Scene::fromFile(test::sourcePath(std::string("environments/") + f));
    for (const Robot& r : s.robots()) {
      for (const VisualOnlyLink& v : r.visual_only)
        EXPECT_FALSE(v.reason.empty()) << f << " " << r.name << "/" << v.link;
    }
  }
}

TEST(UrdfParsing, EachUrdfFileIsParsedOncePerSceneLoad) {
  struct Case {
    const char* file;
    long distinct_urdfs;
  };
  // sand_pool: two robots on two files; three_gantries: three robots on two files;
  // portal_cell: two robots on one file; thesis_robots: two robots on two files.
  for (const Case c : {Case{"sand_pool.yaml", 2}, Case{"three_gantries.yaml", 2}, Case{"portal_cell.yaml", 1},
                       Case{"thesis_robots.yaml", 2}}) {
    const long before = kinematics::urdfParseCount();
    const Scene s = Scene::fromFile(test::sourcePath(std::string("environments/") + c.file));
    EXPECT_EQ(kinematics::urdfParseCount() - before, c.distinct_urdfs) << c.file;
    EXPECT_GE(s.robotCount(), 2);
  }
  // The counter sees every parse: a Chain read on its own counts one.
  const long before = kinematics::urdfParseCount();
  kinematics::Chain::fromUrdfFile(test::sourcePath("environments/robots/gantry.urdf"));
  EXPECT_EQ(kinematics::urdfParseCount() - before, 1);
}

}  // namespace
}  // namespace multiarm::scene
