// The thesis's reactive rule (sec. 5.4) as a baseline: what it reports must match an
// independent dense check of its trajectory (solved or not, and when it first fails).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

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
