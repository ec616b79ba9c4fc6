// Strategy A (time adjustment) on the sand pool and three-gantry scenes. Every solved plan is
// re-checked here independently of the certifier: CollisionWorld::collide every 1 ms with the
// safety distance enforced.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl_planners/time_adjust_planner.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace mc = multiarm::collision;
namespace ms = multiarm::scene;
namespace tr = multiarm::trajectory;
using multiarm::test::sourcePath;

namespace {

using multiarm::test::sandPool;

mp::types::PlanOptions timeAdjustOptions() {
  mp::types::PlanOptions o;
  o.strategy = mp::types::Strategy::TimeAdjustment;
  return o;
}

// First time in [0, makespan] (step dt) at which the motion collides or breaks the safety
// distance, -1 when none.
double denseViolation(const ms::Scene& scene, const std::vector<tr::JointTrajectory>& trajs, double dt,
                      double makespan) {
  mc::CollisionWorld world(scene);
  mc::CollisionRequest req;
  req.enforce_safety_distance = true;
  Eigen::VectorXd q(scene.totalDof());
  const int steps = static_cast<int>(std::ceil(makespan / dt));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(makespan, k * dt);
    for (int r = 0; r < scene.robotCount(); ++r)
      for (int j = 0; j < scene.robots()[r].dof(); ++j) q[scene.robots()[r].offset + j] = trajs[r].joint(j).position(t);
    if (!world.collide(q, req).valid()) return t;
  }
  return -1.0;
}

void expectSolvedAndClean(const ms::Scene& scene, const mp::types::PlanResult& p) {
  ASSERT_EQ(p.status, mp::types::PlanStatus::Solved) << p.reason;
  ASSERT_EQ(p.trajectories.size(), static_cast<std::size_t>(scene.robotCount()));
  EXPECT_TRUE(p.report.certified);
  EXPECT_GT(p.report.min_clearance_m, 0.0);
  EXPECT_GT(p.report.makespan_s, 0.0);
  EXPECT_EQ(denseViolation(scene, p.trajectories, 1e-3, p.report.makespan_s), -1.0);
  for (int r = 0; r < scene.robotCount(); ++r) {
    EXPECT_LE(p.report.peak_velocity_fraction[r], 1.0 + 1e-6);
    EXPECT_LE(p.report.peak_acceleration_fraction[r], 1.0 + 1e-6);
    // Starts and ends where the problem says.
    const ms::ArmTask& task = scene.problem(p.problem).arms[r];
    EXPECT_TRUE(multiarm::test::matrixNear(p.trajectories[r].evaluate(0.0).positions, task.start, 1e-9));
    EXPECT_TRUE(multiarm::test::matrixNear(p.trajectories[r].evaluate(p.report.makespan_s).positions, task.goal, 1e-9));
  }
}

