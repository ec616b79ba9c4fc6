// Hostile URDFs (issue #19, defects 1, 18 and 21): each is rejected with one message naming
// the file and the joint, never a stack overflow, a leak or a silently wrong chain.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/chain.hpp"
#include "support/test_support.hpp"

namespace multiarm::kinematics {
namespace {

using multiarm::test::runCli;

/// The message of the Error f throws, "no error" when it returns.
template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string prismatic(const std::string& name, const std::string& parent, const std::string& child,
                      const std::string& limit = R"(<limit lower="0" upper="1" velocity="1" effort="1"/>)") {
  return "<joint name='" + name + "' type='prismatic'><parent link='" + parent + "'/><child link='" + child +
         "'/><axis xyz='1 0 0'/>" + limit + "</joint>";
}

std::string fixed(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name='" + name + "' type='fixed'><parent link='" + parent + "'/><child link='" + child + "'/></joint>";
}

std::string robot(const std::string& body) {
  return "<robot name='r'><link name='base'/><link name='bridge'/><link name='carriage'/><link name='tool'/>" + body +
         "</robot>";
}

// The campaign's cycle: a fixed joint from the tool back to the bridge. urdfdom accepts it (the
// bridge's second parent silently wins) and collecting the leaves used to recurse for ever.
TEST(ChainBadUrdf, KinematicCycleIsRejectedNamingBothJoints) {
  const std::string xml = robot(prismatic("x_axis", "base", "bridge") + prismatic("y_axis", "bridge", "carriage") +
                                fixed("tool_mount", "carriage", "tool") + fixed("loop", "tool", "bridge"));
  for (const std::string tip : {"", "tool"}) {  // with --tip it used to be accepted silently
    const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "cycle.urdf", "", tip); });
    EXPECT_NE(m.find("cycle.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("link 'bridge' is the child of two joints, 'loop' and 'x_axis'"), std::string::npos) << m;
  }
}

// A loop detached from the root: every link has one parent, so only the walk up finds it,
// whichever link is named as the root.
TEST(ChainBadUrdf, DetachedCycleIsRejectedNamingAJointOfIt) {
  const std::string xml = robot(prismatic("x_axis", "base", "bridge") + prismatic("a", "carriage", "tool") +
                                prismatic("b", "tool", "carriage"));
  for (const std::string root : {"", "carriage"}) {
    const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "loop.urdf", root, ""); });
    EXPECT_NE(m.find("loop.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("closes a kinematic cycle"), std::string::npos) << m;
    EXPECT_TRUE(m.find("joint 'a'") != std::string::npos || m.find("joint 'b'") != std::string::npos) << m;
  }
}

// A joint whose parent is its own child (urdfdom accepts it and the model used to leak: the link
// holds itself among its child links; the ASan build's LeakSanitizer checks that it no longer does).
TEST(ChainBadUrdf, JointWhoseParentIsItsOwnChildIsRejected) {
  const std::string xml = robot(prismatic("x_axis", "base", "bridge") + prismatic("y_axis", "bridge", "carriage") +
                                fixed("tool_mount", "carriage", "tool") + fixed("selfish", "tool", "tool"));
  for (const std::string tip : {"", "tool"}) {
    const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "self.urdf", "", tip); });
    EXPECT_NE(m.find("self.urdf"), std::string::npos) << m;
    EXPECT_NE(m.find("joint 'selfish': link 'tool' is both its parent and its child"), std::string::npos) << m;
  }
}

// The CLI turns the cycle into exit 2 and one line naming the joints (was: a stack overflow).
TEST(ChainBadUrdf, KinematicsCommandExitsTwoOnACycle) {
  const std::string path = ::testing::TempDir() + "multiarm_cycle_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(path) << robot(prismatic("x_axis", "base", "bridge") + prismatic("y_axis", "bridge", "carriage") +
                               fixed("tool_mount", "carriage", "tool") + fixed("loop", "tool", "bridge"));
  const auto r = runCli("kinematics --urdf " + path + " --q 0,0");
  std::remove(path.c_str());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("'loop' and 'x_axis'"), std::string::npos) << r.err;
  EXPECT_EQ(multiarm::test::lineCount(r.err), 1) << r.err;
}

