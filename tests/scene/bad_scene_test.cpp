// Every bad scene input fails with a multiarm::Error naming the file, the key path and the value.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

const char* kBase = R"(name: small
units: SI
safety_distance: 0.1
robots:
  - name: transmitter
    urdf: robots/gantry.urdf
    base: {xyz: [0.5, 0.5, 0.0], rpy: [0, 0, 0]}
    acceleration_limits: 0.5
  - name: receiver
    urdf: robots/gantry.urdf
    base: {xyz: [9.5, 0.5, -0.5], rpy: [0, 0, 1.5707963267948966]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
obstacles:
  - name: sand
    type: box
    size: [10.0, 6.0, 0.5]
    pose: {xyz: [5.0, 3.0, 0.25]}
  - name: post
    type: cylinder
    radius: 0.1
    length: 1.0
problems:
  - name: first
    start: {transmitter: [1, 1, 0, 0, 0, 0], receiver: [1, 1, 0, 0, 0, 0]}
    goal: {transmitter: [2, 2, 0, 0, 0, 0], receiver: [2, 2, 0, 0, 0, 0]}
  - name: second
    start: {transmitter: [1, 1, 0, 0, 0, 0], receiver: [1, 1, 0, 0, 0, 0]}
    goal: {transmitter: [2, 2, 0, 0, 0, 0], receiver: [2, 2, 0, 0, 0, 0]}
  - name: third
    start: {transmitter: [1, 1, 0, 0, 0, 0], receiver: [1, 1, 0, 0, 0, 0]}
    goal: {transmitter: [3, 3, 0.5, 0, 0, 0], receiver: [3, 3, 0.5, 0, 0.5, 0]}
)";