// Brute force: the least Δ (steps of `step`) such that delaying robot `late` by Δ (both robots
// on their nominal timing otherwise) gives a motion free at every `dt` sample.
double bruteForceDelay(const ms::Scene& scene, const std::vector<tr::JointTrajectory>& nominal, int late, double step,
                       double dt, double max_delay) {
  mc::CollisionWorld world(scene);
  mc::CollisionRequest req;
  req.enforce_safety_distance = true;
  Eigen::VectorXd q(scene.totalDof());
  for (double delay = 0.0; delay <= max_delay + 1e-12; delay += step) {
    double makespan = 0.0;
    for (int r = 0; r < scene.robotCount(); ++r)
      makespan = std::max(makespan, nominal[r].endTime() + (r == late ? delay : 0.0));
    bool free = true;
    for (double t = 0.0; t <= makespan + 1e-12 && free; t += dt) {
      for (int r = 0; r < scene.robotCount(); ++r) {
        const double tr_ = r == late ? std::max(0.0, t - delay) : t;
        for (int j = 0; j < scene.robots()[r].dof(); ++j)
          q[scene.robots()[r].offset + j] = nominal[r].joint(j).position(tr_);
      }
      free = world.collide(q, req).valid();
    }
    if (free) return delay;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

class SandPoolTimeAdjustment : public ::testing::TestWithParam<const char*> {};

TEST_P(SandPoolTimeAdjustment, SolvedCleanAndDelayNearTrueMinimum) {
  const ms::Scene& scene = sandPool();
  mp::types::PlanOptions o = timeAdjustOptions();
  o.time_adjustment.schedule = mp::types::ScheduleMethod::MinimumDelay;
  const mp::time_adjustment::TimeAdjustmentResult r =
      mp::time_adjustment::timeAdjust(scene, scene.problem(GetParam()), o);
  expectSolvedAndClean(scene, r.plan);
  EXPECT_TRUE(mc::timeAdjustable(r.plan.collision_type));
  EXPECT_NE(r.plan.collision_type, mc::CollisionType::None);  // the unadjusted motion does collide
  ASSERT_EQ(r.steps.size(), 1u);
  const mp::time_adjustment::Schedule& s = r.steps[0].chosen;
  ASSERT_EQ(s.method, "delay");
  ASSERT_GE(s.delayed_axis, 0);
  const int late = s.delayed_axis == 1 ? r.steps[0].robot : r.steps[0].fixed[0];
  EXPECT_NEAR(r.plan.report.start_delays_s[late], s.delay_s, 1e-6);
  // True minimum over either robot, by a fine scan (sampled every 5 ms, so if anything
  // optimistic: the certified delay must still be within 5% of it).
  const double step = 0.01;
  const double bf = std::min(bruteForceDelay(scene, r.nominal, 0, step, 5e-3, s.delay_s + 0.2),
                             bruteForceDelay(scene, r.nominal, 1, step, 5e-3, s.delay_s + 0.2));
  ASSERT_TRUE(std::isfinite(bf));
  EXPECT_GT(bf, 0.0);
  EXPECT_LE(s.delay_s, 1.05 * bf + 1e-9) << "delay " << s.delay_s << " vs brute force " << bf;
  RecordProperty("delay_s", std::to_string(s.delay_s));
  RecordProperty("brute_force_delay_s", std::to_string(bf));
}

INSTANTIATE_TEST_SUITE_P(Problems, SandPoolTimeAdjustment, ::testing::Values("crossing", "acute", "obtuse"));

TEST(TimeAdjustment, SpaceTimeScheduleIsSmoothAndClean) {
  const ms::Scene& scene = sandPool();
  mp::types::PlanOptions o = timeAdjustOptions();
  o.time_adjustment.schedule = mp::types::ScheduleMethod::SpaceTime;
  const mp::time_adjustment::TimeAdjustmentResult r =
      mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), o);
  expectSolvedAndClean(scene, r.plan);
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].chosen.method, "space-time");
  // C2: the certifier checked continuity; check it here too at every knot.
  for (const tr::JointTrajectory& t : r.plan.trajectories)
    for (int j = 0; j < t.dof(); ++j)
      for (int k = 1; k < t.segmentCount(); ++k) {
        const double x = t.knots()[k];
        for (int order = 0; order <= 2; ++order)
          EXPECT_NEAR(t.joint(j).derivative(x - 1e-9, order), t.joint(j).derivative(x, order), 1e-6);
      }
}

TEST(TimeAdjustment, BestKeepsTheShorterMakespan) {
  const ms::Scene& scene = sandPool();
  const mp::time_adjustment::TimeAdjustmentResult r =
      mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), timeAdjustOptions());
  expectSolvedAndClean(scene, r.plan);
  ASSERT_EQ(r.steps.size(), 1u);
  const mp::time_adjustment::CoordinationStep& st = r.steps[0];
  ASSERT_TRUE(st.delay.found);
  ASSERT_TRUE(st.space_time.found);
  mp::types::PlanOptions only = timeAdjustOptions();
  only.time_adjustment.schedule = mp::types::ScheduleMethod::MinimumDelay;
  const double delay_makespan =
      mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), only).plan.report.makespan_s;
  only.time_adjustment.schedule = mp::types::ScheduleMethod::SpaceTime;
  const double st_makespan =
      mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), only).plan.report.makespan_s;
  EXPECT_NEAR(r.plan.report.makespan_s, std::min(delay_makespan, st_makespan), 1e-9);
}