TEST(ChainBadUrdf, MimicJointOnTheChainIsRejected) {
  const std::string xml =
      robot(prismatic("x_axis", "base", "bridge") +
            "<joint name='follower' type='prismatic'><parent link='bridge'/><child link='carriage'/>"
            "<axis xyz='0 1 0'/><limit lower='0' upper='1' velocity='1' effort='1'/>"
            "<mimic joint='x_axis' multiplier='2' offset='0'/></joint>" +
            fixed("tool_mount", "carriage", "tool"));
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "mimic.urdf"); });
  EXPECT_NE(m.find("mimic.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("joint 'follower' mimics joint 'x_axis'"), std::string::npos) << m;
  // Off the chain, a mimic joint does not matter.
  EXPECT_EQ(Chain::fromUrdfString(xml, "mimic.urdf", "", "bridge").dof(), 1);
}

TEST(ChainBadUrdf, NegativeVelocityLimitIsNamed) {
  const auto oneJoint = [](const std::string& limit) {
    return "<robot name='r'><link name='base'/><link name='bridge'/>" + prismatic("x_axis", "base", "bridge", limit) +
           "</robot>";
  };
  const std::string xml = oneJoint(R"(<limit lower="0" upper="1" velocity="-1" effort="1"/>)");
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "vel.urdf", "", "bridge"); });
  EXPECT_NE(m.find("vel.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("joint 'x_axis': limit velocity=-1 must be positive"), std::string::npos) << m;
  // velocity="0" still means "no URDF limit" (the scene then has to give one).
  const std::string zero = oneJoint(R"(<limit lower="0" upper="1" velocity="0" effort="1"/>)");
  EXPECT_TRUE(std::isinf(Chain::fromUrdfString(zero, "zero.urdf", "", "bridge").velocityLimits()[0]));
}

// A directory or "" where a URDF is expected (was urdfdom's "Error document empty.").
TEST(ChainBadUrdf, DirectoryOrEmptyPathIsNamed) {
  const std::string dir = multiarm::test::sourcePath("environments");
  EXPECT_NE(errorOf([&] { Chain::fromUrdfFile(dir); }).find(dir + ": is a directory, not a URDF file"),
            std::string::npos);
  // A caller that read the directory itself hands over "" with the path.
  EXPECT_NE(errorOf([&] { Chain::fromUrdfString("", dir); }).find(dir + ": is a directory, not a URDF file"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { Chain::fromUrdfFile(""); }).find("the URDF file path is empty"), std::string::npos);
  EXPECT_NE(errorOf([&] { Chain::fromUrdfString(" \n", "blank.urdf"); }).find("blank.urdf: the URDF file is empty"),
            std::string::npos);
}

TEST(ChainBadUrdf, SizeIsCapped) {
  EXPECT_NE(errorOf([&] {
              Chain::fromUrdfFile("/dev/zero");
            }).find("/dev/zero: URDF file is larger than the limit of 16 MiB"),
            std::string::npos);
  const std::string huge(kMaxUrdfBytes + 1, ' ');
  EXPECT_NE(errorOf([&] { Chain::fromUrdfString(huge, "huge.urdf"); }).find("huge.urdf: URDF is larger than the limit"),
            std::string::npos);
}

// urdfdom's TinyXML recurses once per nested element: the pre-check (tinyxml2, capped) refuses
// a deep document before urdfdom sees it.
TEST(ChainBadUrdf, DeepXmlNestingIsRefused) {
  std::string xml = "<robot name='r'>";
  for (int i = 0; i < 200000; ++i) xml += "<a>";
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "nest.urdf"); });
  EXPECT_NE(m.find("nest.urdf: malformed URDF: XML elements nested deeper than 100 levels"), std::string::npos) << m;
}

