// The thesis's reactive rule (sec. 5.4) as a baseline: what it reports must match an
// independent dense check of its trajectory (solved or not, and when it first fails).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/reactive/reactive.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mt = multiarm::trajectory;

namespace {

using multiarm::test::sandPool;

mp::types::PlanOptions reactiveOptions() {
  mp::types::PlanOptions o;
  o.strategy = mp::types::Strategy::Reactive;
  return o;
}

}  // namespace

TEST(Reactive, CrossingReportMatchesDenseCheck) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& problem = scene.problem("crossing");
  // Triggered at the safety distance itself (the rule as it was before its trigger distance).
  mp::reactive::ReactiveOptions at_safety;
  at_safety.trigger_distance_m = scene.safetyDistance();
  const mp::reactive::ReactiveResult r = mp::reactive::reactiveDeviation(scene, problem, reactiveOptions(), at_safety);
  // The rule fired: the undisturbed crossing breaks the safety distance.
  ASSERT_FALSE(r.deviations.empty());
  EXPECT_LT(r.min_distance_m, scene.safetyDistance());
  // Robot 1 keeps its reference; robot 2 starts and ends where the problem says.
  const auto reference = mp::fixed_paths::profiledTrajectories(scene, problem, reactiveOptions().profile);
  for (double t = 0.0; t <= reference[0].endTime(); t += 0.25) {
    EXPECT_TRUE(
        multiarm::test::matrixNear(r.trajectories[0].evaluate(t).positions, reference[0].evaluate(t).positions, 0.0));
  }
  EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[1].evaluate(0.0).positions, problem.arms[1].start, 1e-12));
  EXPECT_TRUE(multiarm::test::matrixNear(r.trajectories[1].evaluate(1e9).positions, problem.arms[1].goal, 1e-9));
  // Before the first deviation robot 2 is on its reference exactly.
  for (double t = 0.0; t < r.deviations.front().first; t += 0.1) {
    EXPECT_TRUE(
        multiarm::test::matrixNear(r.trajectories[1].evaluate(t).positions, reference[1].evaluate(t).positions, 1e-12));
  }

  const multiarm::test::DenseCheck dense = multiarm::test::denseCheck(scene, r.trajectories);
  EXPECT_EQ(r.certification.certified, dense.clean())
      << dense.what << " at " << dense.first_violation << "; certifier: " << r.certification.violation;
  EXPECT_EQ(r.certification.collision_free, dense.first_geometric < 0.0)
      << dense.what << "; certifier: " << r.certification.violation;
  if (!r.certification.collision_free && r.certification.within_limits && dense.first_geometric >= 0.0) {
    // The certifier stops at (or a hair before) the first violation; the 1 ms scan finds it within a step after.
    EXPECT_LE(r.certification.first_violation_time_s, dense.first_geometric + 1e-9);
    EXPECT_LE(dense.first_geometric - r.certification.first_violation_time_s, 2e-3)
        << "certifier " << r.certification.first_violation_time_s << " s, dense " << dense.first_geometric << " s";
  }

  // The facade reports the same verdict, not hidden: Failed with the time, or Solved.
  const mp::types::PlanResult plan = mp::plan(scene, problem, reactiveOptions());
  EXPECT_EQ(plan.solved(), r.certification.certified);
  EXPECT_EQ(plan.report.certified, r.certification.certified);
  if (!plan.solved()) {
    EXPECT_EQ(plan.status, mp::types::PlanStatus::Failed);
    EXPECT_NE(plan.reason.find("t = "), std::string::npos) << plan.reason;
    EXPECT_TRUE(plan.trajectories.empty());
  }
}

TEST(Reactive, TrajectoryIsC2) {
  // The deviation is a triple integrator held per control period plus a settling quintic, so
  // the commanded trajectory has continuous positions, velocities and accelerations.
  const ms::Scene& scene = sandPool();
  const mp::reactive::ReactiveResult r =
      mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions());
  EXPECT_TRUE(r.certification.continuous) << r.certification.violation;
  const mt::JointTrajectory& t = r.trajectories[1];
  for (size_t k = 1; k + 1 < t.knots().size(); ++k) {
    const double tk = t.knots()[k];
    for (int j = 0; j < t.dof(); ++j) {
      const auto& p = t.joint(j);
      const int s = p.segmentIndex(tk) - 1;  // the segment ending at tk
      if (s < 0) continue;
      const Eigen::VectorXd& c = p.coefficients(s);
      const double h = tk - p.segmentStart(s);
      EXPECT_NEAR(mt::poly::evaluate(c, h), p.position(tk), 1e-9);
      EXPECT_NEAR(mt::poly::evaluate(mt::poly::derivative(c, 1), h), p.velocity(tk), 1e-8);
      EXPECT_NEAR(mt::poly::evaluate(mt::poly::derivative(c, 2), h), p.acceleration(tk), 1e-7);
    }
  }
}

