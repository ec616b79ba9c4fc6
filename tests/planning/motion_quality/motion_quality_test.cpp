// Motion quality (issue #15): blended corners in path modification, the time-optimal profile for
// time adjustment, jerk limits and tool orientation — every solved result certified by the
// planner and re-checked here independently at 1 ms (collisions, limits, jerk, tilt, stops).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/path_modification/path_modification.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/smoothing/blended_timing.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;
namespace mt = multiarm::trajectory;
using multiarm::test::DenseCheck;
using multiarm::test::denseCheck;

namespace {

const bool kQuietOmpl = [] {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  return true;
}();

const ms::Scene& sandPool() {
  static const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  return scene;
}

std::string sandPoolText() {
  std::ifstream in(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The sand pool with the first occurrence of `from` replaced by `to`.
ms::Scene sandPoolVariant(const std::string& from, const std::string& to) {
  std::string text = sandPoolText();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return ms::Scene::fromString(text, "variant.yaml", multiarm::test::sourcePath("environments"));
}

/// Largest |q⃛_j| / jerk limit over 1 ms samples, by central differences of the accelerations
/// (independent of the polynomial coefficients' exact derivative).
double sampledJerkRatio(const ms::Scene& scene, const std::vector<mt::JointTrajectory>& trajectories) {
  constexpr double h = 1e-3;
  double worst = 0.0;
  for (int r = 0; r < scene.robotCount(); ++r) {
    const ms::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
    const mt::JointTrajectory& t = trajectories[static_cast<std::size_t>(r)];
    for (double x = t.startTime() + h; x + h <= t.endTime(); x += h) {
      const Eigen::VectorXd a0 = t.evaluate(x - 0.5 * h).accelerations, a1 = t.evaluate(x + 0.5 * h).accelerations;
      for (int j = 0; j < robot.dof(); ++j) worst = std::max(worst, std::abs(a1[j] - a0[j]) / h / robot.jerk[j]);
    }
  }
  return worst;
}

/// Worst tilt [deg] of any robot at 1 ms samples (toolOrientation at each sample).
double sampledWorstTilt(const ms::Scene& scene, const std::vector<mt::JointTrajectory>& trajectories) {
  double worst = 0.0;
  for (int r = 0; r < scene.robotCount(); ++r) {
    const mt::JointTrajectory& t = trajectories[static_cast<std::size_t>(r)];
    for (double x = t.startTime(); x <= t.endTime(); x += 1e-3) {
      worst = std::max(
          worst, mp::types::toolOrientation(scene.robots()[static_cast<std::size_t>(r)], t.evaluate(x).positions).tilt);
    }
  }
  return worst * 180.0 / M_PI;
}

void expectClean(const ms::Scene& scene, const mp::types::PlanResult& result) {
  ASSERT_TRUE(result.solved()) << result.reason;
  EXPECT_TRUE(result.report.certified);
  const DenseCheck check = denseCheck(scene, result.trajectories);
  EXPECT_TRUE(check.clean()) << check.what << " at " << check.first_violation;
}

}  // namespace

// Path modification flows through the planner's corners: no interior stop on crossing and
// head_on, jerk within the limits at 1 ms, antennas within 2 deg, certified and clean at 1 ms.
// Seed 1 on crossing puts an interior waypoint on the transmitter's z end stop: the blend's quintic
// pieces strayed 1.5e-6 m past it with a 1e-6 inset, and the plan fell back to resting at corners.
TEST(MotionQuality, PathModificationBlendsCorners) {
  for (const auto& [problem, seed] :
       {std::pair<const char*, unsigned>{"crossing", 3}, {"crossing", 1}, {"head_on", 3}}) {
    SCOPED_TRACE(std::string(problem) + " seed " + std::to_string(seed));
    mp::types::PlanOptions options;
    options.strategy = mp::types::Strategy::PathModification;
    options.seed = seed;
    options.time_limit_s = 10.0;
    const mp::types::PlanResult result =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options);
    expectClean(sandPool(), result);
    if (!result.solved()) continue;
    EXPECT_EQ(result.profile, "time-optimal") << result.report.method;
    int stops = 0;
    for (const auto& t : result.trajectories) stops += mp::types::countInteriorStops(t);
    EXPECT_EQ(stops, 0);
    EXPECT_EQ(result.report.interior_stops, std::vector<int>({0, 0}));
    EXPECT_LE(sampledJerkRatio(sandPool(), result.trajectories), 1.0 + 1e-3);
    EXPECT_LE(sampledWorstTilt(sandPool(), result.trajectories), 2.0);
    for (double f : result.report.peak_jerk_fraction) EXPECT_LE(f, 1.0 + 1e-6);
  }
}

// On san_diego the transmitter reaches its goal, waits, and then makes way in the detour: with
// the wait spread over the detour's approach it never stops (seed 2; seed 1's spreading is not
// valid and keeps its one stop).
TEST(MotionQuality, PathModificationFlowsThroughAWait) {
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  options.seed = 2;
  options.time_limit_s = 10.0;
  const mp::types::PlanResult result =
      mp::path_modification::planPathModification(sandPool(), sandPool().problem("san_diego"), options);
  expectClean(sandPool(), result);
  ASSERT_TRUE(result.solved());
  EXPECT_NE(result.report.method.find("1 rests flowed"), std::string::npos) << result.report.method;
  for (const auto& t : result.trajectories) EXPECT_EQ(mp::types::countInteriorStops(t), 0);
}

// On three_way seed 1 the time-optimal timing of the blended 18-joint path could not be built:
// deep in the tight last blend the forward pass of the phase plane came to rest one grid point
// before the goal ("stalls at s = 13.904"), and path modification fell back to resting at the
// corners. With the floor on ṡ² it flows through its blended corners, certified and clean at 1 ms.
TEST(MotionQuality, ThreeWaySeed1FlowsThroughBlendedCorners) {
  const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/three_gantries.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  options.seed = 1;
  options.time_limit_s = 10.0;
  const mp::types::PlanResult result = mp::plan(scene, scene.problem("three_way"), options);
  expectClean(scene, result);
  EXPECT_EQ(result.profile, "time-optimal") << result.report.method;
  EXPECT_NE(result.report.method.find("blended corners, "), std::string::npos) << result.report.method;
  EXPECT_EQ(result.report.method.find("not certified"), std::string::npos) << result.report.method;
  EXPECT_LE(sampledJerkRatio(scene, result.trajectories), 1.0 + 1e-3);
}

// A goal whose wrist differs a little from the start's (within the tolerances, no knots, so the
// wrist turns all along): the wrist is sampled only between the two, not over its range, so the
// detours keep the antenna level. Sampled over its range, 6 of 8 such pairs failed with the
// transmitter tilted 2.0009-2.004 deg; this one (seeds 1-3) too.
TEST(MotionQuality, PathModificationKeepsAChangingWristWithinTheTolerance) {
  const ms::Scene scene = sandPoolVariant("\nproblems:\n", R"(
problems:
  - name: wrist_turn
    start:
      transmitter: [2.711, 0.155, 0.866, 0.0, 0.0, 0.0]
      receiver: [2.364, 3.594, 0.527, 0.0, 0.0, 0.0]
    goal:
      transmitter: [6.427, 4.605, 0.395, 0.01, -0.01, 0.02]
      receiver: [4.005, 2.223, 0.561, 0.0, 0.0, 0.0]
)");
  for (unsigned seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    mp::types::PlanOptions options;
    options.strategy = mp::types::Strategy::PathModification;
    options.seed = seed;
    options.time_limit_s = 10.0;
    const mp::types::PlanResult result =
        mp::path_modification::planPathModification(scene, scene.problem("wrist_turn"), options);
    expectClean(scene, result);
    if (result.solved()) {
      EXPECT_LE(sampledWorstTilt(scene, result.trajectories), 2.0);
    }
  }
}

/// Largest |q̈_j| / acceleration limit over 1 ms samples.
double sampledAccelerationRatio(const ms::Scene& scene, const std::vector<mt::JointTrajectory>& trajectories) {
  double worst = 0.0;
  for (int r = 0; r < scene.robotCount(); ++r) {
    const ms::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
    const mt::JointTrajectory& t = trajectories[static_cast<std::size_t>(r)];
    for (double x = t.startTime(); x <= t.endTime(); x += 1e-3) {
      const Eigen::VectorXd a = t.evaluate(x).accelerations;
      for (int j = 0; j < robot.dof(); ++j) worst = std::max(worst, std::abs(a[j]) / robot.acceleration[j]);
    }
  }
  return worst;
}

// Scaled limits (MoveIt's scaling factors, plus jerk): path modification's timing uses at most
// the given fractions of the acceleration and jerk limits (1 ms samples), is smoother (squared
// jerk) and slower than at full limits, and stays certified and clean.
// (Time-optimal timing: the smooth timing, the default, picks its own fractions.)
TEST(MotionQuality, PathModificationHonoursLimitScaling) {
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  options.seed = 3;
  options.time_limit_s = 10.0;
  mp::repair::PathModificationOptions pm = mp::path_modification::pathModificationOptions(options);
  pm.smooth_timing = false;
  const mp::types::PlanResult full =
      mp::path_modification::planPathModification(sandPool(), sandPool().problem("crossing"), options, pm);
  pm.scaling.acceleration = 0.5;
  pm.scaling.jerk = 0.25;
  const mp::types::PlanResult gentle =
      mp::path_modification::planPathModification(sandPool(), sandPool().problem("crossing"), options, pm);
  expectClean(sandPool(), full);
  expectClean(sandPool(), gentle);
  ASSERT_TRUE(full.solved() && gentle.solved());
  EXPECT_EQ(gentle.profile, "time-optimal") << gentle.report.method;
  EXPECT_LE(sampledAccelerationRatio(sandPool(), gentle.trajectories), 0.5 + 1e-3);
  EXPECT_LE(sampledJerkRatio(sandPool(), gentle.trajectories), 0.25 + 1e-3);
  EXPECT_GT(sampledJerkRatio(sandPool(), full.trajectories), 0.5);
  EXPECT_GT(gentle.report.makespan_s, full.report.makespan_s);
  double full_jerk = 0.0, gentle_jerk = 0.0;
  for (double x : full.report.integrated_squared_jerk) full_jerk += x;
  for (double x : gentle.report.integrated_squared_jerk) gentle_jerk += x;
  EXPECT_LT(gentle_jerk, 0.5 * full_jerk);
}

// A scaling factor outside (0, 1] is bad input naming the option and the factor.
TEST(MotionQuality, LimitScalingOutsideZeroOneIsRejected) {
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    mp::types::PlanOptions options;
    options.path_modification_scaling.jerk = bad;
    try {
      mp::types::validatePlanOptions(options, 2);
      ADD_FAILURE() << bad << " accepted";
    } catch (const multiarm::Error& e) {
      EXPECT_NE(std::string(e.what()).find("path_modification_scaling.jerk"), std::string::npos) << e.what();
    }
  }
  mp::types::PlanOptions options;
  options.blend_tolerance = -1.0;
  EXPECT_THROW(mp::types::validatePlanOptions(options, 2), multiarm::Error);
}

