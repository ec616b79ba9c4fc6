// --time-limit bounds every phase of a planning call (issue #19, defect 6): with 3,000 far-away
// obstacles (collision models, certification and detours all cost more), the reported planning
// time stays within a bounded overrun of the limit, an overrun ends as `failed` naming the time
// limit (never a wrong `solved` or `no_solution`), and a plan that is solved is certified
// (checked here by the independent dense check).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/far_obstacles.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

#if defined(__SANITIZE_ADDRESS__)
// Everything runs 5-20x slower under ASan (the sanitizer suite), more on a shared machine: the
// property keeps its shape with a wider overrun (2 s was exceeded once: time adjustment, 2.55 s
// at --time-limit 0.1, the sanitizer suite run at nice 10 beside two builds).
constexpr double kAllowedOverrun_s = 4.0;
#else
constexpr double kAllowedOverrun_s = 0.5;
#endif

const ms::Scene& farScene() {
  static const ms::Scene s = multiarm::test::sandPoolWithFarObstacles(3000);
  return s;
}

class TimeLimit : public ::testing::TestWithParam<mp::types::Strategy> {
 protected:
  void SetUp() override { ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE); }
};

TEST_P(TimeLimit, EveryPhaseStopsNearTheLimitAndAnOverrunIsAFailureNamingIt) {
  const ms::Scene& scene = farScene();
  ASSERT_EQ(scene.obstacles().size(), multiarm::test::sandPool().obstacles().size() + 3000);
  bool dense_checked = false;
  for (const double limit : {0.05, 0.1, 0.3, 1.0}) {
    mp::types::PlanOptions options;
    options.strategy = GetParam();
    options.time_limit_s = limit;
    const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
    SCOPED_TRACE(mp::types::strategyName(options.strategy) + " at --time-limit " + std::to_string(limit) + ": " +
                 mp::types::toString(r.status) + " " + r.reason);
    EXPECT_LT(r.report.planning_time_s, limit + kAllowedOverrun_s);
    if (r.solved()) {
      EXPECT_TRUE(r.report.certified);
      if (!dense_checked) {  // once per strategy: the dense check of 3,000 obstacles is slow
        const multiarm::test::DenseCheck d = multiarm::test::denseCheck(scene, r.trajectories, 2e-3);
        EXPECT_TRUE(d.clean()) << d.what;
        dense_checked = true;
      }
      continue;
    }
    // Running out of time proves nothing: failed, never no_solution.
    EXPECT_EQ(r.status, mp::types::PlanStatus::Failed);
    EXPECT_TRUE(r.trajectories.empty());
    if (r.report.planning_time_s >= limit && GetParam() != mp::types::Strategy::Reactive) {
      EXPECT_NE(r.reason.find("time limit of"), std::string::npos);
    }
  }
  // The smallest limit cannot be met on this scene (each collision model of it takes longer).
  mp::types::PlanOptions tight;
  tight.strategy = GetParam();
  tight.time_limit_s = 0.01;
  const mp::types::PlanResult r = mp::plan(scene, "crossing", tight);
  EXPECT_EQ(r.status, mp::types::PlanStatus::Failed);
  EXPECT_NE(r.reason.find("time limit of 0.01 s reached during"), std::string::npos) << r.reason;
}