// Every joint of the rule's result within its velocity and acceleration limits, checked densely
// (1 ms samples) and by each segment's exact peaks, on every problem of every shipped scene: the
// deviation uses only the headroom the reference leaves, and settles to rest with a quintic that
// fits the limits. (Its settling once took 0.5 · 1.5^20 s when no quintic fitted at the end of the
// reference: robot 2 then ran at 53 m/s on sand_pool/head_on, 107 times its limit.) Whatever the
// rule breaks instead (the safety distance, position limits), the facade reports it, never solved.
TEST(Reactive, EveryShippedProblemStaysWithinJointSpeedAndAccelerationLimits) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(multiarm::test::sourcePath("environments")))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 5u);
  int checked = 0;
  for (const std::string& file : files) {
    const ms::Scene scene = ms::Scene::fromFile(file);
    if (scene.robotCount() < 2) continue;
    for (const ms::Problem& problem : scene.problems()) {
      SCOPED_TRACE(scene.name() + "/" + problem.name);
      const mp::reactive::ReactiveResult r = mp::reactive::reactiveDeviation(scene, problem, reactiveOptions());
      ASSERT_EQ(r.trajectories.size(), scene.robots().size());
      double reference_end = 0.0;
      for (const auto& t : mp::fixed_paths::profiledTrajectories(scene, problem, reactiveOptions().profile))
        reference_end = std::max(reference_end, t.endTime());
      for (size_t k = 0; k < r.trajectories.size(); ++k) {
        const ms::Robot& robot = scene.robots()[k];
        const mt::JointTrajectory& trajectory = r.trajectories[k];
        // The settling ends within the settle time plus the longest quintic tried (19.2 s).
        EXPECT_LE(trajectory.endTime(), reference_end + mp::reactive::ReactiveOptions{}.max_settle_time_s + 20.0);
        for (int j = 0; j < robot.dof(); ++j) {
          const mt::PiecewisePolynomial& p = trajectory.joint(j);
          const double v_limit = robot.velocity[j] * (1.0 + 1e-6), a_limit = robot.acceleration[j] * (1.0 + 1e-6);
          double v = 0.0, a = 0.0, v_at = 0.0, a_at = 0.0;
          for (double t = 0.0; t <= p.endTime() + 1e-3; t += 1e-3) {
            if (std::abs(p.velocity(t)) > v) v = std::abs(p.velocity(t)), v_at = t;
            if (std::abs(p.acceleration(t)) > a) a = std::abs(p.acceleration(t)), a_at = t;
          }
          const std::string joint = robot.name + "/" + robot.jointNames()[j];
          EXPECT_LE(v, v_limit) << joint << " at t = " << v_at << " s";
          EXPECT_LE(a, a_limit) << joint << " at t = " << a_at << " s";
          for (int s = 0; s < p.segmentCount(); ++s) {
            ASSERT_LE(p.maxAbsDerivative(1, s), v_limit) << joint << " segment from " << p.segmentStart(s) << " s";
            ASSERT_LE(p.maxAbsDerivative(2, s), a_limit) << joint << " segment from " << p.segmentStart(s) << " s";
          }
        }
      }
      const mp::types::PlanResult plan = mp::plan(scene, problem, reactiveOptions());
      EXPECT_EQ(plan.solved(), r.certification.certified) << plan.reason;
      if (!r.certification.certified) {
        EXPECT_FALSE(r.certification.violation.empty());
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

// With more than two robots the closest pair of the scene may not involve robot 2 (its nearest
// points and link are then another robot's): the rule reacts to the robot nearest to robot 2.
// Every deviation starts at a control step where robot 2 itself is within the trigger distance of
// another robot (an independent pairwise query).
TEST(Reactive, DeviatesOnlyWhenRobotTwoItselfIsNearAnother) {
  int starts = 0;
  for (const char* name : {"gantry_row_4.yaml", "gantry_row_8.yaml", "three_gantries.yaml"}) {
    const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath(std::string("environments/") + name));
    multiarm::collision::CollisionWorld world(scene);
    for (const ms::Problem& problem : scene.problems()) {
      SCOPED_TRACE(scene.name() + "/" + problem.name);
      const mp::reactive::ReactiveResult r = mp::reactive::reactiveDeviation(scene, problem, reactiveOptions());
      const int reacting = mp::reactive::ReactiveOptions{}.reacting_robot;
      for (const auto& [start, end] : r.deviations) {
        Eigen::VectorXd q(scene.totalDof());
        for (int k = 0; k < scene.robotCount(); ++k)
          q.segment(scene.robots()[k].offset, scene.robots()[k].dof()) = r.trajectories[k].evaluate(start).positions;
        double nearest = std::numeric_limits<double>::infinity();
        for (int k = 0; k < scene.robotCount(); ++k) {
          if (k == reacting) continue;
          multiarm::collision::DistanceRequest request;
          request.self = false;
          request.obstacles = false;
          request.robots = (std::uint64_t{1} << reacting) | (std::uint64_t{1} << k);
          nearest = std::min(nearest, world.distance(q, request).robot_robot.distance);
        }
        EXPECT_LT(nearest, r.trigger_distance_m + 1e-6) << "deviation from t = " << start << " s";
        ++starts;
      }
    }
  }
  EXPECT_GT(starts, 0);
}

TEST(Reactive, BadOptionsAreErrors) {
  const ms::Scene& scene = sandPool();
  mp::reactive::ReactiveOptions bad;
  bad.reacting_robot = 2;
  EXPECT_THROW(mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), bad),
               multiarm::Error);
  bad = {};
  bad.control_period_s = 0.0;
  EXPECT_THROW(mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), bad),
               multiarm::Error);
}

