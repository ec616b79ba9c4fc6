// A problem whose robot follows a tool path (scene `tip_path`): its fixed path is that path,
// never replanned, coordinated with the other robot and certified like every plan.
#include <gtest/gtest.h>

#include <ompl/util/Console.h>

#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/planning/plan.hpp"
#include "planning/dense_check.hpp"
#include "support/test_support.hpp"

namespace {

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

TEST(TipPathPlan, ToolLinesIsPlannedCertifiedAndFollowsTheToolPath) {
  ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
  const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/thesis_robots.yaml"));
  const ms::ArmTask& arm = scene.problem("tool_lines").arms[0];
  ASSERT_TRUE(arm.tip_path);
  for (const mp::types::Strategy strategy : {mp::types::Strategy::TimeAdjustment, mp::types::Strategy::Auto}) {
    mp::types::PlanOptions options;
    options.strategy = strategy;
    const mp::types::PlanResult r = mp::plan(scene, "tool_lines", options);
    ASSERT_TRUE(r.solved()) << r.reason;
    EXPECT_TRUE(r.report.certified);
    EXPECT_NE(r.report.profile_used.find("tip-path for robot1"), std::string::npos) << r.report.profile_used;
    const multiarm::test::DenseCheck check = multiarm::test::denseCheck(scene, r.trajectories, 1e-3);
    EXPECT_TRUE(check.clean()) << check.what << " at t = " << check.first_violation;
    // Robot 1 moves exactly as its tool path says, only shifted by its start delay.
    const double delay = r.report.start_delays_s[0];
    const ms::Robot& robot = scene.robots()[0];
    double worst = 0.0;
    for (double t = 0.0; t <= arm.tip_path->joints.endTime(); t += 1e-2) {
      const Eigen::Vector3d planned =
          multiarm::kinematics::forwardKinematics(robot.chain, r.trajectories[0].evaluate(t + delay).positions)
              .tip_pose.translation();
      const Eigen::Vector3d given =
          multiarm::kinematics::forwardKinematics(robot.chain, arm.tip_path->joints.evaluate(t).positions)
              .tip_pose.translation();
      worst = std::max(worst, (planned - given).norm());
    }
    EXPECT_LT(worst, 1e-9) << mp::types::strategyName(strategy);
  }
}

}  // namespace