INSTANTIATE_TEST_SUITE_P(Strategies, TimeLimit,
                         ::testing::Values(mp::types::Strategy::TimeAdjustment, mp::types::Strategy::PathModification,
                                           mp::types::Strategy::Reactive, mp::types::Strategy::Auto),
                         [](const auto& info) {
                           std::string name = mp::types::strategyName(info.param);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

// The sand pool at a hundredth of its velocity limits and a ten-thousandth of its acceleration
// limits: a plan of about 2,000 s, whose samples (1 ms stop counts, distance series) and pieces
// cost seconds where the sand pool's cost milliseconds.
const ms::Scene& slowPool() {
  static const ms::Scene scene = [] {
    std::string yaml = multiarm::test::readFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
    const std::string limits = "acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]";
    for (auto at = yaml.find(limits); at != std::string::npos; at = yaml.find(limits, at)) {
      const std::string slow = "acceleration_limits: [5e-5, 5e-5, 5e-5, 2e-4, 2e-4, 2e-4]\n" +
                               std::string(yaml.begin() + static_cast<long>(yaml.rfind('\n', at)) + 1,
                                           yaml.begin() + static_cast<long>(at)) +
                               "velocity_limits: [0.005, 0.005, 0.005, 0.02, 0.02, 0.02]";
      yaml.replace(at, limits.size(), slow);
      at += slow.size();
    }
    return ms::Scene::fromString(yaml, "slow_pool.yaml", multiarm::test::sourcePath("environments"));
  }();
  return scene;
}

// The report's distance series costs one query per sample: a plan of 2,250 s (the sand pool at a
// hundredth of its speed limits) sampled every millisecond is 2.25 million queries, seconds of
// work after a plan that took a tenth of a second. It stops at the call's deadline (left empty,
// timed_out); the certified plan is kept. The loose property: plan() returns within
// 2 × time_limit + 1 s. With time to spare the series is complete.
TEST(Deadline, TheReportOfALongPlanStopsAtTheDeadline) {
  const ms::Scene& scene = slowPool();
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  options.time_limit_s = 0.3;
  options.distance_series_dt_s = 1e-3;
  const auto start = std::chrono::steady_clock::now();
  const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(elapsed, 2.0 * options.time_limit_s + 1.0 + (kAllowedOverrun_s - 0.5));
  if (r.solved()) {
    EXPECT_GT(r.report.makespan_s, 2000.0);
    EXPECT_TRUE(r.report.certified);
    if (!r.distance_series.timed_out) {
      ASSERT_FALSE(r.distance_series.empty());
      EXPECT_EQ(r.distance_series.t.back(), r.report.makespan_s);
    } else {
      EXPECT_TRUE(r.distance_series.empty());
    }
  } else {
    EXPECT_NE(r.reason.find("time limit of 0.3 s"), std::string::npos) << r.reason;
  }
  // With time to spare: the whole series, every sample.
  options.time_limit_s = 600.0;
  options.distance_series_dt_s = 1.0;
  const mp::types::PlanResult full = mp::plan(scene, "crossing", options);
  ASSERT_TRUE(full.solved()) << full.reason;
  EXPECT_FALSE(full.distance_series.timed_out);
  ASSERT_FALSE(full.distance_series.empty());
  EXPECT_EQ(full.distance_series.t.back(), full.report.makespan_s);
  EXPECT_EQ(full.distance_series.t.size(), mp::types::planSampleTimes(full, 1.0).size());
}

// Path modification on the slow pool: blending, the smooth timings' stop counts (2 million samples
// a robot) and certification each cost about the motion's 2,000 s; before they asked the deadline
// a plan with a 0.5 s limit returned after 3-4 s, most of it blending a path found in 0.1 s.
// The loose property: plan() returns within 2 × time_limit + 1 s, solved and certified or
// failed naming the time limit.
TEST(Deadline, PathModificationOfALongMotionStopsAtTheDeadline) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const ms::Scene& scene = slowPool();
  for (const double limit : {0.05, 0.5}) {
    mp::types::PlanOptions options;
    options.strategy = mp::types::Strategy::PathModification;
    options.time_limit_s = limit;
    const auto start = std::chrono::steady_clock::now();
    const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    SCOPED_TRACE("--time-limit " + std::to_string(limit) + ": " + mp::types::toString(r.status) + " " + r.reason);
    EXPECT_LT(elapsed, 2.0 * limit + 1.0 + (kAllowedOverrun_s - 0.5));
    if (r.solved()) {
      EXPECT_GT(r.report.makespan_s, 2000.0);
      EXPECT_TRUE(r.report.certified);
    } else {
      EXPECT_EQ(r.status, mp::types::PlanStatus::Failed);
      EXPECT_TRUE(r.trajectories.empty());
      EXPECT_NE(r.reason.find("time limit of"), std::string::npos);
    }
  }
}

TEST(Deadline, NeverUnlessSetAndClampedWhenHuge) {
  const mp::types::Deadline never;
  EXPECT_TRUE(never.never());
  EXPECT_FALSE(never.passed());
  const mp::types::Deadline huge = mp::types::Deadline::after(1e300);  // defect 7: no overflow to "passed"
  EXPECT_FALSE(huge.passed());
  EXPECT_GT(huge.remaining_s(), 1e8);
  const mp::types::Deadline zero = mp::types::Deadline::after(0.0);
  EXPECT_TRUE(zero.passed());
  EXPECT_EQ(zero.remaining_s(), 0.0);
}

TEST(Deadline, APassedDeadlineStopsTheCertificationUncertifiedAndTimedOut) {
  const ms::Scene& scene = multiarm::test::sandPool();
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::TimeAdjustment;
  const mp::types::PlanResult plan = mp::plan(scene, "crossing", options);
  ASSERT_TRUE(plan.solved()) << plan.reason;
  multiarm::collision::CollisionWorld world(scene);
  mp::types::CertificationSettings settings;
  EXPECT_TRUE(mp::certification::certifyTrajectories(world, plan.trajectories, settings).certified);
  settings.deadline = mp::types::Deadline::after(0.0);
  const mp::certification::CertificationResult late =
      mp::certification::certifyTrajectories(world, plan.trajectories, settings);
  EXPECT_FALSE(late.certified);
  EXPECT_TRUE(late.timed_out);
  EXPECT_NE(late.violation.find("time limit"), std::string::npos) << late.violation;
}

TEST(Deadline, APassedDeadlineLeavesTheCollisionMapAllObstacleAndTimedOut) {
  int calls = 0;
  const mp::time_adjustment::ClearanceFunction free_everywhere = [&](double, double, double) {
    ++calls;
    return 1.0;
  };
  const mp::time_adjustment::DisplacementBound b = mp::time_adjustment::DisplacementBound::linear(0.1);
  mp::time_adjustment::CollisionMapRequest request;
  const mp::time_adjustment::CollisionMap in_time =
      mp::time_adjustment::CollisionMap::compute(free_everywhere, b, b, request);
  EXPECT_FALSE(in_time.timed_out());
  EXPECT_TRUE(in_time.empty());
  calls = 0;
  request.deadline = mp::types::Deadline::after(0.0);
  const mp::time_adjustment::CollisionMap late =
      mp::time_adjustment::CollisionMap::compute(free_everywhere, b, b, request);
  EXPECT_TRUE(late.timed_out());
  EXPECT_EQ(calls, 0);
  EXPECT_DOUBLE_EQ(late.obstacleFraction(), 1.0);  // unevaluated cells are obstacle (conservative)
}

}  // namespace

