// checkToolOrientation reuses a sample's orientation while the revolute joints hold the same
// values (the tool's rotation does not depend on the prismatic joints): its figures must be those
// of a full forward-kinematics evaluation at every sample, bit for bit, on trajectories whose
// wrists rest on some segments and turn on others while the carriages move throughout.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "multiarm/planning/types/tool_orientation.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"
#include "multiarm/trajectory/piecewise_polynomial.hpp"
#include "support/test_support.hpp"

namespace mp = multiarm::planning;
namespace mt = multiarm::trajectory;

namespace {

// The sampling of an unconstrained robot spelled out: every step from the start, the end last.
mp::types::ToolOrientationStats reference(const multiarm::scene::Robot& robot, const mt::JointTrajectory& traj,
                                          double step, double t_end) {
  mp::types::ToolOrientationStats stats;
  const double start_heading = mp::types::toolOrientation(robot, traj.evaluate(traj.startTime()).positions).heading;
  for (double t = traj.startTime();;) {
    const mp::types::ToolOrientation o = mp::types::toolOrientation(robot, traj.evaluate(t).positions);
    const double yaw = std::abs(mp::types::headingChange(start_heading, o.heading));
    if (o.tilt > stats.worst_tilt) stats.worst_tilt = o.tilt, stats.worst_tilt_time = t;
    if (yaw > stats.worst_yaw) stats.worst_yaw = yaw, stats.worst_yaw_time = t;
    if (t >= t_end) break;
    t = std::min(t + step, t_end);
  }
  return stats;
}

TEST(ToolOrientationCheck, ReusedOrientationsAreTheFullEvaluations) {
  // Gantries without tool tolerances: every robot is sampled at the fixed step.
  const multiarm::scene::Scene scene =
      multiarm::scene::Scene::fromFile(multiarm::test::sourcePath("environments/three_gantries.yaml"));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), gap(0.05, 0.6);
  int turning = 0;
  for (int trial = 0; trial < 60; ++trial) {
    mt::RobotTrajectories trajs;
    for (const multiarm::scene::Robot& robot : scene.robots()) {
      const int segments = 1 + trial % 5;
      std::vector<double> knots{0.0};
      for (int s = 0; s < segments; ++s) knots.push_back(knots.back() + gap(rng));
      std::vector<mt::PiecewisePolynomial> joints;
      for (int j = 0; j < robot.dof(); ++j) {
        const bool prismatic = robot.chain.dofJoints()[static_cast<std::size_t>(j)].prismatic;
        std::vector<Eigen::VectorXd> c;
        double value = 0.3 * u(rng);
        for (int s = 0; s < segments; ++s) {
          // Carriages always move; a wrist joint rests on about half of the segments.
          const bool moves = prismatic || (rng() % 2 == 0);
          Eigen::VectorXd k = Eigen::VectorXd::Zero(moves ? 3 : 1);
          k[0] = value;
          if (moves) k[1] = 0.2 * u(rng), k[2] = 0.2 * u(rng);
          c.push_back(k);
          value = mt::poly::evaluate(k, knots[static_cast<std::size_t>(s) + 1] - knots[static_cast<std::size_t>(s)]);
        }
        joints.emplace_back(knots, c);
      }
      trajs.emplace_back(std::move(joints));
    }
    const double step = trial % 2 == 0 ? 0.01 : 0.0037;
    const mp::types::ToolOrientationCheck check = mp::types::checkToolOrientation(scene, trajs, step);
    double end = 0.0;
    for (const mt::JointTrajectory& t : trajs) end = std::max(end, t.endTime());
    ASSERT_EQ(check.robots.size(), trajs.size());
    for (std::size_t r = 0; r < trajs.size(); ++r) {
      SCOPED_TRACE("trial " + std::to_string(trial) + " robot " + std::to_string(r));
      const mp::types::ToolOrientationStats want = reference(scene.robots()[r], trajs[r], step, end);
      EXPECT_EQ(check.robots[r].worst_tilt, want.worst_tilt);
      EXPECT_EQ(check.robots[r].worst_tilt_time, want.worst_tilt_time);
      EXPECT_EQ(check.robots[r].worst_yaw, want.worst_yaw);
      EXPECT_EQ(check.robots[r].worst_yaw_time, want.worst_yaw_time);
      turning += want.worst_yaw > 1e-3;
    }
  }
  EXPECT_GT(turning, 40);  // the wrists did turn, in most trajectories
}

}  // namespace
