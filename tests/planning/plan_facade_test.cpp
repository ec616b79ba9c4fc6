// The front door: plan() with Strategy::Auto on every shipped problem. Solved plans are
// re-checked independently at 1 ms (dense_check.hpp); unsolved ones carry a reason.
#include <gtest/gtest.h>

#include <filesystem>

#include "dense_check.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "support/test_support.hpp"

namespace {

namespace mp = multiarm::planning;

struct ShippedProblem {
  std::string scene;
  std::string problem;
};

std::vector<ShippedProblem> shippedProblems() {
  std::vector<ShippedProblem> all;
  for (const char* file :
       {"environments/sand_pool.yaml", "environments/thesis_robots.yaml", "environments/three_gantries.yaml"}) {
    const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath(file));
    for (const auto& p : scene.problems()) all.push_back({file, p.name});
  }
  return all;
}

class EveryShippedProblem : public ::testing::TestWithParam<ShippedProblem> {};

TEST_P(EveryShippedProblem, AutoSolvesAndCertifiesOrExplains) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath(GetParam().scene));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::Auto;
  options.profile = multiarm::trajectory::ProfileType::CubicSpline;
  options.seed = 3;
  const mp::types::PlanResult r = mp::plan(scene, GetParam().problem, options);
  if (!r.solved()) {
    EXPECT_FALSE(r.reason.empty()) << "an unsolved plan must say why";
    EXPECT_TRUE(r.trajectories.empty());
    return;
  }
  EXPECT_TRUE(r.report.certified);
  ASSERT_EQ(r.trajectories.size(), scene.robots().size());
  const auto check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
  EXPECT_FALSE(check.collision || check.safety || check.limits || check.continuity)
      << check.what << " at t = " << check.first_violation;
  // The report is filled: a makespan, a path for every robot, peaks within the limits.
  EXPECT_GT(r.report.makespan_s, 0.0);
  ASSERT_EQ(r.report.peak_acceleration_fraction.size(), scene.robots().size());
  for (double f : r.report.peak_acceleration_fraction) EXPECT_LE(f, 1.0 + 1e-6);
  for (double f : r.report.peak_velocity_fraction) EXPECT_LE(f, 1.0 + 1e-6);
  EXPECT_GE(r.report.min_clearance_m, 0.0);
  // Each robot starts at the problem's start and ends at its goal.
  const auto& problem = scene.problems()[static_cast<size_t>(scene.problemIndex(GetParam().problem))];
  EXPECT_TRUE(multiarm::test::matrixNear(r.positionsAt(0.0), problem.start, 1e-6));
  EXPECT_TRUE(multiarm::test::matrixNear(r.positionsAt(r.report.makespan_s), problem.goal, 1e-6));
}

// Certification checks the joint limits of whatever a strategy returns: no strategy's solved plan
// has a joint over its velocity or acceleration limit (each segment's exact peak, and the
// independent 1 ms check), so a result over a limit is never solved.
TEST_P(EveryShippedProblem, NoStrategysSolvedPlanBreaksAJointLimit) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath(GetParam().scene));
  for (const mp::types::Strategy strategy :
       {mp::types::Strategy::TimeAdjustment, mp::types::Strategy::PathModification, mp::types::Strategy::Reactive}) {
    SCOPED_TRACE(mp::types::strategyName(strategy));
    mp::types::PlanOptions options;
    options.strategy = strategy;
    options.seed = 1;
    const mp::types::PlanResult r = mp::plan(scene, GetParam().problem, options);
    if (!r.solved()) continue;
    EXPECT_TRUE(r.report.certified);
    ASSERT_EQ(r.trajectories.size(), scene.robots().size());
    for (size_t k = 0; k < r.trajectories.size(); ++k) {
      const auto& robot = scene.robots()[k];
      for (int j = 0; j < robot.dof(); ++j) {
        const auto& p = r.trajectories[k].joint(j);
        for (int s = 0; s < p.segmentCount(); ++s) {
          ASSERT_LE(p.maxAbsDerivative(1, s), robot.velocity[j] * (1.0 + 1e-6))
              << robot.name << " joint " << j << " segment from " << p.segmentStart(s) << " s";
          ASSERT_LE(p.maxAbsDerivative(2, s), robot.acceleration[j] * (1.0 + 1e-6))
              << robot.name << " joint " << j << " segment from " << p.segmentStart(s) << " s";
        }
      }
    }
    const auto check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
    EXPECT_FALSE(check.limits) << check.what << " at t = " << check.first_violation;
  }
}