TEST(Deadline, ACancelFlagPassesTheDeadlineWhateverTheTime) {
  auto flag = std::make_shared<std::atomic<bool>>(false);
  const mp::types::Deadline d = mp::types::Deadline::after(1e6, flag);
  EXPECT_FALSE(d.passed());
  EXPECT_FALSE(d.cancelled());
  flag->store(true);
  EXPECT_TRUE(d.passed());
  EXPECT_TRUE(d.cancelled());
  EXPECT_EQ(d.remaining_s(), 0.0);
  EXPECT_EQ(mp::types::timeLimitReason(d, "certification"), "cancelled during certification");
}

// An anytime planner runs until its budget: set from another thread, the flag ends the call at
// its next check, long before the budget (the Python module's KeyboardInterrupt relies on it).
TEST(Deadline, ACancelledPlanStopsAtTheNextCheckAsFailed) {
  const ms::Scene& scene = multiarm::test::sandPool();
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  options.planner = "RRTstar";
  options.time_limit_s = 600.0;
  auto flag = std::make_shared<std::atomic<bool>>(false);
  options.cancel = flag;
  std::thread canceller([flag] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    flag->store(true);
  });
  const auto start = std::chrono::steady_clock::now();
  const mp::types::PlanResult result = mp::plan(scene, "head_on", options);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  canceller.join();
  EXPECT_EQ(result.status, mp::types::PlanStatus::Failed);
  EXPECT_NE(result.reason.find("cancelled during"), std::string::npos) << result.reason;
  EXPECT_LT(elapsed, options.time_limit_s / 2);  // stopped, not run to its budget
}