// Time adjustment times its fixed paths time-optimally: certified (jerk included), clean at
// 1 ms, jerk within the limits, and at most 0.8 times the spline profile's makespan on crossing.
TEST(MotionQuality, TimeAdjustmentTimeOptimalCrossing) {
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.profile = mt::ProfileType::CubicSpline;
  const mp::types::PlanResult spline =
      mp::time_adjustment::planTimeAdjustment(sandPool(), sandPool().problem("crossing"), options);
  expectClean(sandPool(), spline);
  options.profile = mt::ProfileType::TimeOptimal;
  const mp::types::PlanResult fast =
      mp::time_adjustment::planTimeAdjustment(sandPool(), sandPool().problem("crossing"), options);
  expectClean(sandPool(), fast);
  ASSERT_TRUE(spline.solved() && fast.solved());
  EXPECT_EQ(fast.profile, "time-optimal");
  EXPECT_LE(fast.report.makespan_s, 0.8 * spline.report.makespan_s);
  EXPECT_LE(sampledJerkRatio(sandPool(), fast.trajectories), 1.0 + 1e-3);
  // The thesis polynomials report their jerk as a fraction of the limit without enforcing it.
  ASSERT_EQ(spline.report.peak_jerk_fraction.size(), 2u);
  EXPECT_GT(spline.report.peak_jerk_fraction[0], 0.0);
}

