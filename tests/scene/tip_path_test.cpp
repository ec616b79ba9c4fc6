// Scene key `tip_path` (thesis sec. 3.3.1): a robot's motion given as tool waypoints, joined by
// straight lines with blends and followed through resolved rate when the scene is loaded; and
// every kind of bad input refused naming the file, the key path, the problem, the robot and
// the waypoint with its value.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace {

namespace ms = multiarm::scene;

/// The thesis robots' scene with one problem whose robot1 block is @p robot1 (YAML, indented
/// by 8) and robot 2 moving along its own line.
std::string thesisScene(const std::string& robot1) {
  return R"(name: tip
units: SI
safety_distance: 0.05
robots:
  - name: robot1
    urdf: robots/thesis_robot1.urdf
    base: {xyz: [0.0, 0.0, 2.5]}
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
  - name: robot2
    urdf: robots/thesis_robot2.urdf
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
problems:
  - name: lines
    tip_path:
      robot1:
)" + robot1 +
         R"(
    start:
      robot2: [0.0, 0.0, -1.5, 0.0, 0.0, 0.0]
    goal:
      robot2: [0.0, 0.0, 1.5, 0.0, 0.0, 0.0]
)";
}

const std::string kGoodPath = R"(        speed: 0.2
        blend: 0.2
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5], rpy: [0.0, 0.0, 0.0]}
          - {xyz: [0.0, 2.5, 0.5], rpy: [0.0, 0.0, 0.0]}
          - {xyz: [1.0, 3.5, 0.5], rpy: [0.0, 0.0, 0.5]})";

ms::Scene load(const std::string& yaml) {
  return ms::Scene::fromString(yaml, "tip.yaml", multiarm::test::sourcePath("environments"));
}

/// Distance of @p p from the polyline through @p corners.
double distanceToPolyline(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& corners) {
  double best = 1e9;
  for (size_t i = 0; i + 1 < corners.size(); ++i) {
    const Eigen::Vector3d a = corners[i], d = corners[i + 1] - corners[i];
    const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * d - p).norm());
  }
  return best;
}

TEST(TipPath, RobotFollowsTheStraightLinesAndBlendsFromRestToRest) {
  const ms::Scene scene = load(thesisScene(kGoodPath));
  const ms::ArmTask& arm = scene.problem("lines").arms[0];
  ASSERT_TRUE(arm.tip_path);
  EXPECT_FALSE(scene.problem("lines").arms[1].tip_path);
  const ms::Robot& robot = scene.robots()[0];
  const auto& joints = arm.tip_path->joints;
  EXPECT_DOUBLE_EQ(joints.startTime(), 0.0);
  EXPECT_DOUBLE_EQ(arm.tip_path->blend, 0.2);
  const std::vector<Eigen::Vector3d> corners{{-1.5, 2.5, 0.5}, {0.0, 2.5, 0.5}, {1.0, 3.5, 0.5}};
  // Start and goal are the path's ends, at rest.
  const auto tipAt = [&](double t) {
    return (robot.base * multiarm::kinematics::forwardKinematics(robot.chain, joints.evaluate(t).positions).tip_pose);
  };
  EXPECT_TRUE(multiarm::test::matrixNear(tipAt(0.0).translation(), corners.front(), 1e-6));
  EXPECT_TRUE(multiarm::test::matrixNear(tipAt(joints.endTime()).translation(), corners.back(), 1e-4));
  EXPECT_TRUE(multiarm::test::matrixNear(joints.evaluate(0.0).positions, arm.start, 1e-12));
  EXPECT_LT(joints.evaluate(0.0).velocities.norm(), 1e-12);
  EXPECT_LT(joints.evaluate(0.0).accelerations.norm(), 1e-9);
  EXPECT_LT(joints.evaluate(joints.endTime()).velocities.norm(), 1e-9);
  EXPECT_LT(joints.evaluate(joints.endTime()).accelerations.norm(), 1e-9);
  // Densely: on the straight lines (off them only inside the blend), within the joint limits,
  // at most the tool speed, turning only about the vertical, ending at yaw 0.5.
  double off_line_far_from_corner = 0.0, fastest = 0.0;
  for (double t = 0.0; t <= joints.endTime(); t += 1e-3) {
    const Eigen::Isometry3d F = tipAt(t);
    const Eigen::Vector3d p = F.translation();
    if ((p - corners[1]).norm() > 0.25)
      off_line_far_from_corner = std::max(off_line_far_from_corner, distanceToPolyline(p, corners));
    const auto s = joints.evaluate(t);
    for (int j = 0; j < robot.dof(); ++j) {
      EXPECT_GE(s.positions[j], robot.lower[j] - 1e-9);
      EXPECT_LE(s.positions[j], robot.upper[j] + 1e-9);
      ASSERT_LE(std::abs(s.accelerations[j]), robot.acceleration[j] * (1 + 1e-9)) << "t = " << t;
    }
    fastest = std::max(fastest, s.velocities.head<3>().norm());
    EXPECT_NEAR(F.linear()(2, 2), 1.0, 1e-6) << "the tool tilted at t = " << t;
  }
  EXPECT_LT(off_line_far_from_corner, 1e-4);
  EXPECT_LT(fastest, 0.2 * (1 + 1e-3));
  EXPECT_GT(fastest, 0.19);
  const Eigen::Isometry3d end = tipAt(joints.endTime());
  EXPECT_NEAR(std::atan2(end.linear()(1, 0), end.linear()(0, 0)), 0.5, 1e-4);
}

