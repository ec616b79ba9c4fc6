#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

const std::string kGantry = sourcePath("environments/robots/gantry.urdf");

TEST(KinematicsCommand, PrintsTheDocumentedFields) {
  const auto r = runCli("kinematics --urdf " + kGantry + " --q 1,2,0.5,0,0,0 --qd 0.1,0,0,0,0,0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["joint_names"].size(), 6u);
  EXPECT_EQ(j["joint_names"][3], "wrist_roll");
  ASSERT_EQ(j["tip_position"].size(), 3u);
  EXPECT_NEAR(j["tip_position"][2].get<double>(), 1.15, 1e-12);
  ASSERT_EQ(j["tip_rotation"].size(), 3u);
  EXPECT_EQ(j["tip_rotation"][0].size(), 3u);
  ASSERT_EQ(j["jacobian"].size(), 6u);
  EXPECT_EQ(j["jacobian"][0].size(), 6u);
  EXPECT_EQ(j["phi"].size(), 24u);
  EXPECT_EQ(j["phi"][0].size(), 24u);
  EXPECT_EQ(j["H"].size(), 24u);
  EXPECT_EQ(j["H"][0].size(), 6u);
  EXPECT_EQ(j["sigma"].size(), 6u);
  EXPECT_EQ(j["sigma"][0].size(), 24u);
  ASSERT_EQ(j["tip_velocity"].size(), 6u);
  EXPECT_NEAR(j["tip_velocity"][2].get<double>(), 0.5, 1e-12);  // ωz from the yaw rate
  EXPECT_NEAR(j["tip_velocity"][3].get<double>(), 0.1, 1e-12);  // vx from the bridge
  ASSERT_EQ(j["joint_velocities"].size(), 4u);
  EXPECT_EQ(j["joint_velocities"][3].size(), 6u);
}

TEST(KinematicsCommand, WithoutQdHasNoVelocities) {
  const auto r = runCli("kinematics --urdf " + kGantry + " --tip wrist --q 0,0,0,0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.contains("tip_velocity"));
  EXPECT_FALSE(j.contains("joint_velocities"));
  EXPECT_NEAR(j["tip_position"][2].get<double>(), 2.1, 1e-12);
}

struct BadCase {
  const char* args;
  const char* expected;  // a piece of the one-line message
};

class KinematicsCommandErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(KinematicsCommandErrors, OneLineOnStderrAndExitCode2) {
  std::string args = GetParam().args;
  const std::string placeholder = "GANTRY";
  if (auto p = args.find(placeholder); p != std::string::npos) args.replace(p, placeholder.size(), kGantry);
  const auto r = runCli("kinematics " + args);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().expected), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Cases, KinematicsCommandErrors,
                         ::testing::Values(BadCase{"--urdf GANTRY --q 1,2,3", "expected 6 values"},
                                           BadCase{"--urdf GANTRY --q 1,2,0.5,0,0,0 --qd 1,2",
                                                   "--qd: expected 6 values"},
                                           BadCase{"--urdf GANTRY --tip nowhere --q 0,0,0,0,0,0", "tip link 'nowhere'"},
                                           BadCase{"--urdf GANTRY --q 1,2,1.5,0,0,0", "outside the limits"},
                                           BadCase{"--urdf GANTRY --q 1,2,nan,0,0,0", "--q[2]"},
                                           BadCase{"--urdf GANTRY --q 1,2,0.5,0,0,0 --qd 0,0,0,0,0,inf", "--qd[5]"},
                                           BadCase{"--urdf /nonexistent/robot.urdf --q 0", "/nonexistent/robot.urdf"},
                                           BadCase{"--urdf " MULTIARM_SOURCE_DIR "/README.md --q 0", "malformed URDF"},
                                           BadCase{"--q 0,0,0,0,0,0", "--urdf"}));

}  // namespace