std::string problemName(const ::testing::TestParamInfo<ShippedProblem>& info) {
  std::string name = std::filesystem::path(info.param.scene).stem().string() + "_" + info.param.problem;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, EveryShippedProblem, ::testing::ValuesIn(shippedProblems()), problemName);

TEST(PlanFacade, HeadOnNeedsPathModificationAndAutoSaysWhichStrategyItUsed) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  const mp::types::PlanResult ta = mp::plan(scene, "head_on", options);
  EXPECT_EQ(ta.status, mp::types::PlanStatus::NoSolution);
  EXPECT_EQ(ta.collision_type, multiarm::collision::CollisionType::HeadOn);
  options.strategy = mp::types::Strategy::Auto;
  const mp::types::PlanResult autoplan = mp::plan(scene, "head_on", options);
  ASSERT_TRUE(autoplan.solved()) << autoplan.reason;
  EXPECT_EQ(autoplan.report.strategy, mp::types::strategyName(mp::types::Strategy::PathModification));
}

// A two-knot problem with the spline profile: the robot must still start and stop at rest
// (zero acceleration), or the delayed robot's acceleration would jump when it sets off.
TEST(PlanFacade, ThesisRobotsCrossingIsSolvedByTimeAdjustmentAlone) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/thesis_robots.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.profile = multiarm::trajectory::ProfileType::CubicSpline;
  const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
  ASSERT_TRUE(r.solved()) << r.reason;
  const auto check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
  EXPECT_FALSE(check.collision || check.safety || check.limits || check.continuity)
      << check.what << " at t = " << check.first_violation;
  for (const auto& traj : r.trajectories) {
    EXPECT_NEAR(traj.evaluate(traj.startTime()).accelerations.cwiseAbs().maxCoeff(), 0.0, 1e-9);
    EXPECT_NEAR(traj.evaluate(traj.endTime()).accelerations.cwiseAbs().maxCoeff(), 0.0, 1e-9);
  }
}

TEST(PlanFacade, UnknownProblemIsAnErrorNamingSceneAndProblem) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  try {
    mp::plan(scene, "no_such_problem");
    FAIL() << "no throw";
  } catch (const multiarm::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("sand_pool.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("no_such_problem"), std::string::npos) << msg;
  }
}

TEST(PlanFacade, SameSeedSamePlan) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::Auto;
  options.seed = 11;
  const mp::types::PlanResult a = mp::plan(scene, "head_on", options);
  const mp::types::PlanResult b = mp::plan(scene, "head_on", options);
  ASSERT_EQ(a.status, b.status);
  ASSERT_TRUE(a.solved());
  for (double t = 0.0; t <= a.report.makespan_s; t += 0.25) {
    EXPECT_TRUE(multiarm::test::matrixNear(a.positionsAt(t), b.positionsAt(t), 0.0)) << "t = " << t;
  }
}

}  // namespace

namespace pipeline {

namespace mc = multiarm::collision;

// Item 2 of issue #13: Auto on head_on (time adjustment proves no schedule, path modification
// solves it) builds the fixed paths once and one collision model of the scene; before, each
// strategy built its own (two fixed-path builds, six collision worlds). The count is the
// collision module's own (collisionModelsBuilt), not the planner's word: the plan's world only
// (fixed paths certify each robot alone in it, with a robot mask).
TEST(PlanPipeline, AutoOnHeadOnBuildsTheFixedPathsOnceAndOneSceneModel) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::Auto;
  const long models_before = mc::collisionModelsBuilt();
  const long runs_before = mp::time_adjustment::timeAdjustmentRuns();
  const mp::types::PlanResult r = mp::plan(scene, "head_on", options);
  const long models = mc::collisionModelsBuilt() - models_before;
  ASSERT_TRUE(r.solved()) << r.reason;
  EXPECT_EQ(r.report.strategy, "path-modify");
  EXPECT_EQ(r.report.statistics.fixed_path_builds, 1);
  EXPECT_EQ(r.report.statistics.time_adjustment_runs, 1);
  EXPECT_EQ(mp::time_adjustment::timeAdjustmentRuns() - runs_before, 1);
  // One model of the whole scene, also for the fixed paths' static check.
  EXPECT_EQ(models, 1);
  EXPECT_EQ(r.report.statistics.collision_models_built, models);
  // The classification is the one time adjustment made, kept in the path-modification result.
  EXPECT_EQ(r.collision_type, mc::CollisionType::HeadOn);
  // Every query is counted once, by phase.
  long sum = 0;
  for (const auto& p : r.report.statistics.distance_queries) sum += p.queries;
  EXPECT_EQ(sum, r.report.collision_checks);
  EXPECT_GT(sum, 0);
}