TEST(TipPath, DefaultsAreASpeedAndAQuarterOfTheShortestLineAsBlend) {
  const ms::Scene scene = load(thesisScene(R"(        waypoints:
          - {xyz: [-1.0, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]}
          - {xyz: [0.0, 3.3, 0.5]})"));
  const ms::TipPath& tip = *scene.problem("lines").arms[0].tip_path;
  EXPECT_DOUBLE_EQ(tip.speed, 0.1);
  EXPECT_DOUBLE_EQ(tip.blend, 0.25 * 0.8);
}

/// Loads @p robot1 and expects an error mentioning every needle.
void expectRefused(const std::string& robot1, const std::vector<std::string>& needles) {
  try {
    load(thesisScene(robot1));
    ADD_FAILURE() << "accepted:\n" << robot1;
  } catch (const multiarm::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tip.yaml"), std::string::npos) << what;
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "no '" << n << "' in: " << what;
  }
}

TEST(TipPath, UnreachableWaypointIsNamedWithItsIndexAndValue) {
  expectRefused(R"(        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]}
          - {xyz: [9.0, 2.5, 0.5]})",
                {"problems[0].tip_path.robot1.waypoints[2]", "problem 'lines'", "robot 'robot1'", "waypoint 2",
                 "(9, 2.5, 0.5)", "unreachable"});
  // The first waypoint too: a pitch beyond the wrist's limit (±1.5 rad).
  expectRefused(R"(        waypoints:
          - {xyz: [-1.5, 2.5, 0.5], rpy: [0.0, 1.56, 0.0]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"waypoints[0]", "waypoint 0", "unreachable"});
}

TEST(TipPath, SingularPoseOnTheWayIsNamed) {
  // The gantry's wrist reaches pitch ±π/2, where roll and yaw axes align (a singular pose): a
  // path that turns the tool there cannot be followed by θ̇ = J⁻¹ V.
  const std::string yaml = R"(name: tip
units: SI
robots:
  - name: gantry
    urdf: robots/gantry.urdf
    acceleration_limits: [0.5, 0.5, 0.5, 2.0, 2.0, 2.0]
problems:
  - name: turn
    tip_path:
      gantry:
        angular_speed: 0.2
        waypoints:
          - {xyz: [1.0, 1.0, 1.0]}
          - {xyz: [1.5, 1.0, 1.0], rpy: [0.0, 1.5707963, 0.0]}
)";
  try {
    ms::Scene::fromString(yaml, "tip.yaml", multiarm::test::sourcePath("environments"));
    ADD_FAILURE() << "accepted a path through a singular pose";
  } catch (const multiarm::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("problem 'turn', robot 'gantry'"), std::string::npos) << what;
    EXPECT_TRUE(what.find("singular") != std::string::npos || what.find("waypoint 1") != std::string::npos) << what;
  }
}

TEST(TipPath, WrongFieldsAreRefusedByName) {
  expectRefused(R"(        sped: 0.2
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"problems[0].tip_path.robot1.sped", "unknown key"});
  expectRefused(R"(        waypoints:
          - {xyz: [-1.5, 2.5, 0.5], rpy: [0.0, 0.0]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"waypoints[0].rpy", "3 entries"});
  expectRefused(R"(        waypoints:
          - {rpy: [0.0, 0.0, 0.0]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"waypoints[0].xyz", "missing"});
  expectRefused(R"(        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]})",
                {"tip_path.robot1.waypoints", "at least 2"});
  expectRefused(R"(        speed: -0.2
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"tip_path.robot1.speed", "positive", "-0.2"});
  // A blend longer than a line leaves no straight part.
  expectRefused(R"(        blend: 0.9
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]}
          - {xyz: [0.0, 3.0, 0.5]})",
                {"blend = 0.9", "waypoint 1", "waypoint 2"});
  // Faster than the joints can go: a velocity limit on a long line, an acceleration limit when
  // the start ramp of a short line is too hard.
  expectRefused(R"(        speed: 0.9
        waypoints:
          - {xyz: [-1.9, 2.5, 0.5]}
          - {xyz: [1.9, 2.5, 0.5]})",
                {"velocity limit 0.5", "joint3", "waypoint 0"});
  expectRefused(R"(        speed: 0.9
        waypoints:
          - {xyz: [-1.5, 2.5, 0.5]}
          - {xyz: [0.0, 2.5, 0.5]})",
                {"acceleration limit 0.5", "joint3", "waypoint 0", "at t = "});
}

TEST(TipPath, StartOrKnotsBesideATipPathAreRefused) {
  std::string yaml = thesisScene(kGoodPath);
  yaml.replace(yaml.find("    start:\n"), 11, "    start:\n      robot1: [0.5, 0.0, -1.5, 0.0, 0.0, 0.0]\n");
  try {
    load(yaml);
    ADD_FAILURE() << "accepted a start beside a tip_path";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("problems[0].start.robot1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("follows a tip_path"), std::string::npos) << e.what();
  }
  std::string unknown = thesisScene(kGoodPath);
  unknown.replace(unknown.find("      robot1:\n"), 14, "      robot3:\n");
  try {
    load(unknown);
    ADD_FAILURE() << "accepted an unknown robot";
  } catch (const multiarm::Error& e) {
    EXPECT_NE(std::string(e.what()).find("tip_path.robot3"), std::string::npos) << e.what();
  }
}

TEST(TipPath, ShippedExampleLoads) {
  const ms::Scene scene = ms::Scene::fromFile(multiarm::test::sourcePath("environments/thesis_robots.yaml"));
  const ms::ArmTask& arm = scene.problem("tool_lines").arms[0];
  ASSERT_TRUE(arm.tip_path);
  EXPECT_EQ(arm.tip_path->waypoints.size(), 3u);
  EXPECT_GT(arm.tip_path->joints.endTime(), 10.0);
}

}  // namespace
