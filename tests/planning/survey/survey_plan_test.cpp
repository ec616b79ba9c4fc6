// planSurvey() (issue #16): both patterns and both modes on the shipped sand pool and on a
// second rig written here; every plan re-checked by the independent dense check against every
// physical body; station accuracy measured; determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multiarm/planning/survey/acquisition_line.hpp"
#include "multiarm/planning/survey/survey_plan.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace {

using namespace multiarm;
using planning::survey::SurveyResult;
using scene::Scene;

/// The shipped sand pool's text with @p from replaced by @p to inside its surveys block.
std::string sandPoolEdited(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = test::readFile(test::sourcePath("environments/sand_pool.yaml"));
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from, text.find("\nsurveys:"));
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

Scene loadSandPool(const std::string& text) {
  return Scene::fromString(text, "sand_pool_edited.yaml", test::sourcePath("environments"));
}

// A second rig: two identical high gantries (robots/gantry.urdf) over a 6 m x 6 m sand bed
// without walls, their bridges spanning y. The transmitter's base is turned by pi at the far
// corner, so its bridge is on the +x side of its carriage and the receiver's on the -x side:
// with the transmitter on the + side (offsets along x) the bridges are always outside the pair.
const std::string kTwoGantries = R"(
name: two_gantries
units: SI
safety_distance: 0.05
robots:
  - name: tx
    urdf: robots/gantry.urdf
    base: {xyz: [6.5, 5.5, 0.0], rpy: [0.0, 0.0, 3.141592653589793]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
    tool_orientation_tolerance_deg: 2
  - name: rx
    urdf: robots/gantry.urdf
    base: {xyz: [-0.5, 0.5, 0.0]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
    tool_orientation_tolerance_deg: 2
obstacles:
  - {name: bed, type: box, size: [6.0, 6.0, 0.5], pose: {xyz: [3.0, 3.0, 0.25]}}
allowed_collisions:
  - [tx/bridge, tx/mast]
  - [tx/bridge, tx/wrist]
  - [tx/bridge, tx/antenna]
  - [rx/bridge, rx/mast]
  - [rx/bridge, rx/wrist]
  - [rx/bridge, rx/antenna]
surveys:
  - name: grid
    pattern: common_offset
    transmitter: tx
    receiver: rx
    surface: bed
    height: 0.15
    home: {tx: [4.1, 4.0, 0.7, 0, 0, 0], rx: [2.1, 1.0, 0.7, 0, 0, 0]}
    lines: {direction: x, from: [2.0, 1.5], length: 1.0, count: 3, spacing: 0.5}
    trace_spacing: 0.1
    offset: 0.8
    speed: 0.1
    mode: MODE
  - name: cmp
    pattern: common_midpoint
    transmitter: tx
    receiver: rx
    surface: bed
    height: 0.15
    home: {tx: [3.1, 2.5, 0.5, 0, 0, 0], rx: [3.1, 2.5, 0.5, 0, 0, 0]}
    midpoint: [3.0, 3.0]
    direction: x
    offsets: {from: 0.8, to: 1.6, step: 0.2}
    speed: 0.1
    mode: MODE
)";

Scene twoGantries(const std::string& mode) {
  std::string text = kTwoGantries;
  for (auto at = text.find("MODE"); at != std::string::npos; at = text.find("MODE")) {
    text.replace(at, 4, mode == "step" ? "step\n    dwell: 0.1" : mode);
  }
  return Scene::fromString(text, "two_gantries.yaml", test::sourcePath("environments"));
}

/// The issue's targets, and the plan re-checked independently.
void expectGoodSurvey(const Scene& scene, const SurveyResult& r, double dense_dt) {
  ASSERT_TRUE(r.solved()) << r.plan.reason;
  const scene::Survey& survey = scene.survey(r.survey);
  EXPECT_TRUE(r.plan.report.certified);
  EXPECT_EQ(r.traces.size(), r.stations.size());
  EXPECT_EQ(r.figures.stations, static_cast<int>(r.stations.size()));
  EXPECT_LE(r.figures.accuracy.station_error_m, 1e-3);
  EXPECT_LE(r.figures.accuracy.height_error_m, survey.height_tolerance);
  EXPECT_LE(r.figures.accuracy.tilt_deg, 2.0);
  if (survey.mode == scene::SurveyMode::Continuous) {
    EXPECT_LE(r.figures.accuracy.speed_deviation, 0.005);
  } else {
    EXPECT_LE(r.figures.accuracy.speed_deviation, 1e-9);  // at rest [m/s]
  }
  for (size_t k = 1; k < r.trigger_times.size(); ++k) EXPECT_GT(r.trigger_times[k], r.trigger_times[k - 1]);
  EXPECT_GT(r.figures.acquisition_time_s, 0.0);
  EXPECT_LT(r.figures.acquisition_time_s, r.figures.survey_time_s);
  // Home to home.
  for (int i = 0; i < scene.robotCount(); ++i) {
    const auto& robot = scene.robots()[i];
    const auto& t = r.plan.trajectories[i];
    EXPECT_LT((t.evaluate(0.0).positions - scene.slice(survey.home, i)).norm(), 1e-9);
    EXPECT_LT((t.evaluate(t.endTime()).positions - scene.slice(survey.home, i)).norm(), 1e-9) << robot.name;
  }
  const test::DenseCheck dense = test::denseCheck(scene, r.plan.trajectories, dense_dt);
  EXPECT_TRUE(dense.clean()) << dense.what << " at t = " << dense.first_violation;
}

TEST(SurveyPlan, ShippedGridContinuous) {
  const Scene& scene = test::sandPool();
  const SurveyResult r = planning::survey::planSurvey(scene, "grid_common_offset");
  EXPECT_EQ(r.figures.lines, 12);
  EXPECT_EQ(r.figures.stations, 12 * 61);
  EXPECT_EQ(r.transitions.size(), 13u);
  expectGoodSurvey(scene, r, 5e-3);
  ASSERT_EQ(r.traces.size(), 732u);
  // Serpentine: line 1 runs back along -y.
  EXPECT_GT(r.traces[61].midpoint.y(), r.traces[62].midpoint.y());
  // Constant speed over the stations: 0.05 m apart at 0.2 m/s.
  EXPECT_NEAR(r.trigger_times[1] - r.trigger_times[0], 0.25, 1e-9);
}

TEST(SurveyPlan, ShippedCmpStep) {
  const Scene& scene = test::sandPool();
  const SurveyResult r = planning::survey::planSurvey(scene, "cmp_center");
  EXPECT_EQ(r.figures.stations, 25);
  expectGoodSurvey(scene, r, 2e-3);
  ASSERT_EQ(r.traces.size(), 25u);
  EXPECT_NEAR(r.traces.front().offset, 0.6, 1e-9);
  EXPECT_NEAR(r.traces.back().offset, 3.0, 1e-9);
  for (const auto& t : r.traces) {
    EXPECT_NEAR(t.midpoint.x(), 7.0, 1e-9);
    EXPECT_NEAR(t.midpoint.y(), 3.0, 1e-9);
  }
}

TEST(SurveyPlan, ShippedGridStepAndCmpContinuous) {
  const Scene scene =
      loadSandPool(sandPoolEdited({{"count: 12", "count: 2"},
                                   {"length: 3.0", "length: 0.5"},
                                   {"speed: 0.2\n    mode: continuous", "mode: step\n    dwell: 0.1"},
                                   {"from: 0.6, to: 3.0", "from: 0.8, to: 2.0"},
                                   {"mode: step\n    dwell: 0.2", "speed: 0.2\n    mode: continuous"}}));
  const SurveyResult grid = planning::survey::planSurvey(scene, "grid_common_offset");
  EXPECT_EQ(grid.mode, scene::SurveyMode::Step);
  EXPECT_EQ(grid.figures.stations, 2 * 11);
  expectGoodSurvey(scene, grid, 2e-3);
  const SurveyResult cmp = planning::survey::planSurvey(scene, "cmp_center");
  EXPECT_EQ(cmp.mode, scene::SurveyMode::Continuous);
  expectGoodSurvey(scene, cmp, 2e-3);
  ASSERT_GE(cmp.trigger_times.size(), 2u);
  // Each antenna moves away from the midpoint at 0.2 m/s: offsets 0.1 apart every 0.25 s.
  EXPECT_NEAR(cmp.trigger_times[1] - cmp.trigger_times[0], 0.25, 1e-9);
}

TEST(SurveyPlan, SecondRigBothPatternsBothModes) {
  for (const std::string mode : {"continuous", "step"}) {
    const Scene scene = twoGantries(mode);
    for (const std::string name : {"grid", "cmp"}) {
      SCOPED_TRACE(mode + " " + name);
      const SurveyResult r = planning::survey::planSurvey(scene, name);
      expectGoodSurvey(scene, r, 2e-3);
    }
  }
}

TEST(SurveyPlan, ResumesFromALine) {
  const Scene& scene = test::sandPool();
  planning::survey::SurveyOptions options;
  options.from_line = 10;
  const SurveyResult r = planning::survey::planSurvey(scene, "grid_common_offset", options);
  ASSERT_TRUE(r.solved()) << r.plan.reason;
  EXPECT_EQ(r.figures.lines, 2);
  EXPECT_EQ(r.stations.front().trace, 10 * 61);  // traces keep their numbers
  EXPECT_EQ(r.transitions.front().name, "home -> line 10");
  EXPECT_EQ(r.transitions.back().name, "line 11 -> home");
}

TEST(SurveyPlan, Deterministic) {
  const Scene& scene = test::sandPool();
  const SurveyResult a = planning::survey::planSurvey(scene, "cmp_center");
  const SurveyResult b = planning::survey::planSurvey(scene, "cmp_center");
  ASSERT_TRUE(a.solved() && b.solved());
  ASSERT_EQ(a.plan.trajectories.size(), b.plan.trajectories.size());
  for (size_t r = 0; r < a.plan.trajectories.size(); ++r) {
    const auto& x = a.plan.trajectories[r];
    const auto& y = b.plan.trajectories[r];
    ASSERT_EQ(x.knots(), y.knots());
    for (int j = 0; j < x.dof(); ++j) {
      for (int s = 0; s < x.segmentCount(); ++s) EXPECT_EQ(x.joint(j).coefficients(s), y.joint(j).coefficients(s));
    }
  }
  EXPECT_EQ(a.trigger_times, b.trigger_times);
}

TEST(SurveyPlan, ToolPoseByResolvedRate) {
  const Scene& scene = test::sandPool();
  const auto& rx = scene.robots()[1];
  const Eigen::Matrix3d level = planning::survey::surveyToolOrientation(rx, Eigen::VectorXd::Zero(6));
  Eigen::VectorXd q;
  ASSERT_TRUE(planning::survey::solveToolPose(rx, {7.0, 2.0, 0.65}, level, Eigen::VectorXd::Zero(6), q));
  // Tool at wrist zero = (9.5 - y, 0.5 + x, 1.15 - z) (the scene's comment).
  EXPECT_NEAR(q[0], 1.5, 1e-9);
  EXPECT_NEAR(q[1], 2.5, 1e-9);
  EXPECT_NEAR(q[2], 0.5, 1e-9);
  EXPECT_FALSE(planning::survey::solveToolPose(rx, {3.0, 2.0, 0.65}, level, Eigen::VectorXd::Zero(6), q));  // x < 4.5
}

}  // namespace