// The campaign's fuzzer found this: a self-loop joint plus a joint without a parent. urdfdom
// linked the loop, then failed on the missing parent and leaked the model; the pre-check refuses
// it first (the ASan build's LeakSanitizer checks there is no leak).
TEST(ChainBadUrdf, SelfLoopBesideAnotherErrorDoesNotLeak) {
  const std::string xml = robot(prismatic("x_axis", "base", "bridge") + prismatic("y_axis", "carriage", "carriage") +
                                "<joint name='orphan' type='fixed'><child link='tool'/></joint>");
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "leak.urdf"); });
  EXPECT_NE(m.find("leak.urdf: robot 'r': joint 'y_axis': link 'carriage' is both its parent and its child"),
            std::string::npos)
      << m;
}

// Found by the fuzzer: TinyXML (urdfdom's parser) reads "<)))box .../>" that tinyxml2 refuses, so
// the joint graph is read with TinyXML, as urdfdom reads it; a cycle there used to leak.
TEST(ChainBadUrdf, CycleInXmlOnlyTinyXmlReadsIsRejected) {
  const std::string xml =
      "<robot name='r'><link name='base'/><link name='bridge'><visual><geometry><)))box "
      "size='1 1 1'/></geometry></visual></link><link name='carriage'/><link name='tool'/>" +
      prismatic("x_axis", "base", "bridge") + prismatic("y_axis", "bridge", "carriage") +
      fixed("tool_mount", "carriage", "tool") + fixed("loop", "tool", "carriage") + "</robot>";
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "lenient.urdf"); });
  EXPECT_NE(m.find("link 'carriage' is the child of two joints, 'loop' and 'y_axis'"), std::string::npos) << m;
  // The same junk in a document too big to rule out deep nesting is refused outright.
  std::string big = xml;
  for (std::size_t i = 0; i < 6000; ++i) big.insert(big.size() - 8, "<link name='l" + std::to_string(i) + "'/>");
  EXPECT_NE(
      errorOf([&] { Chain::fromUrdfString(big, "big.urdf"); }).find("big.urdf: malformed URDF: XML error at line 1"),
      std::string::npos);
}

// The walks are iterative: a chain of 20 000 links (far deeper than any robot) builds.
TEST(ChainBadUrdf, DeepChainBuildsWithoutRecursion) {
  constexpr int kLinks = 20000;
  std::string xml = "<robot name='deep'><link name='l0'/>";
  for (int i = 1; i <= kLinks; ++i) {
    xml += "<link name='l" + std::to_string(i) + "'/>";
    const std::string parent = "l" + std::to_string(i - 1), child = "l" + std::to_string(i);
    xml +=
        i == kLinks ? prismatic("j" + std::to_string(i), parent, child) : fixed("j" + std::to_string(i), parent, child);
  }
  xml += "</robot>";
  const Chain chain = Chain::fromUrdfString(xml, "deep.urdf");
  EXPECT_EQ(chain.dof(), 1);
  EXPECT_EQ(chain.tipLink(), "l" + std::to_string(kLinks));
  EXPECT_EQ(chain.links().size(), static_cast<size_t>(kLinks) + 1);
}

// Found by the urdf fuzzer (issue #19): a '%' in an attribute reached urdfdom's log call as the
// printf format ("%n in writable segment detected", abort; a SEGV under ASan). Refused first.
TEST(ChainBadUrdf, PercentInAnAttributeIsRefusedBeforeUrdfdomFormatsIt) {
  const std::string xml = robot(R"(<link name="a"><collision><geometry><box size="0.12%n%n%s 0.1 0.1"/></geometry>
    </collision></link><link name="b"/>)" +
                                prismatic("x", "a", "b"));
  const std::string m = errorOf([&] { Chain::fromUrdfString(xml, "percent.urdf", "", ""); });
  EXPECT_NE(m.find("percent.urdf: line"), std::string::npos) << m;
  EXPECT_NE(m.find("attribute 'size' of <box> contains '%'"), std::string::npos) << m;
}

}  // namespace
}  // namespace multiarm::kinematics