TEST(TimeAdjustment, HeadOnHasNoSolution) {
  const ms::Scene& scene = sandPool();
  const mp::types::PlanResult p = mp::plan(scene, "head_on", timeAdjustOptions());
  EXPECT_EQ(p.status, mp::types::PlanStatus::NoSolution);
  EXPECT_EQ(p.collision_type, mc::CollisionType::HeadOn);
  EXPECT_TRUE(p.trajectories.empty());
  EXPECT_NE(p.reason.find("head-on"), std::string::npos) << p.reason;
}

TEST(TimeAdjustment, SanDiegoHasNoSolution) {
  // The receiver starts 1 m behind the transmitter on the same line and must end 1.5 m beyond
  // the transmitter's goal: it has to pass it, which no timing allows.
  const ms::Scene& scene = sandPool();
  const mp::types::PlanResult p = mp::plan(scene, "san_diego", timeAdjustOptions());
  EXPECT_EQ(p.status, mp::types::PlanStatus::NoSolution);
  EXPECT_EQ(p.collision_type, mc::CollisionType::SanDiego);
  EXPECT_TRUE(p.trajectories.empty());
  EXPECT_FALSE(p.reason.empty());
}

TEST(TimeAdjustment, ThreeGantries) {
  const ms::Scene scene = ms::Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  // All three tool paths pass (7, 3) near mid-time: prioritized delays solve it (each map counts
  // only the pairs of the robot being scheduled with the scheduled ones).
  for (const char* name : {"three_way", "parallel_scan"}) {
    SCOPED_TRACE(name);
    const mp::time_adjustment::TimeAdjustmentResult r =
        mp::time_adjustment::timeAdjust(scene, scene.problem(name), timeAdjustOptions());
    expectSolvedAndClean(scene, r.plan);
    EXPECT_EQ(r.steps.size(), 2u);
  }
  // Side-by-side scans never meet: nothing to adjust.
  const mp::types::PlanResult p = mp::plan(scene, "parallel_scan", timeAdjustOptions());
  ASSERT_TRUE(p.solved()) << p.reason;
  for (double d : p.report.start_delays_s) EXPECT_NEAR(d, 0.0, 1e-9);
}

// The loader's own profiled path runs through the press: its fixed path is a single-arm
// detour against the static scene, and the coordination works on that path.
TEST(TimeAdjustment, PortalCellUsesTheStaticDetourAsTheLoadersPath) {
  const ms::Scene scene = ms::Scene::fromFile(sourcePath("environments/portal_cell.yaml"));
  const mp::time_adjustment::TimeAdjustmentResult r =
      mp::time_adjustment::timeAdjust(scene, scene.problem("transfer"), timeAdjustOptions());
  expectSolvedAndClean(scene, r.plan);
  ASSERT_EQ(r.fixed_kinds.size(), 2u);
  EXPECT_EQ(r.fixed_kinds[0], mp::fixed_paths::FixedPathKind::StaticDetour);
  EXPECT_NE(r.fixed_kinds[1], mp::fixed_paths::FixedPathKind::StaticDetour);
  EXPECT_NE(r.plan.report.method.find("static detour for loader"), std::string::npos) << r.plan.report.method;
  // The coordinated loader follows its fixed path: the same positions, only retimed. Sample the
  // plan densely and find each sample on the nominal path (monotone in time).
  const tr::JointTrajectory& nominal = r.nominal[0];
  const tr::JointTrajectory& planned = r.plan.trajectories[0];
  double tau = 0.0;
  for (double t = 0.0; t <= planned.endTime(); t += 0.05) {
    const Eigen::VectorXd q = planned.evaluate(t).positions;
    double best = 1e9;
    for (double s = tau; s <= nominal.endTime() + 1e-12 && s <= tau + 2.0; s += 1e-3) {
      const double e = (nominal.evaluate(s).positions - q).norm();
      if (e < best) best = e, tau = s;
    }
    EXPECT_LT(best, 2e-3) << "t = " << t;
  }
}

