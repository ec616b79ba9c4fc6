// Options a careless user gives (issue #19): a reactive plan on a one-robot scene (defect 2)
// and time limits so long that OMPL's deadline overflowed (defect 7).
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/ompl/time_limit.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/scene/scene.hpp"
#include "planning/dense_check.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

const char* kOneRobot = R"(name: lonely
units: SI
robots:
  - name: only
    urdf: robots/gantry.urdf
    acceleration_limits: 0.5
problems:
  - name: move
    start: {only: [1, 1, 0, 0, 0, 0]}
    goal: {only: [2, 2, 0, 0, 0, 0]}
)";

// Defect 2: the robot that reacts (robot 2 by default) was read before the robot count was
// checked: a heap-buffer-overflow under ASan, garbage otherwise. Now one clear error.
TEST(HostileOptions, ReactiveOnOneRobotSceneIsAnError) {
  const ms::Scene scene = ms::Scene::fromString(kOneRobot, "lonely.yaml", multiarm::test::sourcePath("environments"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::Reactive;
  try {
    mp::plan(scene, "move", options);
    FAIL() << "a reactive plan of one robot was accepted";
  } catch (const multiarm::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("reacting_robot: 1"), std::string::npos) << m;
    EXPECT_NE(m.find("has 1 robots; the rule needs two"), std::string::npos) << m;
  }
}

// Defect 7: OMPL adds the limit to system_clock::now() in int64 nanoseconds; past about 7e9 s
// that wrapped into the past and planning "failed" after a millisecond.
TEST(HostileOptions, HugeTimeLimitsDoNotExpireAtOnce) {
  for (const double limit : {1e10, 1e12, 1e300, 1.7e308}) {
    const ::ompl::base::PlannerTerminationCondition ptc = mp::ompl::timeLimitCondition(limit);
    EXPECT_FALSE(ptc()) << limit;
  }
  EXPECT_FALSE(::ompl::base::timedPlannerTerminationCondition(mp::ompl::kMaxOmplTimeLimit_s)());
  const ::ompl::base::PlannerTerminationCondition short_limit = mp::ompl::timeLimitCondition(1e-6);
  while (!short_limit()) {
  }
  SUCCEED();  // a short limit still ends
}

TEST(HostileOptions, HeadOnIsSolvedWithAHugeTimeLimit) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN);
  const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/sand_pool.yaml"));
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;  // head-on needs OMPL (time adjustment cannot)
  options.seed = 3;
  for (const double limit : {1e10, 1e300}) {
    options.time_limit_s = limit;
    const mp::types::PlanResult r = mp::plan(scene, "head_on", options);
    ASSERT_TRUE(r.solved()) << "time limit " << limit << ": " << r.reason;
    const auto check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
    EXPECT_FALSE(check.collision || check.safety || check.limits || check.continuity)
        << check.what << " at t = " << check.first_violation;
  }
}

}  // namespace