// Certification with the jerk check rejects a trajectory over a jerk limit (naming the joint).
TEST(MotionQuality, CertificationChecksJerk) {
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.profile = mt::ProfileType::TimeOptimal;
  const mp::types::PlanResult fast =
      mp::time_adjustment::planTimeAdjustment(sandPool(), sandPool().problem("crossing"), options);
  ASSERT_TRUE(fast.solved()) << fast.reason;
  const ms::Scene tight =
      sandPoolVariant("    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]\n",
                      "    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]\n    jerk_limits: 1.0\n");
  multiarm::collision::CollisionWorld world(tight);
  mp::types::CertificationSettings settings;
  settings.check_jerk = true;
  const mp::certification::CertificationResult c =
      mp::certification::certifyTrajectories(world, fast.trajectories, settings);
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.violation.find("jerk"), std::string::npos) << c.violation;
  EXPECT_NE(c.violation.find("transmitter/"), std::string::npos) << c.violation;
  settings.check_jerk = false;
  EXPECT_TRUE(mp::certification::certifyTrajectories(world, fast.trajectories, settings).certified);
}

// A tilted antenna is not certified: the violation names the robot, the time and the angle.
TEST(MotionQuality, CertificationChecksToolTilt) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("crossing");
  // Both robots straight from start to goal, the transmitter's wrist turned 10 deg (0.1745 rad) about x on the way.
  std::vector<Eigen::VectorXd> waypoints{p.start, p.start, p.goal};
  waypoints[1] = 0.5 * (p.start + p.goal);
  waypoints[1][3] = 0.1745;
  const std::vector<mt::JointTrajectory> t = mp::smoothing::blendedTiming(scene, waypoints, 0.0, Eigen::VectorXd());
  multiarm::collision::CollisionWorld world(scene);
  mp::types::CertificationSettings settings;
  settings.max_time_step_s = 0.25;
  const mp::certification::CertificationResult c = mp::certification::certifyTrajectories(world, t, settings);
  EXPECT_FALSE(c.orientation_held);
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.violation.find("transmitter"), std::string::npos) << c.violation;
  EXPECT_NE(c.violation.find("tilted"), std::string::npos) << c.violation;
  EXPECT_NE(c.violation.find("deg"), std::string::npos) << c.violation;
  EXPECT_NE(c.violation.find("t = "), std::string::npos) << c.violation;
  const mp::types::ToolOrientationCheck o = mp::types::checkToolOrientation(scene, t);
  EXPECT_NEAR(o.robots[0].worst_tilt, 0.1745, 1e-3);
  EXPECT_LT(o.robots[1].worst_tilt, 1e-9);
}