// A knot inside the press: no plan can exist, and the reason says where.
TEST(TimeAdjustment, KnotInsideAnObstacleIsNoSolution) {
  std::string yaml = multiarm::test::readFile(sourcePath("environments/portal_cell.yaml"));
  const std::string from = "loader:   [3.5, 1.25, 0.45, 0.0, 0.0, 0.0]\n    goal:";
  const auto at = yaml.find(from);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, from.size(), "loader:   [2.0, 1.25, 0.45, 0.0, 0.0, 0.0]\n    goal:");
  const ms::Scene scene = ms::Scene::fromString(yaml, "knot_in_press.yaml", sourcePath("environments"));
  const mp::types::PlanResult p = mp::plan(scene, "transfer", timeAdjustOptions());
  EXPECT_EQ(p.status, mp::types::PlanStatus::NoSolution);
  EXPECT_TRUE(p.trajectories.empty());
  EXPECT_NE(p.reason.find("set_down"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("press"), std::string::npos) << p.reason;
}

TEST(TimeAdjustment, PriorityOrderIsValidated) {
  const ms::Scene& scene = sandPool();
  mp::types::PlanOptions o = timeAdjustOptions();
  o.priority = {0, 0};
  EXPECT_THROW(mp::plan(scene, "crossing", o), multiarm::Error);
  o.priority = {1};
  EXPECT_THROW(mp::plan(scene, "crossing", o), multiarm::Error);
  o.priority = {1, 0};
  const mp::types::PlanResult p = mp::plan(scene, "crossing", o);
  EXPECT_TRUE(p.solved()) << p.reason;
  EXPECT_THROW(mp::plan(scene, "no_such_problem", o), multiarm::Error);
}

TEST(TimeAdjustment, DeterministicReport) {
  const ms::Scene& scene = sandPool();
  const mp::types::PlanResult a = mp::plan(scene, "acute", timeAdjustOptions());
  const mp::types::PlanResult b = mp::plan(scene, "acute", timeAdjustOptions());
  ASSERT_TRUE(a.solved());
  EXPECT_EQ(a.report.makespan_s, b.report.makespan_s);
  EXPECT_EQ(a.report.collision_checks, b.report.collision_checks);
  EXPECT_EQ(a.report.strategy, "time-adjust");
}

TEST(Certification, RejectsCollidingSynchronousMotion) {
  // The unadjusted crossing collides: the certifier must say so, with a time.
  const ms::Scene& scene = sandPool();
  const mp::time_adjustment::TimeAdjustmentResult r =
      mp::time_adjustment::timeAdjust(scene, scene.problem("crossing"), timeAdjustOptions());
  mc::CollisionWorld world(scene);
  const mp::certification::CertificationResult c = mp::certification::certifyTrajectories(world, r.nominal);
  EXPECT_FALSE(c.certified);
  EXPECT_FALSE(c.collision_free);
  EXPECT_TRUE(c.within_limits);
  EXPECT_TRUE(c.continuous);
  EXPECT_FALSE(std::isnan(c.first_violation_time_s));
  // Stopped at a contact, or where the clearance got too small to step over (min_time_step_s).
  EXPECT_LT(c.min_clearance_m, 1e-3);
  // ... and accept the plan.
  const mp::certification::CertificationResult ok = mp::certification::certifyTrajectories(world, r.plan.trajectories);
  EXPECT_TRUE(ok.certified) << ok.violation;
  EXPECT_TRUE(std::isnan(ok.first_violation_time_s));
  // A trajectory sped up past its limits is rejected as such.
  std::vector<tr::JointTrajectory> fast = r.plan.trajectories;
  fast[0] = fast[0].timeScaled(0.3);
  const mp::certification::CertificationResult bad = mp::certification::certifyTrajectories(world, fast);
  EXPECT_FALSE(bad.within_limits);
  EXPECT_FALSE(bad.certified);
  EXPECT_THROW(mp::certification::certifyTrajectories(world, {r.plan.trajectories[0]}), multiarm::Error);
}

