// Scene keys of issue #15: jerk_limits (beside acceleration_limits), tool_orientation_tolerance_deg
// and tool_yaw_tolerance_deg; each bad input names the file, the robot and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

const char* kScene = R"(name: keys
units: SI
robots:
  - name: transmitter
    urdf: robots/gantry.urdf
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: receiver
    urdf: robots/gantry.urdf
    base: {xyz: [9.5, 0.5, -0.5], rpy: [0, 0, 1.5707963267948966]}
    acceleration_limits: 0.5
)";

Scene withReceiverKeys(const std::string& keys) {
  std::string s = std::string(kScene) + keys;
  return Scene::fromString(s, "keys.yaml", test::sourcePath("environments"));
}

void expectError(const std::string& keys, std::initializer_list<std::string> parts) {
  try {
    withReceiverKeys(keys);
    ADD_FAILURE() << "no error for " << keys;
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const std::string& p : std::initializer_list<std::string>{"keys.yaml", "receiver"}) {
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

TEST(MotionQualityKeys, JerkLimitsDefaultToAccelerationOverQuarterSecond) {
  const Scene s = withReceiverKeys("");
  EXPECT_DOUBLE_EQ(s.robots()[0].jerk[0], 2.0);
  EXPECT_DOUBLE_EQ(s.robots()[0].jerk[3], 8.0);
  EXPECT_DOUBLE_EQ(s.robots()[1].jerk[5], 2.0);
  EXPECT_TRUE(std::isinf(s.robots()[1].tool_tilt_tolerance));
  EXPECT_TRUE(std::isinf(s.robots()[1].tool_yaw_tolerance));
}

TEST(MotionQualityKeys, JerkLimitsAndTolerancesRead) {
  const Scene s = withReceiverKeys(
      "    jerk_limits: [1, 2, 3, 4, 5, 6]\n    tool_orientation_tolerance_deg: 2\n"
      "    tool_yaw_tolerance_deg: 180\n");
  EXPECT_DOUBLE_EQ(s.robots()[1].jerk[2], 3.0);
  EXPECT_NEAR(s.robots()[1].tool_tilt_tolerance, 2.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(s.robots()[1].tool_yaw_tolerance, M_PI, 1e-15);
  EXPECT_DOUBLE_EQ(withReceiverKeys("    jerk_limits: 3\n").robots()[1].jerk[4], 3.0);
}

TEST(MotionQualityKeys, SandPoolHoldsTheAntennas) {
  const Scene s = Scene::fromFile(test::sourcePath("environments/sand_pool.yaml"));
  for (const Robot& r : s.robots()) {
    EXPECT_NEAR(r.tool_tilt_tolerance * 180.0 / M_PI, 2.0, 1e-12) << r.name;
    EXPECT_NEAR(r.tool_yaw_tolerance * 180.0 / M_PI, 5.0, 1e-12) << r.name;
  }
}

TEST(MotionQualityKeys, BadJerkLimits) {
  expectError("    jerk_limits: [1, 2, 3]\n", {"jerk_limits", "6 entries"});
  expectError("    jerk_limits: [1, 2, 3, 0, 5, 6]\n", {"jerk_limits[3]", "positive"});
  expectError("    jerk_limits: -1\n", {"jerk_limits", "positive", "-1"});
  expectError("    jerk_limits: .nan\n", {"jerk_limits", "finite"});
  expectError("    jerk_limits: [1, 2, 3, .nan, 5, 6]\n", {"jerk_limits[3]", "finite"});
}

TEST(MotionQualityKeys, BadToolTolerances) {
  expectError("    tool_orientation_tolerance_deg: -1\n", {"tool_orientation_tolerance_deg", "[0, 180]", "-1"});
  expectError("    tool_orientation_tolerance_deg: 181\n", {"tool_orientation_tolerance_deg", "181"});
  expectError("    tool_yaw_tolerance_deg: -0.5\n", {"tool_yaw_tolerance_deg", "-0.5"});
  expectError("    tool_yaw_tolerance_deg: .nan\n", {"tool_yaw_tolerance_deg", "finite"});
  expectError("    tool_yaw_tolerance_deg: level\n", {"tool_yaw_tolerance_deg", "number"});
}

}  // namespace
}  // namespace multiarm::scene