// A start that already breaks the tolerance: no_solution naming the robot and the angle, by
// every strategy.
TEST(MotionQuality, StartBreakingToleranceIsNoSolution) {
  const ms::Scene scene =
      sandPoolVariant("transmitter: [4.5, 2.5, 1.0, 0.0, 0.0, 0.0]", "transmitter: [4.5, 2.5, 1.0, 0.1, 0.0, 0.0]");
  for (mp::types::Strategy s :
       {mp::types::Strategy::TimeAdjustment, mp::types::Strategy::PathModification, mp::types::Strategy::Reactive}) {
    SCOPED_TRACE(mp::types::strategyName(s));
    mp::types::PlanOptions options;
    options.strategy = s;
    const mp::types::PlanResult r = mp::plan(scene, scene.problem("crossing"), options);
    EXPECT_EQ(r.status, mp::types::PlanStatus::NoSolution) << r.reason;
    EXPECT_NE(r.reason.find("transmitter"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("5.729"), std::string::npos) << r.reason;  // 0.1 rad in degrees
  }
}

// Interior stops: a motion that rests 0.5 s between two moves has one; resting at the ends does not count.
TEST(MotionQuality, InteriorStopsCounted) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("crossing");
  std::vector<Eigen::VectorXd> waypoints{p.start, 0.5 * (p.start + p.goal), p.goal};
  waypoints[1][0] += 0.3;  // a corner
  Eigen::VectorXd stop_there = Eigen::VectorXd::Ones(3);
  stop_there[1] = 0.0;
  const std::vector<mt::JointTrajectory> stopping = mp::smoothing::blendedTiming(scene, waypoints, 0.05, stop_there);
  const std::vector<mt::JointTrajectory> flowing =
      mp::smoothing::blendedTiming(scene, waypoints, 0.05, Eigen::VectorXd());
  EXPECT_EQ(mp::types::countInteriorStops(stopping[0]), 1);
  EXPECT_EQ(mp::types::countInteriorStops(flowing[0]), 0);
}