TEST(TimeAdjustPlanner, SolvesCrossingAsAnOmplPlanner) {
  const ms::Scene& scene = sandPool();
  const auto si = mp::ompl::makeSpaceInformation(scene);
  const auto& space = mp::ompl::compositeSpace(*si);
  auto pdef = std::make_shared<::ompl::base::ProblemDefinition>(si);
  ::ompl::base::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  space.fromVector(scene.problem("crossing").start, start.get());
  space.fromVector(scene.problem("crossing").goal, goal.get());
  pdef->setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<mp::ompl_planners::TimeAdjustPlanner>(si, scene);
  EXPECT_EQ(planner->getName(), "TimeAdjustment");
  planner->setProblemDefinition(pdef);
  planner->setup();
  const ::ompl::base::PlannerStatus status = planner->solve(1.0);
  ASSERT_EQ(status, ::ompl::base::PlannerStatus::EXACT_SOLUTION);
  EXPECT_TRUE(planner->lastResult().plan.solved());
  const auto path = pdef->getSolutionPath();
  ASSERT_TRUE(path);
  const auto& geo = static_cast<const ::ompl::geometric::PathGeometric&>(*path);
  EXPECT_EQ(geo.getStateCount(), static_cast<std::size_t>(planner->pathSamples()));
  EXPECT_TRUE(multiarm::test::matrixNear(space.toVector(geo.getState(0)), scene.problem("crossing").start, 1e-9));
  EXPECT_TRUE(multiarm::test::matrixNear(space.toVector(geo.getState(geo.getStateCount() - 1)),
                                         scene.problem("crossing").goal, 1e-9));
  ::ompl::base::PlannerData data(si);
  planner->getPlannerData(data);
  EXPECT_EQ(data.numVertices(), geo.getStateCount());

  // head_on: no schedule, reported as ABORT with the reason kept.
  auto pdef2 = std::make_shared<::ompl::base::ProblemDefinition>(si);
  space.fromVector(scene.problem("head_on").start, start.get());
  space.fromVector(scene.problem("head_on").goal, goal.get());
  pdef2->setStartAndGoalStates(start, goal);
  planner->clear();
  planner->setProblemDefinition(pdef2);
  EXPECT_EQ(planner->solve(1.0), ::ompl::base::PlannerStatus::ABORT);
  EXPECT_EQ(planner->lastResult().plan.status, mp::types::PlanStatus::NoSolution);

  // The termination condition is honoured: already true, nothing runs; true from its second
  // question on (after the fixed paths, before the first priority order), the run stops.
  planner->clear();
  planner->setProblemDefinition(pdef);
  EXPECT_EQ(planner->solve(::ompl::base::PlannerTerminationCondition([] { return true; })),
            ::ompl::base::PlannerStatus::TIMEOUT);
  int asked = 0;
  planner->clear();
  planner->setProblemDefinition(pdef);
  EXPECT_EQ(planner->solve(::ompl::base::PlannerTerminationCondition([&asked] { return ++asked > 1; })),
            ::ompl::base::PlannerStatus::TIMEOUT);
  EXPECT_EQ(planner->lastResult().plan.status, mp::types::PlanStatus::Failed);
  EXPECT_NE(planner->lastResult().plan.reason.find("stopped by the termination condition"), std::string::npos)
      << planner->lastResult().plan.reason;
}
