// CollisionWorld against distances computed by hand and obvious configurations (plain FCL over
// every pair: collision_world_fcl_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <utility>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "support/test_support.hpp"

namespace multiarm::collision {
namespace {

using scene::Scene;
using test::matrixNear;
using test::sourcePath;

/// One gantry at the origin and a 0.2 m cube; gantry tool = (x, y, 1.65 - z) at wrist zero,
/// antenna box centre (x, y, 1.825 - z), half extents (0.15, 0.15, 0.175).
Scene oneGantryAndCube(const Eigen::Vector3d& cube_centre) {
  const std::string yaml =
      "units: SI\nrobots:\n  - name: g\n    urdf: robots/gantry.urdf\n"
      "    acceleration_limits: 1\nobstacles:\n  - name: cube\n    type: box\n"
      "    size: [0.2, 0.2, 0.2]\n    pose: {xyz: [" +
      std::to_string(cube_centre.x()) + ", " + std::to_string(cube_centre.y()) + ", " +
      std::to_string(cube_centre.z()) + "]}\n";
  return Scene::fromString(yaml, "cube.yaml", sourcePath("environments"));
}

Eigen::VectorXd gantryQ(double x, double y, double z, double roll = 0, double pitch = 0, double yaw = 0) {
  Eigen::VectorXd q(6);
  q << x, y, z, roll, pitch, yaw;
  return q;
}

TEST(CollisionWorld, BoxDistanceByHandAxisAligned) {
  // Cube 1 m beside the antenna centre along x: distance 1 - 0.15 - 0.1 = 0.75 (the wrist is
  // farther: sqrt(0.8^2 + 0.075^2)).
  const double x = 2.0, y = 1.0, z = 0.4;
  const Scene s = oneGantryAndCube(Eigen::Vector3d(x + 1.0, y, 1.825 - z));
  CollisionWorld w(s);
  const DistanceResult d = w.distance(gantryQ(x, y, z));
  EXPECT_NEAR(d.obstacle.distance, 0.75, 1e-6);
  EXPECT_TRUE(d.obstacle.exact);
  EXPECT_EQ(w.bodyName(d.obstacle.a), "g/antenna");
  EXPECT_EQ(w.bodyName(d.obstacle.b), "cube");
  EXPECT_NEAR(d.obstacle.point_a.x(), x + 0.15, 1e-6);
  EXPECT_NEAR(d.obstacle.point_b.x(), x + 0.9, 1e-6);
  EXPECT_NEAR((d.obstacle.point_a - d.obstacle.point_b).norm(), 0.75, 1e-6);
  EXPECT_TRUE(std::isinf(d.robot_robot.distance));  // one robot
  // Self (this scene allows no pairs beyond the adjacent ones): the mast beside its girder,
  // 0.25 - 0.075 = 0.175 (nearer than mast bottom over antenna top, 0.2).
  EXPECT_NEAR(d.self.distance, 0.175, 1e-6);
  EXPECT_EQ(w.bodyName(d.self.a), "g/bridge");
  EXPECT_EQ(w.bodyName(d.self.b), "g/mast");
  EXPECT_TRUE(w.collide(gantryQ(x, y, z)).valid());
}

TEST(CollisionWorld, BoxDistanceByHandRotatedAntenna) {
  // Yaw 45°: the antenna's corner points at the cube: distance 1 - 0.15 sqrt(2) - 0.1.
  const double x = 2.0, y = 1.0, z = 0.4;
  const Scene s = oneGantryAndCube(Eigen::Vector3d(x + 1.0, y, 1.825 - z));
  CollisionWorld w(s);
  const DistanceResult d = w.distance(gantryQ(x, y, z, 0, 0, M_PI / 4));
  EXPECT_NEAR(d.obstacle.distance, 1.0 - 0.15 * std::sqrt(2.0) - 0.1, 1e-5);
  EXPECT_EQ(w.bodyName(d.obstacle.a), "g/antenna");
  EXPECT_NEAR(d.obstacle.point_a.x(), x + 0.15 * std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(d.obstacle.point_a.y(), y, 1e-5);
}

TEST(CollisionWorld, CubeTouchingAntennaCollides) {
  const double x = 2.0, y = 1.0, z = 0.4;
  const Scene s = oneGantryAndCube(Eigen::Vector3d(x + 0.2, y, 1.825 - z));  // overlaps by 0.05
  CollisionWorld w(s);
  const CollisionResult c = w.collide(gantryQ(x, y, z));
  EXPECT_TRUE(c.in_collision);
  EXPECT_FALSE(c.safety_violation);  // obstacles are not subject to the robot safety distance
  EXPECT_EQ(w.bodyName(c.first_a), "g/antenna");
  EXPECT_EQ(w.bodyName(c.first_b), "cube");
  EXPECT_DOUBLE_EQ(w.distance(gantryQ(x, y, z)).obstacle.distance, 0.0);
  // Moving the gantry 1 m away frees it.
  EXPECT_TRUE(w.collide(gantryQ(x - 1.0, y, z)).valid());
  // Asking without obstacles ignores it.
  CollisionRequest no_obstacles;
  no_obstacles.obstacles = false;
  EXPECT_TRUE(w.collide(gantryQ(x, y, z), no_obstacles).valid());
}

TEST(CollisionWorld, SelfCollisionMastAntenna) {
  // Roll 90° lays the antenna horizontal, its near face 0.1 m from the wrist axis and spanning
  // heights -0.15..0.15 about the wrist centre; pitch -45° then turns it towards the mast's
  // corner, which lies 0.075 sqrt(2) = 0.106 m out at heights from 0.1 up: a 6 mm overlap.
  const Scene s = oneGantryAndCube(Eigen::Vector3d(8, 4, 0.2));
  CollisionWorld w(s);
  const Eigen::VectorXd bent = gantryQ(2, 1, 0.4, M_PI / 2, -M_PI / 4, 0);
  const CollisionResult c = w.collide(bent);
  EXPECT_TRUE(c.in_collision);
  EXPECT_EQ(w.bodyName(c.first_a), "g/mast");
  EXPECT_EQ(w.bodyName(c.first_b), "g/antenna");
  EXPECT_DOUBLE_EQ(w.distance(bent).self.distance, 0.0);
  // With pitch 0 the near face is square to the mast's side: 0.1 - 0.075 = 0.025 m clearance.
  const Eigen::VectorXd square = gantryQ(2, 1, 0.4, M_PI / 2, 0, 0);
  EXPECT_TRUE(w.collide(square).valid());
  EXPECT_NEAR(w.distance(square).self.distance, 0.025, 1e-6);
  CollisionRequest no_self;
  no_self.self_collision = false;
  EXPECT_TRUE(w.collide(bent, no_self).valid());
}

TEST(CollisionWorld, AdjacentLinksCheckedWhenAsked) {
  // With allow_adjacent_links: false the carriage, which rides on its girder, always collides
  // (and the mast, which slides through the carriage).
  const std::string yaml =
      "units: SI\nrobots:\n  - name: g\n    urdf: robots/gantry.urdf\n"
      "    acceleration_limits: 1\n    allow_adjacent_links: false\n";
  const Scene s = Scene::fromString(yaml, "adjacent.yaml", sourcePath("environments"));
  EXPECT_TRUE(s.allowedPairs().empty());
  CollisionWorld w(s);
  const CollisionResult c = w.collide(gantryQ(2, 1, 0.4));
  EXPECT_TRUE(c.in_collision);
  EXPECT_EQ(w.bodyName(c.first_a), "g/bridge");
  EXPECT_EQ(w.bodyName(c.first_b), "g/carriage");
}

class SandPoolWorld : public ::testing::Test {
 protected:
  SandPoolWorld() : scene_(Scene::fromFile(sourcePath("environments/sand_pool.yaml"))), world_(scene_) {}
  /// Composite vector from transmitter tool (X, Y) and receiver tool (X, Y), world metres,
  /// with masts at the given strokes and wrists at zero.
  Eigen::VectorXd q(double tx, double ty, double tz, double rx, double ry, double rz) const {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(12);
    v.head(3) << tx - 0.5, ty - 0.5, tz;
    v.segment(6, 3) << ry - 0.5, 9.5 - rx, rz;
    return v;
  }
  Scene scene_;
  CollisionWorld world_;
};

TEST_F(SandPoolWorld, TipsWhereTheSceneSaysTheyAre) {
  world_.setConfiguration(q(5, 3, 1.0, 7, 1, 0.5));
  EXPECT_TRUE(matrixNear(world_.tipPose(0).translation(), Eigen::Vector3d(5, 3, 0.65), 1e-12));
  EXPECT_TRUE(matrixNear(world_.tipPose(1).translation(), Eigen::Vector3d(7, 1, 0.65), 1e-12));
  EXPECT_TRUE(matrixNear(world_.linkPose(1, 1).translation(), Eigen::Vector3d(7, 1, 1.95), 1e-12));  // carriage
}

TEST_F(SandPoolWorld, RobotDistanceByHand) {
  // Tools 2 m apart along x, both at 1.15 m: the transmitter's lowered antenna (y in [2.85, 3.15],
  // z in [1.15, 1.5]) beside the receiver's girder (0.3 m south of the receiver's tool: y in
  // [2.6, 2.8], z in [1.30, 1.45]) is the nearest pair, 0.05 m apart horizontally.
  const DistanceResult d = world_.distance(q(5, 3, 0.5, 7, 3, 0.0));
  EXPECT_NEAR(d.robot_robot.distance, 0.05, 1e-9);
  EXPECT_EQ(world_.bodyName(d.robot_robot.a), "transmitter/antenna");
  EXPECT_EQ(world_.bodyName(d.robot_robot.b), "receiver/bridge");
  EXPECT_NEAR(d.robot_robot.point_a.y(), 2.85, 1e-9);
  EXPECT_NEAR(d.robot_robot.point_b.y(), 2.8, 1e-9);
  // The receiver's girder 0.1 m over the short walls it rides on (antennas 0.65 m above the sand).
  EXPECT_NEAR(d.obstacle.distance, 0.1, 1e-9);
  EXPECT_NEAR(d.minimum(), std::min({d.robot_robot.distance, d.self.distance, d.obstacle.distance}), 0.0);
}

TEST_F(SandPoolWorld, ObviousCollisions) {
  // Both tools at the same spot: the robots collide.
  CollisionResult c = world_.collide(q(7, 3, 0.5, 7, 3, 0.0));
  EXPECT_TRUE(c.in_collision);
  EXPECT_TRUE(c.safety_violation);
  EXPECT_NE(c.first_a.robot, c.first_b.robot);
  // Receiver's mast fully down: its antenna (bottom at 0.15) is in the sand.
  c = world_.collide(q(2, 2, 0.0, 7, 3, 1.0));
  EXPECT_TRUE(c.in_collision);
  EXPECT_EQ(world_.bodyName(c.first_a), "receiver/antenna");
  EXPECT_EQ(world_.bodyName(c.first_b), "sand");
  // Far apart, above the sand: free, with clearance.
  c = world_.collide(q(2, 2, 1.0, 8, 5, 0.5));
  EXPECT_TRUE(c.valid());
  EXPECT_FALSE(c.in_collision);
  const DistanceResult d = world_.distance(q(2, 2, 1.0, 8, 5, 0.5));
  EXPECT_NEAR(d.obstacle.distance, 0.1, 1e-9);  // the receiver's girder over the walls
  EXPECT_GT(d.robot_robot.distance, 1.0);       // the receiver's girder spans the pool
}

TEST_F(SandPoolWorld, SafetyDistanceViolation) {
  // Antennas side by side along x with a 0.05 m gap (centres 0.35 apart), different heights
  // so that nothing else is closer: gap < safety distance 0.1 but no contact.
  // Transmitter tool at z = 1.65 - 0.5 = 1.15, receiver tool at 1.15 - 0.0 = 1.15.
  const Eigen::VectorXd v = q(5.0, 3.0, 0.5, 5.35, 3.0, 0.0);
  const DistanceResult d = world_.distance(v);
  EXPECT_GT(d.robot_robot.distance, 0.0);
  EXPECT_LT(d.robot_robot.distance, scene_.safetyDistance());
  const CollisionResult strict = world_.collide(v);
  EXPECT_FALSE(strict.in_collision);
  EXPECT_TRUE(strict.safety_violation);
  EXPECT_FALSE(strict.valid());
  CollisionRequest contact_only;
  contact_only.enforce_safety_distance = false;
  EXPECT_TRUE(world_.collide(v, contact_only).valid());
}

TEST_F(SandPoolWorld, DistanceAgreesWithCollideOnRandomStates) {
  std::mt19937 rng(7);
  const Eigen::VectorXd lo = scene_.compositeLower(), hi = scene_.compositeUpper();
  CollisionRequest contact_only;
  contact_only.enforce_safety_distance = false;
  int colliding = 0;
  for (int k = 0; k < 400; ++k) {
    Eigen::VectorXd v(12);
    for (int i = 0; i < 12; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    const CollisionResult c = world_.collide(v, contact_only);
    const DistanceResult d = world_.distance(v);
    colliding += c.in_collision;
    EXPECT_EQ(c.in_collision, d.minimum() <= 1e-9) << "state " << k << " min distance " << d.minimum();
    // Nearest points lie the reported distance apart.
    if (d.robot_robot.distance > 0 && std::isfinite(d.robot_robot.distance)) {
      EXPECT_NEAR((d.robot_robot.point_a - d.robot_robot.point_b).norm(), d.robot_robot.distance, 1e-6);
    }
    // A capped query never reports less than the truth.
    DistanceRequest capped;
    capped.cap = 0.3;
    const DistanceResult dc = world_.distance(v, capped);
    if (dc.obstacle.exact) {
      EXPECT_NEAR(dc.obstacle.distance, d.obstacle.distance, 1e-9);
    } else {
      EXPECT_GE(dc.obstacle.distance, 0.3);
      EXPECT_LE(dc.obstacle.distance, d.obstacle.distance + 1e-9);
    }
  }
  EXPECT_GT(colliding, 20);  // the sample covers both outcomes
  EXPECT_LT(colliding, 380);
}

TEST_F(SandPoolWorld, CopiesAreIndependent) {
  CollisionWorld copy = world_;
  copy.setConfiguration(q(2, 2, 1.0, 8, 5, 0.5));
  world_.setConfiguration(q(7, 3, 0.5, 7, 3, 0.0));
  EXPECT_NEAR(copy.tipPose(0).translation().x(), 2.0, 1e-12);
  EXPECT_NEAR(world_.tipPose(0).translation().x(), 7.0, 1e-12);
  EXPECT_TRUE(copy.collide(q(2, 2, 1.0, 8, 5, 0.5)).valid());
}

TEST_F(SandPoolWorld, LinkOriginRadius) {
  // Mast box 0.15 x 0.15 x 1.6 centred 0.9 above its frame: farthest corner at
  // sqrt(1.7^2 + 2 * 0.075^2); antenna 0.3 x 0.3 x 0.35 centred on its frame.
  EXPECT_NEAR(world_.linkOriginRadius(0, 2), std::sqrt(1.7 * 1.7 + 2 * 0.075 * 0.075), 1e-12);
  EXPECT_NEAR(world_.linkOriginRadius(1, 4), 0.5 * std::sqrt(0.09 + 0.09 + 0.35 * 0.35), 1e-12);
  EXPECT_THROW(world_.linkOriginRadius(2, 0), Error);
}

TEST_F(SandPoolWorld, PairCounts) {
  // Shapes: transmitter 5 (bridge, carriage, mast, wrist, antenna), receiver 6 (its carriage is
  // a shoe and a mast guide).
  EXPECT_EQ(world_.robotRobotPairCount(), 30);  // 5 x 6 shapes
  // Transmitter: carriage-wrist, carriage-antenna, mast-antenna; receiver: the same with two
  // carriage shapes, and bridge-antenna.
  EXPECT_EQ(world_.selfPairCount(), 9);
  EXPECT_EQ(world_.obstaclePairCount(), 55);  // 11 shapes x 5 obstacles
}

TEST_F(SandPoolWorld, WrongSizeThrows) {
  EXPECT_THROW(world_.collide(Eigen::VectorXd::Zero(6)), Error);
  EXPECT_THROW(world_.distance(Eigen::VectorXd::Zero(13)), Error);
}

TEST_F(SandPoolWorld, MaskExcludingARobotRemovesItsCollisions) {
  // Both tools at one spot: robot-robot contact, each robot alone is free.
  const Eigen::VectorXd same_spot = q(7, 3, 0.5, 7, 3, 0.0);
  CollisionRequest only_tx, only_rx;
  only_tx.robots = 0b01;
  only_rx.robots = 0b10;
  EXPECT_FALSE(world_.collide(same_spot).valid());
  EXPECT_TRUE(world_.collide(same_spot, only_tx).valid());
  EXPECT_TRUE(world_.collide(same_spot, only_rx).valid());
  DistanceRequest dist_tx;
  dist_tx.robots = 0b01;
  const DistanceResult d_tx = world_.distance(same_spot, dist_tx);
  EXPECT_TRUE(std::isinf(d_tx.robot_robot.distance));
  EXPECT_EQ(d_tx.obstacle.a.robot, 0);
  EXPECT_EQ(d_tx.self.a.robot, 0);
  EXPECT_NEAR(d_tx.obstacle.distance, 0.65, 1e-9);  // the transmitter's antenna over the sand
  // The receiver's antenna in the sand: only a query with the receiver sees it.
  const Eigen::VectorXd in_sand = q(2, 2, 0.0, 7, 3, 1.0);
  EXPECT_TRUE(world_.collide(in_sand, only_tx).valid());
  const CollisionResult c = world_.collide(in_sand, only_rx);
  EXPECT_TRUE(c.in_collision);
  EXPECT_EQ(world_.bodyName(c.first_a), "receiver/antenna");
  EXPECT_EQ(world_.bodyName(c.first_b), "sand");
  // Safety distance: antennas 0.05 m apart violate it only when both robots take part.
  const Eigen::VectorXd close = q(5.0, 3.0, 0.5, 5.35, 3.0, 0.0);
  EXPECT_TRUE(world_.collide(close).safety_violation);
  EXPECT_TRUE(world_.collide(close, only_tx).valid());
  // A self collision of the transmitter (its antenna tilted into its mast) disappears without it.
  CollisionRequest self_only;
  self_only.robot_robot = self_only.obstacles = false;
  std::mt19937 rng(3);
  const Eigen::VectorXd lo = scene_.compositeLower(), hi = scene_.compositeUpper();
  int found = 0;
  for (int k = 0; k < 2000 && found < 5; ++k) {
    Eigen::VectorXd v(12);
    for (int i = 0; i < 12; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    v.segment(6, 6) = q(2, 2, 0.5, 8, 5, 0.5).segment(6, 6);  // the receiver upright, free
    const CollisionResult full = world_.collide(v, self_only);
    if (!full.in_collision) continue;
    ++found;
    EXPECT_EQ(full.first_a.robot, 0);
    EXPECT_EQ(full.first_b.robot, 0);
    CollisionRequest rx_self = self_only;
    rx_self.robots = 0b10;
    EXPECT_TRUE(world_.collide(v, rx_self).valid());
  }
  EXPECT_EQ(found, 5);
  // The empty mask checks nothing.
  CollisionRequest none;
  none.robots = 0;
  EXPECT_TRUE(world_.collide(same_spot, none).valid());
  DistanceRequest dist_none;
  dist_none.robots = 0;
  EXPECT_TRUE(std::isinf(world_.distance(same_spot, dist_none).minimum()));
}

TEST_F(SandPoolWorld, RobotOutsideTheMaskIsNotPosed) {
  // The receiver's joints are NaN / far out of bounds: with it masked out, the answers equal
  // those with any valid receiver values, and the receiver keeps its last pose.
  std::mt19937 rng(5);
  const Eigen::VectorXd lo = scene_.compositeLower(), hi = scene_.compositeUpper();
  CollisionRequest cr;
  cr.robots = 0b01;
  DistanceRequest dr;
  dr.robots = 0b01;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd v(12);
    for (int i = 0; i < 12; ++i) v[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    world_.setConfiguration(v);
    const Eigen::Isometry3d receiver_tip = world_.tipPose(1);
    const CollisionResult c_ref = world_.collide(v, cr);
    const DistanceResult d_ref = world_.distance(v, dr);
    Eigen::VectorXd garbage = v;
    garbage.segment(6, 6).setConstant(k % 2 ? std::numeric_limits<double>::quiet_NaN() : 1e9);
    const CollisionResult c = world_.collide(garbage, cr);
    const DistanceResult d = world_.distance(garbage, dr);
    EXPECT_EQ(c.in_collision, c_ref.in_collision) << "state " << k;
    EXPECT_EQ(c.safety_violation, c_ref.safety_violation) << "state " << k;
    EXPECT_EQ(d.obstacle.distance, d_ref.obstacle.distance) << "state " << k;
    EXPECT_EQ(d.self.distance, d_ref.self.distance) << "state " << k;
    EXPECT_TRUE(std::isinf(d.robot_robot.distance));
    EXPECT_TRUE(matrixNear(world_.tipPose(1).translation(), receiver_tip.translation(), 0.0)) << "state " << k;
    EXPECT_NEAR(world_.linkPose(0, 0).translation().x(), v[0] + 0.5, 1e-12);  // the transmitter's carriage
  }
}

/// The shapes' poses the queries use (the world's own posing) against kinematics::forwardKinematics
/// (through linkPose) times the shape's origin, on random configurations of every shipped scene.
TEST(CollisionWorldPosing, ShapePosesAgreeWithForwardKinematics) {
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml",
                           "environments/thesis_robots.yaml", "environments/portal_cell.yaml"}) {
    SCOPED_TRACE(file);
    const Scene s = Scene::fromFile(sourcePath(file));
    CollisionWorld w(s);
    std::mt19937 rng(31);
    const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
    int shapes = 0;
    for (int k = 0; k < 300; ++k) {
      Eigen::VectorXd q(s.totalDof());
      for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      // Alternate the queries that pose the world.
      if (k % 3 == 0) w.collide(q);
      if (k % 3 == 1) w.distance(q);
      if (k % 3 == 2) w.setConfiguration(q);
      for (int r = 0; r < s.robotCount(); ++r) {
        for (int l = 0; l < static_cast<int>(s.robots()[r].links.size()); ++l) {
          const auto& link_shapes = s.robots()[r].links[l].shapes;
          for (int c = 0; c < static_cast<int>(link_shapes.size()); ++c) {
            const Eigen::Isometry3d expected = w.linkPose(r, l) * link_shapes[c].origin;
            EXPECT_TRUE(matrixNear(w.shapePose(r, l, c).matrix(), expected.matrix(), 1e-12))
                << "state " << k << " robot " << r << " link " << l;
            ++shapes;
          }
        }
      }
    }
    EXPECT_GT(shapes, 300);
  }
  const Scene s = Scene::fromFile(sourcePath("environments/sand_pool.yaml"));
  const CollisionWorld w(s);
  EXPECT_THROW(w.shapePose(0, 0, 1), Error);  // the carriage has one shape
  EXPECT_THROW(w.shapePose(2, 0, 0), Error);
}

/// A world queried along a sequence in which robots often keep their joint values (a robot that
/// waits; its shapes are then not posed again) answers every query exactly as a world of the
/// same model posed from scratch at that state; its link and tip poses are those of
/// kinematics::forwardKinematics.
TEST(CollisionWorldPosing, RobotsThatKeepTheirJointValuesAnswerAsIfPosedAnew) {
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml",
                           "environments/thesis_robots.yaml", "environments/gantry_row_4.yaml"}) {
    SCOPED_TRACE(file);
    const Scene s = Scene::fromFile(sourcePath(file));
    CollisionWorld w(s);
    std::mt19937 rng(5);
    const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(s.totalDof());
    int kept = 0;
    for (int k = 0; k < 200; ++k) {
      // Each robot keeps its joint values, changes one of them, or changes all, a third of the
      // time each (every robot changes all in state 0).
      for (int r = 0; r < s.robotCount(); ++r) {
        const scene::Robot& robot = s.robots()[r];
        const int what = k == 0 ? 2 : std::uniform_int_distribution<int>(0, 2)(rng);
        if (what == 0) {
          ++kept;
          continue;
        }
        const int one = robot.offset + std::uniform_int_distribution<int>(0, robot.dof() - 1)(rng);
        for (int i = robot.offset; i < robot.offset + robot.dof(); ++i)
          if (what == 2 || i == one) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      }
      CollisionWorld fresh(w.model());
      if (k % 2 == 0) {
        const CollisionResult a = w.collide(q), b = fresh.collide(q);
        EXPECT_EQ(a.in_collision, b.in_collision) << "state " << k;
        EXPECT_EQ(a.safety_violation, b.safety_violation) << "state " << k;
        EXPECT_EQ(w.bodyName(a.first_a), fresh.bodyName(b.first_a)) << "state " << k;
        EXPECT_EQ(w.bodyName(a.first_b), fresh.bodyName(b.first_b)) << "state " << k;
      } else {
        const DistanceResult a = w.distance(q), b = fresh.distance(q);
        for (const auto& [x, y] :
             {std::pair{a.robot_robot, b.robot_robot}, std::pair{a.self, b.self}, std::pair{a.obstacle, b.obstacle}}) {
          EXPECT_EQ(x.distance, y.distance) << "state " << k;
          EXPECT_TRUE(matrixNear(x.point_a, y.point_a, 0.0)) << "state " << k;
          EXPECT_TRUE(matrixNear(x.point_b, y.point_b, 0.0)) << "state " << k;
        }
      }
      for (int r = 0; r < s.robotCount(); ++r) {
        const scene::Robot& robot = s.robots()[r];
        const kinematics::ForwardKinematicsResult fk =
            kinematics::forwardKinematics(robot.chain, q.segment(robot.offset, robot.dof()));
        EXPECT_TRUE(matrixNear(w.tipPose(r).matrix(), (robot.base * fk.tip_pose).matrix(), 0.0)) << "state " << k;
        for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
          EXPECT_TRUE(matrixNear(w.linkPose(r, l).matrix(),
                                 (robot.base * fk.link_poses[robot.links[l].chain_link]).matrix(), 0.0))
              << "state " << k << " robot " << r << " link " << l;
          for (int c = 0; c < static_cast<int>(robot.links[l].shapes.size()); ++c) {
            EXPECT_TRUE(matrixNear(w.shapePose(r, l, c).matrix(), fresh.shapePose(r, l, c).matrix(), 0.0))
                << "state " << k << " robot " << r << " link " << l;
          }
        }
      }
    }
    EXPECT_GT(kept, 50);
  }
}

TEST(CollisionWorldRobotMask, MoreThan64RobotsAreRefused) {
  std::string yaml = "units: SI\nrobots:\n";
  for (int r = 0; r < 65; ++r) {
    yaml += "  - name: g" + std::to_string(r) + "\n    urdf: robots/gantry.urdf\n    acceleration_limits: 1\n" +
            "    base: {xyz: [" + std::to_string(20.0 * r) + ", 0, 0]}\n";
  }
  const Scene s = Scene::fromString(yaml, "many.yaml", sourcePath("environments"));
  try {
    CollisionWorld w(s);
    FAIL() << "65 robots accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("many.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("65"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace multiarm::collision