// A certifier that rejects the blends near the corner makes blendAndCertify halve that blend,
// then stop there; a limit violation ends the loop at once.
TEST(MotionQuality, FailingBlendShrinks) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("crossing");
  mp::smoothing::BlendedTimingRequest request;
  request.waypoints = {p.start, 0.5 * (p.start + p.goal), p.goal};
  request.waypoints[1][0] += 0.3;
  int calls = 0;
  const mp::smoothing::BlendedTimingResult r =
      mp::smoothing::blendAndCertify(scene, request, [&](const std::vector<mt::JointTrajectory>& t) {
        mp::smoothing::SmoothingVerdict v;
        v.ok = ++calls > 3;
        v.first_violation_time = 0.5 * t[0].endTime();
        return v;
      });
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.shrinks, 3);
  EXPECT_DOUBLE_EQ(r.blend_scale[1], 0.125);
  int limit_calls = 0;
  const mp::smoothing::BlendedTimingResult lim =
      mp::smoothing::blendAndCertify(scene, request, [&](const std::vector<mt::JointTrajectory>&) {
        ++limit_calls;
        mp::smoothing::SmoothingVerdict v;
        v.limit_violation = true;
        v.reason = "over";
        return v;
      });
  EXPECT_FALSE(lim.ok);
  EXPECT_EQ(limit_calls, 1);
  request.stops = {0, 0};
  EXPECT_THROW(
      mp::smoothing::blendAndCertify(
          scene, request, [](const std::vector<mt::JointTrajectory>&) { return mp::smoothing::SmoothingVerdict{}; }),
      multiarm::Error);
}

// Past the deadline no timing is built (on a 2,000 s motion each costs seconds of stop counts):
// blendedTiming returns none, and blendAndCertify ends before its first round, not ok, naming the
// time limit, without asking the certifier.
TEST(MotionQuality, APassedDeadlineStopsTheBlendedTiming) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("crossing");
  std::vector<Eigen::VectorXd> waypoints{p.start, 0.5 * (p.start + p.goal), p.goal};
  waypoints[1][0] += 0.3;
  const mp::types::Deadline passed = mp::types::Deadline::after(0.0);
  const Eigen::VectorXd full = Eigen::VectorXd::Ones(3);
  EXPECT_EQ(mp::smoothing::blendedTiming(scene, waypoints, 0.05, full).size(), 2u);
  for (const double max_duration : {1e3, std::numeric_limits<double>::infinity()}) {
    EXPECT_TRUE(
        mp::smoothing::blendedTiming(scene, waypoints, 0.05, full, 400, {}, max_duration, nullptr, passed).empty());
  }
  mp::smoothing::BlendedTimingRequest request;
  request.waypoints = waypoints;
  request.deadline = passed;
  int calls = 0;
  const mp::smoothing::BlendedTimingResult r =
      mp::smoothing::blendAndCertify(scene, request, [&](const std::vector<mt::JointTrajectory>&) {
        ++calls;
        mp::smoothing::SmoothingVerdict v;
        v.ok = true;
        return v;
      });
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.robots.empty());
  EXPECT_EQ(calls, 0);
  EXPECT_NE(r.reason.find("time limit of 0 s reached during the blended path's timing"), std::string::npos) << r.reason;
}

namespace {

double squaredJerk(const std::vector<mt::JointTrajectory>& trajectories) {
  double total = 0.0;
  for (const auto& t : trajectories) total += t.integratedSquaredJerk().sum();
  return total;
}

}  // namespace

// The smooth timing (the default) takes no longer than resting at the planner's corners (the
// timing before blending, same seed, same repaired path) and has far less squared jerk than
// the time-optimal timing of the same blended path; it flows (no interior stop), holds every
// limit (jerk at 1 ms) and is certified and clean at 1 ms.
TEST(MotionQuality, SmoothTimingNoLongerThanRestingAtCorners) {
  for (const char* problem : {"crossing", "obtuse"}) {
    SCOPED_TRACE(problem);
    mp::types::PlanOptions options;
    options.strategy = mp::types::Strategy::PathModification;
    options.seed = 3;
    options.time_limit_s = 10.0;
    mp::repair::PathModificationOptions pm = mp::path_modification::pathModificationOptions(options);
    ASSERT_TRUE(pm.smooth_timing);
    const mp::types::PlanResult smooth =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options, pm);
    pm.smooth_timing = false;
    const mp::types::PlanResult optimal =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options, pm);
    pm.blend_tolerance = 0.0;
    const mp::types::PlanResult rest =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options, pm);
    expectClean(sandPool(), smooth);
    ASSERT_TRUE(smooth.solved() && optimal.solved() && rest.solved());
    EXPECT_NE(smooth.report.method.find("smooth timing at"), std::string::npos) << smooth.report.method;
    EXPECT_LE(smooth.report.makespan_s, rest.report.makespan_s + 1e-9);
    EXPECT_GE(smooth.report.makespan_s, optimal.report.makespan_s);
    EXPECT_LT(squaredJerk(smooth.trajectories), 0.5 * squaredJerk(optimal.trajectories));
    for (const auto& t : smooth.trajectories) EXPECT_EQ(mp::types::countInteriorStops(t), 0);
    EXPECT_LE(sampledJerkRatio(sandPool(), smooth.trajectories), 1.0 + 1e-3);
  }
}