/// kBase with the first occurrence of `from` replaced by `to` (which must exist).
std::string variant(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

Scene load(const std::string& yaml) { return Scene::fromString(yaml, "bad.yaml", test::sourcePath("environments")); }

/// Loading must throw and the message must contain every one of `parts`.
void expectError(const std::string& yaml, std::initializer_list<std::string> parts) {
  try {
    load(yaml);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(BadScene, BaseIsGood) {
  const Scene s = load(kBase);
  EXPECT_EQ(s.problems().size(), 3u);
  EXPECT_EQ(s.obstacles()[1].shape.kind, ShapeKind::Cylinder);
}

TEST(BadScene, UnknownTopLevelKey) { expectError(std::string(kBase) + "colour: red\n", {"colour", "unknown key"}); }

TEST(BadScene, UnknownRobotKey) {
  expectError(variant("    acceleration_limits: 0.5\n", "    acceleration_limits: 0.5\n    colour: red\n"),
              {"robots[0].colour", "unknown key", "'colour'"});
}

TEST(BadScene, UnknownRobotInProblem) {
  expectError(variant("goal: {transmitter: [2, 2", "goal: {sender: [2, 2, 0, 0, 0, 0], transmitter: [2, 2"),
              {"problems[0].goal.sender", "'sender'"});
}

TEST(BadScene, MissingUrdfFile) {
  expectError(variant("urdf: robots/gantry.urdf", "urdf: robots/nope.urdf"), {"robots[0].urdf", "nope.urdf"});
}

TEST(BadScene, MissingSceneFile) {
  try {
    Scene::fromFile("/nonexistent/dir/scene.yaml");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.yaml"), std::string::npos) << e.what();
  }
}

TEST(BadScene, WrongVectorLength) {
  expectError(variant("goal: {transmitter: [3, 3, 0.5, 0, 0, 0], receiver: [3, 3, 0.5, 0, 0.5, 0]}",
                      "goal: {transmitter: [3, 3, 0.5, 0, 0, 0], receiver: [3, 3, 0.5, 0, 0.5]}"),
              {"problems[2].goal.receiver", "6 entries, has 5"});
}

TEST(BadScene, WrongBaseVectorLength) {
  expectError(variant("xyz: [0.5, 0.5, 0.0]", "xyz: [0.5, 0.5]"), {"robots[0].base.xyz", "3 entries"});
}

TEST(BadScene, NaN) {
  expectError(variant("size: [10.0, 6.0, 0.5]", "size: [10.0, .nan, 0.5]"), {"obstacles[0].size[1]", "nan"});
}

TEST(BadScene, NotANumber) { expectError(variant("radius: 0.1", "radius: thin"), {"obstacles[1].radius", "'thin'"}); }

TEST(BadScene, NegativeSize) {
  expectError(variant("size: [10.0, 6.0, 0.5]", "size: [10.0, 6.0, -0.5]"), {"obstacles[0].size[2]", "-0.5"});
}

TEST(BadScene, NegativeRadius) { expectError(variant("radius: 0.1", "radius: -0.1"), {"obstacles[1].radius", "-0.1"}); }

TEST(BadScene, NegativeSafetyDistance) {
  expectError(variant("safety_distance: 0.1", "safety_distance: -0.1"), {"safety_distance", "-0.1"});
}

TEST(BadScene, StartOutsideJointLimits) {
  expectError(variant("start: {transmitter: [1, 1, 0, 0, 0, 0]", "start: {transmitter: [9.5, 1, 0, 0, 0, 0]"),
              {"problems[0].start.transmitter[0]", "9.5", "transmitter/x_axis"});
}

TEST(BadScene, GoalOutsideJointLimits) {
  // receiver wrist_pitch (index 4) is limited to +-1.5708 rad.
  expectError(variant("receiver: [3, 3, 0.5, 0, 0.5, 0]", "receiver: [3, 3, 0.5, 0, 2.0, 0]"),
              {"problems[2].goal.receiver[4]", "(value: 2)", "receiver/wrist_pitch"});
}

TEST(BadScene, UnitsMustBeSI) {
  expectError(variant("units: SI", "units: mm"), {"units", "'mm'"});
  expectError(variant("units: SI\n", ""), {"units", "missing"});
}

TEST(BadScene, AccelerationLimitsRequired) {
  expectError(variant("    acceleration_limits: 0.5\n", ""), {"robots[0].acceleration_limits", "missing"});
}

TEST(BadScene, NonPositiveAccelerationLimit) {
  expectError(variant("acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]",
                      "acceleration_limits: [0.5, 0.5, 0.5, 2.0, 0.0, 2.0]"),
              {"robots[1].acceleration_limits[4]", "positive", "0"});
}

TEST(BadScene, PositionLimitsMayOnlyNarrow) {
  expectError(variant("    acceleration_limits: 0.5\n",
                      "    acceleration_limits: 0.5\n    position_limits: {upper: [12, 5, 1, 1.5, 1.5, 3]}\n"),
              {"robots[0].position_limits.upper[0]", "12", "narrow"});
}

TEST(BadScene, MissingRobotInStart) {
  expectError(variant("start: {transmitter: [1, 1, 0, 0, 0, 0], receiver: [1, 1, 0, 0, 0, 0]}",
                      "start: {transmitter: [1, 1, 0, 0, 0, 0]}"),
              {"problems[0].start.receiver", "missing"});
}

TEST(BadScene, LiftOffWithoutSetDown) {
  expectError(variant("  - name: second\n", "  - name: second\n    lift_off: {transmitter: [1, 1, 0.2, 0, 0, 0]}\n"),
              {"problems[1].set_down.transmitter", "missing"});
}

TEST(BadScene, DurationsNeedKnotsAndArePositive) {
  expectError(variant("  - name: second\n", "  - name: second\n    durations: {transmitter: [1, 2, 3]}\n"),
              {"problems[1].durations.transmitter", "lift_off"});
  expectError(variant("  - name: second\n",
                      "  - name: second\n    lift_off: {transmitter: [1, 1, 0.2, 0, 0, 0]}\n"
                      "    set_down: {transmitter: [2, 2, 0.2, 0, 0, 0]}\n"
                      "    durations: {transmitter: [1, -2, 3]}\n"),
              {"problems[1].durations.transmitter[1]", "-2"});
}

TEST(BadScene, UnknownObstacleType) {
  expectError(variant("type: cylinder", "type: cone"), {"obstacles[1].type", "'cone'"});
}

TEST(BadScene, DuplicateNames) {
  expectError(variant("name: receiver", "name: transmitter"), {"robots[1].name", "duplicate", "'transmitter'"});
  expectError(variant("name: post", "name: sand"), {"obstacles[1].name", "duplicate"});
  expectError(variant("name: second", "name: first"), {"problems[1].name", "duplicate"});
}

TEST(BadScene, AllowedPairNamesAreChecked) {
  expectError(std::string(kBase) + "allowed_collisions:\n  - [transmitter/antenna, receiver/ear]\n",
              {"allowed_collisions[0][1]", "receiver/ear"});
  expectError(std::string(kBase) + "allowed_collisions:\n  - [transmitter/antenna, rock]\n",
              {"allowed_collisions[0][1]", "'rock'"});
}

TEST(BadScene, MalformedYaml) { expectError("robots: [\n", {"malformed YAML"}); }

TEST(BadScene, UrdfWithoutNeededLimitsOrGeometry) {
  // A URDF link with a mesh collision is rejected, naming the URDF and link.
  const std::string dir = ::testing::TempDir();
  const std::string urdf = dir + "/mesh_arm.urdf";
  {
    std::ofstream out(urdf);
    out << R"(<robot name="m"><link name="base"/>
<joint name="j" type="prismatic"><parent link="base"/><child link="a"/><axis xyz="1 0 0"/>
<limit lower="0" upper="1" velocity="1" effort="1"/></joint>
<link name="a"><collision><geometry><mesh filename="a.stl"/></geometry></collision></link></robot>)";
  }
  const std::string yaml = "units: SI\nrobots:\n  - name: m\n    urdf: " + urdf + "\n    acceleration_limits: 1\n";
  try {
    Scene::fromString(yaml, "bad.yaml", dir);
    FAIL() << "no throw";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mesh_arm.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'a'"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace multiarm::scene
