#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/plan_json.hpp"
#include "multiarm/planning/certification/distance_series.hpp"
#include "support/test_support.hpp"

namespace {

using multiarm::planning::types::PlanResult;
using multiarm::trajectory::JointTrajectory;
using multiarm::trajectory::PiecewisePolynomial;

// q(t) = a + b t on [0, T]: two joints per robot, easy to evaluate by hand.
JointTrajectory linear(double a, double b, double T) {
  std::vector<PiecewisePolynomial> joints;
  for (int j = 0; j < 2; ++j) {
    Eigen::VectorXd c(2);
    c << a + j, b;
    joints.emplace_back(std::vector<double>{0.0, T}, std::vector<Eigen::VectorXd>{c});
  }
  return JointTrajectory(std::move(joints));
}

PlanResult twoRobotPlan() {
  PlanResult r;
  r.status = multiarm::planning::types::PlanStatus::Solved;
  r.scene = "unit";
  r.problem = "p";
  r.profile = "spline";
  r.robot_names = {"left", "right"};
  r.trajectories = {linear(0.0, 1.0, 1.0), linear(5.0, -1.0, 0.25)};
  r.report.strategy = "time-adjust";
  r.report.makespan_s = 1.0;
  r.report.min_clearance_m = std::numeric_limits<double>::infinity();
  return r;
}

const std::vector<std::vector<std::string>> kNames = {{"a", "b"}, {"c", "d"}};

TEST(PlanJson, SampleTimesCoverTheMakespanIncludingAnOffGridEnd) {
  PlanResult r = twoRobotPlan();
  const auto t = multiarm::planning::types::planSampleTimes(r, 0.3);
  ASSERT_EQ(t.size(), 5u);  // 0, 0.3, 0.6, 0.9, 1.0
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  EXPECT_THROW(multiarm::planning::types::planSampleTimes(r, 0.0), multiarm::Error);
  EXPECT_THROW(multiarm::planning::types::planSampleTimes(r, std::nan("")), multiarm::Error);
}

TEST(PlanJson, FollowsTheDesignFormatAndHoldsRobotsAtRestAfterTheirEnd) {
  const auto j = multiarm::io::planToJson(twoRobotPlan(), kNames, 0.5);
  for (const char* key : {"scene", "problem", "strategy", "profile", "status", "robots", "report"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["status"], "solved");
  ASSERT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][1]["name"], "right");
  EXPECT_EQ(j["robots"][1]["joint_names"][0], "c");
  const auto& pts = j["robots"][0]["points"];
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_DOUBLE_EQ(pts[1]["t"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(pts[1]["positions"][0].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(pts[1]["positions"][1].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(pts[1]["velocities"][0].get<double>(), 1.0);
  // The second robot ended at 0.25 s: clamped at its end position (5 - 0.25) afterwards.
  EXPECT_DOUBLE_EQ(j["robots"][1]["points"][2]["positions"][0].get<double>(), 4.75);
  EXPECT_TRUE(j["report"]["min_clearance_m"].is_null());  // +inf has no JSON spelling
  EXPECT_DOUBLE_EQ(j["report"]["makespan_s"].get<double>(), 1.0);
}

TEST(PlanJson, CsvHasRobotSlashJointColumnsAndOneRowPerSample) {
  const std::string csv = multiarm::io::planToCsv(twoRobotPlan(), kNames, 0.5);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,left/a,left/b,right/c,right/d");
  EXPECT_EQ(multiarm::test::lineCount(csv), 4);
}

TEST(PlanJson, WrongJointNameCountsAreRejected) {
  EXPECT_THROW(multiarm::io::planToJson(twoRobotPlan(), {{"a", "b"}}, 0.1), multiarm::Error);
  EXPECT_THROW(multiarm::io::planToCsv(twoRobotPlan(), {{"a"}, {"c", "d"}}, 0.1), multiarm::Error);
}

TEST(PlanJson, UnsolvedPlanKeepsRobotNamesWithNoPoints) {
  PlanResult r = twoRobotPlan();
  r.status = multiarm::planning::types::PlanStatus::NoSolution;
  r.reason = "head-on";
  r.trajectories.clear();
  const auto j = multiarm::io::planToJson(r, kNames, 0.1);
  EXPECT_EQ(j["status"], "no_solution");
  EXPECT_EQ(j["reason"], "head-on");
  ASSERT_EQ(j["robots"].size(), 2u);
  EXPECT_TRUE(j["robots"][0]["points"].empty());
  EXPECT_EQ(multiarm::test::lineCount(multiarm::io::planToCsv(r, kNames, 0.1)), 1);
}

TEST(PlanJson, WithTheSceneItCarriesLimitsSafetyDistanceAndTheDistanceSeries) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  const auto& problem = scene.problems().front();
  PlanResult r;
  r.status = multiarm::planning::types::PlanStatus::Solved;
  for (int k = 0; k < scene.robotCount(); ++k) {
    const auto& robot = scene.robots()[static_cast<size_t>(k)];
    r.robot_names.push_back(robot.name);
    std::vector<PiecewisePolynomial> joints;
    for (int j = 0; j < robot.dof(); ++j) {
      joints.push_back(PiecewisePolynomial::constant(problem.arms[static_cast<size_t>(k)].start[j], 0.0, 1.0));
    }
    r.trajectories.emplace_back(std::move(joints));
  }
  // Without a recorded series the JSON has none: io only writes what planning measured.
  EXPECT_FALSE(multiarm::io::planToJson(r, scene, 0.5)["report"].contains("min_distance_series"));
  EXPECT_FALSE(multiarm::io::planToJson(r, scene, 0.5)["report"].contains("min_distance_series_timed_out"));
  // Asked for, but cut at the deadline: the JSON says so.
  r.distance_series.timed_out = true;
  const auto cut = multiarm::io::planToJson(r, scene, 0.5)["report"];
  EXPECT_FALSE(cut.contains("min_distance_series"));
  EXPECT_TRUE(cut.value("min_distance_series_timed_out", false));
  r.distance_series.timed_out = false;
  multiarm::collision::CollisionWorld recorder(scene);
  r.distance_series = multiarm::planning::certification::distanceSeries(recorder, r, 0.5);
  const auto j = multiarm::io::planToJson(r, scene, 0.5);
  EXPECT_DOUBLE_EQ(j["report"]["safety_distance_m"].get<double>(), scene.safetyDistance());
  const auto& limits = j["report"]["joint_limits"][scene.robots()[0].name];
  EXPECT_DOUBLE_EQ(limits["acceleration"][0].get<double>(), scene.robots()[0].acceleration[0]);
  EXPECT_EQ(j["robots"][0]["joint_names"][0], scene.robots()[0].jointNames()[0]);
  // Robots standing at their starts: the series is the start's robot–robot distance throughout.
  multiarm::collision::CollisionWorld world(scene);
  const double d0 = world.distance(problem.start).robot_robot.distance;
  const auto& series = j["report"]["min_distance_series"];
  ASSERT_EQ(series["t"].size(), 3u);
  for (const auto& d : series["distance_m"]) EXPECT_NEAR(d.get<double>(), d0, 1e-9);
  EXPECT_EQ(series["pairs"][0].size(), 2u);
  // A plan with another robot count is not of this scene.
  r.trajectories.pop_back();
  EXPECT_THROW(multiarm::io::planToJson(r, scene, 0.5), multiarm::Error);
}

TEST(AtomicFile, WritesWholeFileAndLeavesNoTemporary) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "multiarm_atomic";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.json").string();
  multiarm::io::writeFileAtomically(path, "first");
  multiarm::io::writeFileAtomically(path, "second");
  EXPECT_EQ(multiarm::io::readFile(path), "second");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.is_regular_file();
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UnwritablePathIsAnErrorNamingIt) {
  try {
    multiarm::io::writeFileAtomically("/nonexistent-dir/plan.json", "x");
    FAIL() << "no throw";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/plan.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(multiarm::io::readFile("/nonexistent-dir/plan.json"), multiarm::Error);
}

}  // namespace

// Defect 14 of #19: a robot or joint name with a comma, quote or newline is one RFC 4180 field.
TEST(PlanJson, CsvHeaderFieldsAreQuotedPerRfc4180) {
  EXPECT_EQ(multiarm::io::csvField("robot/x_axis"), "robot/x_axis");
  EXPECT_EQ(multiarm::io::csvField("a,b/x"), "\"a,b/x\"");
  EXPECT_EQ(multiarm::io::csvField("say \"hi\"/x"), "\"say \"\"hi\"\"/x\"");
  EXPECT_EQ(multiarm::io::csvField("two\nlines/x"), "\"two\nlines/x\"");
  EXPECT_EQ(multiarm::io::csvField("cr\r/x"), "\"cr\r/x\"");
}

TEST(PlanJson, CsvHeaderWithACommaInAJointNameStaysOneColumn) {
  const std::string csv = multiarm::io::planToCsv(twoRobotPlan(), {{"a,1", "b"}, {"c", "d\""}}, 0.5);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,\"left/a,1\",left/b,right/c,\"right/d\"\"\"");
}