// The issue's targets on crossing, acute and obtuse (seed 3): path modification's squared jerk
// is at most 3x time adjustment's on the same problem (before the shortcut waypoints, the
// longer blends and the wider filter: 20-39x), it flows, holds the jerk limit and the tilt
// tolerance at 1 ms, is certified and clean at 1 ms, and is no longer than resting at the
// planner's corners (crossing: the issue's 22.8 s).
TEST(MotionQuality, SmoothPathModificationWithinThreeTimesTimeAdjustmentsSquaredJerk) {
  for (const char* problem : {"crossing", "acute", "obtuse"}) {
    SCOPED_TRACE(problem);
    mp::types::PlanOptions options;
    options.strategy = mp::types::Strategy::PathModification;
    options.seed = 3;
    options.time_limit_s = 10.0;
    const mp::types::PlanResult smooth =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options);
    mp::repair::PathModificationOptions pm = mp::path_modification::pathModificationOptions(options);
    pm.blend_tolerance = 0.0;
    const mp::types::PlanResult rest =
        mp::path_modification::planPathModification(sandPool(), sandPool().problem(problem), options, pm);
    mp::types::PlanOptions ta = options;
    ta.strategy = mp::types::Strategy::TimeAdjustment;
    ta.seed = 1;
    const mp::types::PlanResult adjusted = mp::plan(sandPool(), sandPool().problem(problem), ta);
    expectClean(sandPool(), smooth);
    ASSERT_TRUE(smooth.solved() && rest.solved() && adjusted.solved());
    EXPECT_NE(smooth.report.method.find("waypoints shortcut away"), std::string::npos) << smooth.report.method;
    EXPECT_LE(squaredJerk(smooth.trajectories), 3.0 * squaredJerk(adjusted.trajectories));
    EXPECT_LE(smooth.report.makespan_s, rest.report.makespan_s);
    if (std::string(problem) == "crossing") {
      EXPECT_LE(smooth.report.makespan_s, 22.8);
    }
    for (const auto& t : smooth.trajectories) EXPECT_EQ(mp::types::countInteriorStops(t), 0);
    EXPECT_LE(sampledJerkRatio(sandPool(), smooth.trajectories), 1.0 + 1e-3);
    EXPECT_LE(sampledWorstTilt(sandPool(), smooth.trajectories), 2.0);
  }
}

// blendedTiming's makespan budget: within a budget the smoothest timing of the family that fits,
// slowed down to fill it (smoother); below the time-optimal duration the time-optimal timing itself.
TEST(MotionQuality, BlendedTimingKeepsToItsBudget) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& p = scene.problem("crossing");
  std::vector<Eigen::VectorXd> waypoints = {p.start, 0.5 * (p.start + p.goal), p.goal};
  waypoints[1][0] += 0.3;
  const Eigen::VectorXd scale = Eigen::VectorXd::Ones(3);
  double share = 0.0;
  const auto optimal = mp::smoothing::blendedTiming(scene, waypoints, 0.05, scale, 400, {}, INFINITY, &share);
  EXPECT_EQ(share, 1.0);
  const double t_opt = optimal[0].endTime();
  const auto within = mp::smoothing::blendedTiming(scene, waypoints, 0.05, scale, 400, {}, 1.3 * t_opt, &share);
  EXPECT_LT(share, 1.0);
  EXPECT_NEAR(within[0].endTime(), 1.3 * t_opt, 1e-9 * t_opt);  // it fills the budget
  EXPECT_NEAR(within[1].endTime(), 1.3 * t_opt, 1e-9 * t_opt);
  EXPECT_LT(squaredJerk(within), squaredJerk(optimal));
  const auto tight = mp::smoothing::blendedTiming(scene, waypoints, 0.05, scale, 400, {}, 0.9 * t_opt, &share);
  EXPECT_EQ(share, 1.0);
  EXPECT_DOUBLE_EQ(tight[0].endTime(), t_opt);
  mp::smoothing::BlendedTimingRequest request;
  request.waypoints = waypoints;
  request.max_duration = 0.0;
  EXPECT_THROW(
      mp::smoothing::blendAndCertify(
          scene, request, [](const std::vector<mt::JointTrajectory>&) { return mp::smoothing::SmoothingVerdict{}; }),
      multiarm::Error);
}
