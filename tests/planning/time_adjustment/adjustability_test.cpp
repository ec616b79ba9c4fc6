// Time-adjustability decided by the collision map of the profiled motion (adjustability.hpp),
// against the sec. 4.1 angle rule, on the two counter-examples to the rule: a rear-end case the
// rule calls not adjustable that a delay solves, and a 168° pass the rule calls obtuse (so
// adjustable) that has no schedule. Both scenes are the thesis robots (environments/robots/).
#include <gtest/gtest.h>

#include <string>

#include "../dense_check.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/time_adjustment/adjustability.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace mc = multiarm::collision;
namespace ms = multiarm::scene;
using multiarm::test::sourcePath;

namespace {

// Tips at wrist zero: robot1 (q3, 2 + q1, 0.5 + q2), robot2 (q2, 2.5 + q3, 0.5 + q1). With
// robot1's q1 = 0.5 both tips run along the line y = 2.5, z = 0.5; robot 2's link-3 bar lies
// across that line (y from 2 + q3 to 2.5 + q3 at z = 1), so where the tips' x meet they touch.
const std::string kRobots = R"(
units: SI
safety_distance: 0.05
robots:
  - name: robot1
    urdf: robots/thesis_robot1.urdf
    base: {xyz: [0.0, 0.0, 2.5]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: robot2
    urdf: robots/thesis_robot2.urdf
    base: {xyz: [0.0, 0.0, 0.0]}
    velocity_limits: [0.5, 0.1, 0.5, 1.0, 1.0, 1.0]
    acceleration_limits: [0.5, 0.1, 0.5, 2.0, 2.0, 2.0]
)";

// Rear-end (San-Diego, angle 0): robot1 (rear, 0.5 m/s) runs x -1.5 -> 1.0 behind robot2 (front,
// 0.1 m/s) running x 0 -> 1.5 on the same line; the rear's goal lies behind the front's.
const std::string kRearEnd = kRobots + R"(
name: rear_end
problems:
  - name: rear_end
    start: {robot1: [0.5, 0.0, -1.5, 0.0, 0.0, 0.0], robot2: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
    goal:  {robot1: [0.5, 0.0, 1.0, 0.0, 0.0, 0.0], robot2: [0.0, 1.5, 0.0, 0.0, 0.0, 0.0]}
)";

// 168°: robot1 runs x -1 -> 1, robot2 x 1.2 -> -1.2 while drifting 0.5 m in y (atan(0.5 / 2.4) =
// 11.8° off head-on, outside the rule's 10° head-on tolerance). Robot 2's bar covers robot 1's line
// all the way, so robot 1 cannot get past: no monotone path crosses the map.
const std::string kNearlyHeadOn = kRobots + R"(
name: nearly_head_on
problems:
  - name: pass_168
    start: {robot1: [0.5, 0.0, -1.0, 0.0, 0.0, 0.0], robot2: [0.0, 1.2, 0.0, 0.0, 0.0, 0.0]}
    goal:  {robot1: [0.5, 0.0, 1.0, 0.0, 0.0, 0.0], robot2: [0.0, -1.2, 0.5, 0.0, 0.0, 0.0]}
)";

ms::Scene scene(const std::string& yaml, const std::string& name) {
  return ms::Scene::fromString(yaml, name + ".yaml", sourcePath("environments"));
}

mp::types::PlanOptions timeAdjustOptions() {
  mp::types::PlanOptions o;
  o.strategy = mp::types::Strategy::TimeAdjustment;
  return o;
}

TEST(TimeAdjustability, RearEndIsNotAdjustableByTheRuleButADelaySolvesIt) {
  const ms::Scene s = scene(kRearEnd, "rear_end");
  const mp::time_adjustment::TimeAdjustability a = mp::time_adjustment::timeAdjustability(s, s.problem("rear_end"));
  EXPECT_EQ(a.collision_type, mc::CollisionType::SanDiego);
  EXPECT_FALSE(a.rule_time_adjustable);
  EXPECT_TRUE(a.time_adjustable) << a.reason;
  EXPECT_FALSE(a.rule_agrees);
  ASSERT_TRUE(a.solved) << a.reason;
  EXPECT_GT(a.delay_s, 0.5);  // the rear robot waits for the front one to get ahead
  // plan() agrees and its plan is collision-free by an independent dense check.
  const mp::types::PlanResult p = mp::plan(s, "rear_end", timeAdjustOptions());
  ASSERT_EQ(p.status, mp::types::PlanStatus::Solved) << p.reason;
  EXPECT_EQ(p.collision_type, a.collision_type);
  const multiarm::test::DenseCheck dense = multiarm::test::denseCheck(s, p.trajectories);
  EXPECT_TRUE(dense.clean()) << dense.what << " at " << dense.first_violation;
}

TEST(TimeAdjustability, ObtusePassAlongOneLineHasNoSchedule) {
  const ms::Scene s = scene(kNearlyHeadOn, "nearly_head_on");
  const mp::time_adjustment::TimeAdjustability a = mp::time_adjustment::timeAdjustability(s, s.problem("pass_168"));
  EXPECT_EQ(a.collision_type, mc::CollisionType::Obtuse);
  EXPECT_TRUE(a.rule_time_adjustable);
  EXPECT_FALSE(a.time_adjustable);
  EXPECT_FALSE(a.rule_agrees);
  EXPECT_FALSE(a.solved);
  EXPECT_NE(a.reason.find("no schedule"), std::string::npos) << a.reason;
  const mp::types::PlanResult p = mp::plan(s, "pass_168", timeAdjustOptions());
  EXPECT_EQ(p.status, mp::types::PlanStatus::NoSolution) << p.reason;
  EXPECT_EQ(p.collision_type, mc::CollisionType::Obtuse);
}

// The shipped perpendicular crossing: rule and map agree.
TEST(TimeAdjustability, ThesisCrossingRuleAndMapAgree) {
  const ms::Scene s = ms::Scene::fromFile(sourcePath("environments/thesis_robots.yaml"));
  const mp::time_adjustment::TimeAdjustability a = mp::time_adjustment::timeAdjustability(s, s.problem("crossing"));
  EXPECT_EQ(a.collision_type, mc::CollisionType::Perpendicular);
  EXPECT_TRUE(a.time_adjustable) << a.reason;
  EXPECT_TRUE(a.rule_agrees);
  EXPECT_TRUE(a.solved) << a.reason;
}

}  // namespace