// Path modification on crossing: one collision model for the whole plan (it built three: the
// plan's world and a one-robot world per robot for the fixed paths' static check).
TEST(PlanPipeline, PathModificationOnCrossingBuildsOneCollisionModel) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  const long models_before = mc::collisionModelsBuilt();
  const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
  ASSERT_TRUE(r.solved()) << r.reason;
  EXPECT_EQ(r.report.statistics.fixed_path_builds, 1);
  EXPECT_EQ(mc::collisionModelsBuilt() - models_before, 1);
  EXPECT_EQ(r.report.statistics.collision_models_built, 1);
}

// keep_collision_map keeps the map of the plan that was made (the CLI draws it); no second run.
TEST(PlanPipeline, KeepCollisionMapKeepsTheTimeAdjustmentStepsOfThePlan) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  mp::types::PlanResult plain = mp::plan(scene, "crossing", options);
  EXPECT_FALSE(plain.coordination);
  options.keep_collision_map = true;
  const long runs_before = mp::time_adjustment::timeAdjustmentRuns();
  const mp::types::PlanResult kept = mp::plan(scene, "crossing", options);
  EXPECT_EQ(mp::time_adjustment::timeAdjustmentRuns() - runs_before, 1);
  ASSERT_TRUE(kept.solved()) << kept.reason;
  ASSERT_TRUE(kept.coordination);
  ASSERT_EQ(kept.coordination->size(), 1u);
  ASSERT_TRUE(kept.coordination->front().map.has_value());
  EXPECT_TRUE(kept.coordination->front().chosen.found);
  EXPECT_NEAR(kept.coordination->front().chosen.makespan_s, plain.report.makespan_s, 1.0);
  EXPECT_DOUBLE_EQ(kept.report.makespan_s, plain.report.makespan_s);  // keeping changes nothing else
}

// The JSON's distance series is recorded by planning, with the plan's collision model; an
// independent world gives the same distances.
TEST(PlanPipeline, DistanceSeriesIsRecordedByPlanning) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.distance_series_dt_s = 0.5;
  const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
  ASSERT_TRUE(r.solved()) << r.reason;
  const std::vector<double> times = mp::types::planSampleTimes(r, 0.5);
  ASSERT_EQ(r.distance_series.t.size(), times.size());
  mc::CollisionWorld world(scene);
  mc::DistanceRequest req;
  req.self = false;
  req.obstacles = false;
  for (std::size_t k = 0; k < times.size(); k += 7) {
    EXPECT_DOUBLE_EQ(r.distance_series.t[k], times[k]);
    EXPECT_NEAR(r.distance_series.distance_m[k], world.distance(r.positionsAt(times[k]), req).robot_robot.distance,
                1e-12);
  }
  bool counted = false;
  for (const auto& p : r.report.statistics.distance_queries)
    if (p.phase == "distance_series") counted = p.queries == static_cast<long>(times.size());
  EXPECT_TRUE(counted);
  options.distance_series_dt_s = -1.0;
  EXPECT_THROW(mp::plan(scene, "crossing", options), multiarm::Error);
}

// Options are validated once, by plan(), before anything is built.
TEST(PlanPipeline, BadOptionsAreRejectedBeforeAnythingIsBuilt) {
  const auto scene = multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.time_adjustment.map_depth = 11;
  const long models_before = mc::collisionModelsBuilt();
  EXPECT_THROW(mp::plan(scene, "crossing", options), multiarm::Error);
  options.time_adjustment.map_depth = 7;
  options.priority = {0, 0};
  EXPECT_THROW(mp::plan(scene, "crossing", options), multiarm::Error);
  options.priority.clear();
  options.time_limit_s = 0.0;
  EXPECT_THROW(mp::plan(scene, "crossing", options), multiarm::Error);
  EXPECT_EQ(mc::collisionModelsBuilt(), models_before);
}

}  // namespace pipeline