// Sec. 4.3's minimum distance: the trigger. Default from the stopping distance, above the safety
// distance; an option overrides the scene key, which overrides the default; below the safety
// distance is bad input.
TEST(Reactive, TriggerDistanceDefaultSceneKeyAndOption) {
  const ms::Scene& scene = sandPool();
  const mp::reactive::ReactiveOptions defaults;
  // Sand pool: 0.1 + (0.5 + 0.5)(0.01 + 0.05) + 1² / (2 · 0.5) = 1.16 m.
  EXPECT_NEAR(mp::reactive::defaultTriggerDistance(scene, defaults), 1.16, 1e-12);
  const mp::reactive::ReactiveResult by_default =
      mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions());
  EXPECT_NEAR(by_default.trigger_distance_m, 1.16, 1e-12);
  // It reacts earlier than a rule triggered at the safety distance.
  mp::reactive::ReactiveOptions late;
  late.trigger_distance_m = scene.safetyDistance();
  const mp::reactive::ReactiveResult at_safety =
      mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), late);
  ASSERT_FALSE(by_default.deviations.empty());
  ASSERT_FALSE(at_safety.deviations.empty());
  EXPECT_LT(by_default.deviations.front().first, at_safety.deviations.front().first);

  std::string yaml = multiarm::test::readFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  const std::string key = "safety_distance: 0.1\n";
  const auto at = yaml.find(key);
  ASSERT_NE(at, std::string::npos);
  std::string with_key = yaml;
  with_key.insert(at + key.size(), "reactive: {trigger_distance: 0.4}\n");
  const ms::Scene keyed = ms::Scene::fromString(with_key, "keyed.yaml", multiarm::test::sourcePath("environments"));
  EXPECT_EQ(keyed.reactiveTriggerDistance(), 0.4);
  EXPECT_EQ(mp::reactive::reactiveDeviation(keyed, keyed.problem("crossing"), reactiveOptions()).trigger_distance_m,
            0.4);
  mp::types::PlanOptions option = reactiveOptions();
  option.reactive_trigger_distance_m = 0.6;
  EXPECT_NE(mp::plan(keyed, "crossing", option).report.method.find("trigger distance 0.6 m"), std::string::npos);

  mp::reactive::ReactiveOptions below;
  below.trigger_distance_m = 0.05;
  EXPECT_THROW(mp::reactive::reactiveDeviation(scene, scene.problem("crossing"), reactiveOptions(), below),
               multiarm::Error);
  std::string bad = yaml;
  bad.insert(at + key.size(), "reactive: {trigger_distance: 0.05}\n");
  try {
    (void)ms::Scene::fromString(bad, "bad.yaml", multiarm::test::sourcePath("environments"));
    ADD_FAILURE() << "a trigger distance below the safety distance was accepted";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("reactive.trigger_distance"), std::string::npos) << e.what();
  }
  std::string unknown = yaml;
  unknown.insert(at + key.size(), "reactive: {trigger: 0.4}\n");
  EXPECT_THROW((void)ms::Scene::fromString(unknown, "unknown.yaml", multiarm::test::sourcePath("environments")),
               multiarm::Error);
}
