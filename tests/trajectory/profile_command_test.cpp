// The `multiarm profile` command: JSON shape, scaling, and bad input (one line, exit 2).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

using multiarm::test::lineCount;
using multiarm::test::runCli;
using multiarm::test::sourcePath;

TEST(ProfileCommand, PrintsTypeDurationsSegmentsAndSamples) {
  const auto r = runCli("profile --type 434 --knots 0,0.2,1.8,2 --durations 1,3,1 --dt 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "434");
  ASSERT_EQ(j["durations"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["durations"][1].get<double>(), 3.0);
  ASSERT_EQ(j["segments"].size(), 3u);
  EXPECT_EQ(j["segments"][0]["coefficients"].size(), 5u);
  EXPECT_EQ(j["segments"][1]["coefficients"].size(), 4u);
  EXPECT_DOUBLE_EQ(j["segments"][1]["start"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["segments"][1]["end"].get<double>(), 4.0);
  // Coefficients are in ascending powers of the time since the segment start: c0 is the knot.
  EXPECT_NEAR(j["segments"][1]["coefficients"][0].get<double>(), 0.2, 1e-12);
  const auto& s = j["samples"];
  ASSERT_EQ(s.size(), 51u);  // 0, 0.1, ..., 5.0 (the knots 1 and 4 are on the grid)
  EXPECT_DOUBLE_EQ(s.back()["t"].get<double>(), 5.0);
  EXPECT_NEAR(s.back()["position"].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(s.front()["velocity"].get<double>(), 0.0, 1e-12);
  for (const auto& p : s) {
    EXPECT_TRUE(p.contains("acceleration"));
  }
}

TEST(ProfileCommand, SamplesIncludeEveryKnotAndHonourBoundaryAndScaling) {
  const auto r = runCli(
      "profile --type spline --knots 0,1,0.5,2 --durations 0.33,0.7,0.5 --boundary 0.2,0,0.1,0 --vmax 1 --amax 2 --dt 0.05");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "spline");
  const double k = j["scaling"]["factor"].get<double>();
  EXPECT_GT(k, 1.0);
  double t = 0.0;
  std::vector<double> knots{0.0};
  for (const auto& d : j["durations"]) knots.push_back(t += d.get<double>());
  EXPECT_NEAR(knots[1], 0.33 * k, 1e-9);
  for (double kt : knots) {
    bool found = false;
    for (const auto& p : j["samples"]) found = found || p["t"].get<double>() == kt;
    EXPECT_TRUE(found) << kt;
  }
  double vmax = 0, amax = 0;
  for (const auto& p : j["samples"]) {
    vmax = std::max(vmax, std::abs(p["velocity"].get<double>()));
    amax = std::max(amax, std::abs(p["acceleration"].get<double>()));
  }
  EXPECT_LE(vmax, 1.0 + 1e-12);
  EXPECT_LE(amax, 2.0 + 1e-12);
  EXPECT_NEAR(j["samples"][0]["velocity"].get<double>(), 0.2 / k, 1e-12);  // uniform scaling reparametrizes
}

TEST(ProfileCommand, FiveCubicAndPerSegmentScaling) {
  const auto r = runCli(
      "profile --type five-cubic --knots 0,0.1,0.9,1 --durations 0.5,1,1,1,0.5 --vmax 0.5 --amax 1 --scaling per-segment");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["segments"].size(), 5u);
  EXPECT_EQ(j["scaling"]["mode"], "per-segment");
  EXPECT_LE(j["scaling"]["peak_velocity"][0].get<double>(), 0.5 + 1e-12);
}

TEST(ProfileCommand, TipModeFollowsTheProfileThroughTheInverseJacobian) {
  const auto r =
      runCli("profile --type 353 --tip-knots '0,1,9,10;0,0.4,3.6,4;0,0.6,5.4,6' --durations 1,3,1 --dt 0.01 --urdf " +
             sourcePath("environments/robots/thesis_robot2.urdf"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["segments"].size(), 3u);  // x, y, z
  const auto& pts = j["joints"]["points"];
  ASSERT_EQ(pts.size(), j["samples"].size());
  // Robot 2 (eq. 5.2): with ω = 0, joint 1 carries z, joint 2 x and joint 3 y.
  const auto& last = pts.back()["positions"];
  EXPECT_NEAR(last[0].get<double>(), 6.0, 0.05);
  EXPECT_NEAR(last[1].get<double>(), 10.0, 0.05);
  EXPECT_NEAR(last[2].get<double>(), 4.0, 0.05);
  EXPECT_LT(j["joints"]["max_tip_position_error"].get<double>(), 0.05);
}

TEST(ProfileCommand, BadInputIsOneLineAndExitCode2) {
  const std::string cases[] = {
      "profile --type 434 --knots 0,1,2 --durations 1,1,1",           // 3 knots
      "profile --type 434 --knots 0,1,2,3 --durations 1,1",           // 2 durations
      "profile --type five-cubic --knots 0,1,2,3 --durations 1,1,1",  // five-cubic takes five
      "profile --type spline --knots 0,1,2 --durations 1,1,1",        // N-1 durations
      "profile --type 353 --knots 0,1,2,3 --durations 1,0,1",         // zero duration
      "profile --type 353 --knots 0,1,2,3 --durations 1,-1,1",        // negative duration
      "profile --type 434 --knots 0,nan,2,3 --durations 1,1,1",       // NaN
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --boundary 0,0,0",
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --vmax 1",
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --vmax 0 --amax 1",
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --dt 0",
      "profile --type 7 --knots 0,1,2,3 --durations 1,1,1", "profile --knots 0,1,2,3 --durations 1,1,1",
      "profile --type spline --knots 0,1,2 --durations 1,1 --boundary 0,1,0,0",
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --dt 1e-9",  // too many samples
      // Found by the profile_args fuzzer (issue #19): 3.3 million samples at the default --dt were
      // allowed (789 MB printed, 2.4 GB of memory); the cap is now 4e5 samples.
      "profile --type spline --knots 3,0,0.5,2,3 --durations 33331,1,1,1 --vmax 1 --amax 2",
      "profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --tip-knots 0,1,2,3",  // needs --urdf, excludes --knots
  };
  for (const auto& c : cases) {
    const auto r = runCli(c);
    EXPECT_EQ(r.exit_code, 2) << c;
    EXPECT_EQ(lineCount(r.err), 1) << c << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c;
  }
}

TEST(ProfileCommand, CartesianPrintsTheSampledToolPathAndTheJoints) {
  const std::string urdf = multiarm::test::sourcePath("environments/robots/thesis_robot1.urdf");
  const auto r = runCli("profile --cartesian --urdf " + urdf +
                        " --waypoints '-1.5,2.5,-2,0,0,0;0,2.5,-2,0,0,0;1,3.5,-2,0,0,0.5' --speed 0.2 --blend 0.2"
                        " --amax 0.5 --dt 0.01");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["type"], "cartesian");
  EXPECT_DOUBLE_EQ(j["blend"].get<double>(), 0.2);
  const auto& samples = j["samples"];
  const auto& points = j["joints"]["points"];
  ASSERT_EQ(samples.size(), points.size());
  ASSERT_GT(samples.size(), 1000u);
  // From rest at the first waypoint to rest at the last; joints 1-3 are the tip's y, z, x (eq. 2.15).
  EXPECT_NEAR(samples.front()["position"][0].get<double>(), -1.5, 1e-12);
  EXPECT_NEAR(samples.back()["position"][0].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(samples.back()["position"][1].get<double>(), 3.5, 1e-9);
  EXPECT_NEAR(points.back()["positions"][2].get<double>(), 1.0, 1e-4);
  EXPECT_NEAR(points.back()["positions"][0].get<double>(), 1.5, 1e-4);
  EXPECT_NEAR(points.back()["positions"][5].get<double>(), 0.5, 1e-4);  // the turn about the vertical
  for (double v : points.back()["velocities"]) EXPECT_NEAR(v, 0.0, 1e-9);
  EXPECT_LT(j["joints"]["max_tip_position_error"].get<double>(), 1e-4);
}

TEST(ProfileCommand, CartesianBadInputIsOneLineNamingTheWaypoint) {
  const std::string urdf = multiarm::test::sourcePath("environments/robots/thesis_robot1.urdf");
  const std::pair<std::string, std::string> cases[] = {
      {"--waypoints '-1.5,2.5,-2,0,0,0;9,2.5,-2,0,0,0'", "waypoint 1 (9, 2.5, -2) is unreachable"},
      {"--waypoints '-1.5,2.5,-2,0,0,0;0,2.5,-2,0,0'", "row 1 has 5 values"},
      {"--waypoints '-1.5,2.5,-2,0,0,0'", "at least 2 waypoints"},
      {"--waypoints '-1.5,2.5,-2,0,0,0;0,2.5,-2,0,0,0' --speed 0.9", "velocity limit"},
      {"--waypoints '-1.5,2.5,-2,0,0,0;0,2.5,-2,0,0,0' --type 434", "--type does not apply to --cartesian"},
      {"", "--waypoints"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = runCli("profile --cartesian --urdf " + urdf + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  const auto no_cartesian = runCli("profile --type 434 --knots 0,1,2,3 --durations 1,1,1 --speed 0.2");
  EXPECT_EQ(no_cartesian.exit_code, 2);
  EXPECT_NE(no_cartesian.err.find("--speed needs --cartesian"), std::string::npos) << no_cartesian.err;
}
