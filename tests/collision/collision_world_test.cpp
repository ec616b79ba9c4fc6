// CollisionWorld against distances computed by hand and obvious configurations.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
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

}  // namespace
}  // namespace multiarm::collision

namespace multiarm::collision {
namespace {

/// Brute force: FCL's own distance over every non-allowed pair, no broad phase, no shortcuts.
struct BruteForce {
  double robot_robot = std::numeric_limits<double>::infinity();
  double self = std::numeric_limits<double>::infinity();
  double obstacle = std::numeric_limits<double>::infinity();
  bool contact = false;
};

std::shared_ptr<fcl::CollisionGeometryd> fclShape(const scene::Shape& s) {
  switch (s.kind) {
    case scene::ShapeKind::Box:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case scene::ShapeKind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case scene::ShapeKind::Sphere:
      return std::make_shared<fcl::Sphered>(s.radius);
  }
  return nullptr;
}

/// One non-allowed pair measured by plain FCL.
struct BrutePair {
  BodyRef a, b;
  double distance = 0.0;  // clamped at 0
  bool contact = false;
};

std::vector<BrutePair> brutePairs(const Scene& s, CollisionWorld& w, const Eigen::VectorXd& q) {
  w.setConfiguration(q);
  struct Item {
    BodyRef ref;
    std::shared_ptr<fcl::CollisionGeometryd> g;
    Eigen::Isometry3d pose;
  };
  std::vector<Item> items;
  for (int r = 0; r < s.robotCount(); ++r) {
    for (int l = 0; l < static_cast<int>(s.robots()[r].links.size()); ++l) {
      for (const auto& cs : s.robots()[r].links[l].shapes) {
        items.push_back({BodyRef{r, l, -1}, fclShape(cs.shape), w.linkPose(r, l) * cs.origin});
      }
    }
  }
  for (int o = 0; o < static_cast<int>(s.obstacles().size()); ++o) {
    items.push_back({BodyRef{-1, -1, o}, fclShape(s.obstacles()[o].shape), s.obstacles()[o].pose});
  }
  std::vector<BrutePair> out;
  // Both of FCL's GJK solvers: each stops early on some box pairs (with parallel faces or
  // edges), above the distance (GST_INDEP by up to ~0.1 m, see box_distance_test.cpp); each
  // answer is the distance of two points of the shapes, so the smaller one is kept.
  fcl::DistanceRequestd req(true), req_ccd(true);
  req.gjk_solver_type = fcl::GST_INDEP;
  req_ccd.gjk_solver_type = fcl::GST_LIBCCD;
  for (size_t i = 0; i < items.size(); ++i) {
    for (size_t j = i + 1; j < items.size(); ++j) {
      const BodyRef& a = items[i].ref;
      const BodyRef& b = items[j].ref;
      if (!a.isRobot() && !b.isRobot()) continue;
      if (a.robot == b.robot && a.link == b.link) continue;
      if (s.isAllowed(a, b)) continue;
      fcl::DistanceResultd res;
      fcl::DistanceResultd res_ccd;
      const double d =
          std::min(fcl::distance(items[i].g.get(), items[i].pose, items[j].g.get(), items[j].pose, req, res),
                   fcl::distance(items[i].g.get(), items[i].pose, items[j].g.get(), items[j].pose, req_ccd, res_ccd));
      fcl::CollisionRequestd creq;
      fcl::CollisionResultd cres;
      const bool contact =
          fcl::collide(items[i].g.get(), items[i].pose, items[j].g.get(), items[j].pose, creq, cres) > 0;
      out.push_back({a, b, contact ? 0.0 : std::max(d, 0.0), contact});
    }
  }
  return out;
}

bool inMask(std::uint64_t mask, const BodyRef& body) { return !body.isRobot() || ((mask >> body.robot) & 1u); }

/// The per-category minima over the pairs whose robots are all in the mask.
BruteForce reduce(const std::vector<BrutePair>& pairs, std::uint64_t mask = ~std::uint64_t{0}) {
  BruteForce out;
  for (const BrutePair& p : pairs) {
    if (!inMask(mask, p.a) || !inMask(mask, p.b)) continue;
    out.contact = out.contact || p.contact;
    double& slot = !p.b.isRobot() ? out.obstacle : (p.a.robot == p.b.robot ? out.self : out.robot_robot);
    slot = std::min(slot, p.distance);
  }
  return out;
}

/// Equal within 1e-6, or both +inf (no pair to measure).
bool sameDistance(double a, double b) { return (std::isinf(a) && std::isinf(b)) || std::abs(a - b) <= 1e-6; }

BruteForce bruteForce(const Scene& s, CollisionWorld& w, const Eigen::VectorXd& q) {
  return reduce(brutePairs(s, w, q));
}

TEST(CollisionWorldBruteForce, ShippedScenesMatchPlainFcl) {
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml",
                           "environments/thesis_robots.yaml", "environments/portal_cell.yaml"}) {
    SCOPED_TRACE(file);
    const Scene s = Scene::fromFile(sourcePath(file));
    CollisionWorld w(s);
    std::mt19937 rng(11);
    const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
    CollisionRequest contact_only;
    contact_only.enforce_safety_distance = false;
    for (int k = 0; k < 300; ++k) {
      Eigen::VectorXd q(s.totalDof());
      for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
      const DistanceResult d = w.distance(q);
      const BruteForce b = bruteForce(s, w, q);
      EXPECT_TRUE(sameDistance(d.robot_robot.distance, b.robot_robot))
          << "state " << k << ": " << d.robot_robot.distance << " vs " << b.robot_robot;
      EXPECT_TRUE(sameDistance(d.self.distance, b.self))
          << "state " << k << ": " << d.self.distance << " vs " << b.self;
      EXPECT_TRUE(sameDistance(d.obstacle.distance, b.obstacle))
          << "state " << k << ": " << d.obstacle.distance << " vs " << b.obstacle;
      EXPECT_EQ(w.collide(q, contact_only).in_collision, b.contact) << "state " << k;
      // The reported nearest points realise the reported distance.
      for (const PairDistance* p : {&d.robot_robot, &d.self, &d.obstacle}) {
        if (p->distance > 0 && std::isfinite(p->distance)) {
          EXPECT_NEAR((p->point_a - p->point_b).norm(), p->distance, 1e-6) << "state " << k;
        }
      }
    }
  }
}

/// Cylinders and spheres go to FCL's narrow phase (the box routines only take box pairs): one
/// gantry among a cylinder, a sphere, a tilted box, an oblong box turned by 90 degrees (still
/// axis-aligned, its world extents permuted) and the sand, against plain FCL.
TEST(CollisionWorldBruteForce, CylindersSpheresAndTiltedBoxesMatchPlainFcl) {
  const std::string yaml =
      "units: SI\nrobots:\n  - name: g\n    urdf: robots/gantry.urdf\n    acceleration_limits: 1\n"
      "obstacles:\n"
      "  - {name: post, type: cylinder, radius: 0.2, length: 1.6, pose: {xyz: [4, 2.5, 0.8]}}\n"
      "  - {name: ball, type: sphere, radius: 0.3, pose: {xyz: [2, 3.5, 1.0]}}\n"
      "  - {name: ramp, type: box, size: [1.0, 0.6, 0.3], pose: {xyz: [6, 1.5, 0.9], rpy: [0.3, 0.2, 0.5]}}\n"
      "  - {name: beam, type: box, size: [1.2, 0.3, 0.4], pose: {xyz: [7.5, 4, 1.1], rpy: [0, 0, 1.5707963267948966]}}\n"
      "  - {name: sand, type: box, size: [10, 6, 0.5], pose: {xyz: [5, 3, 0.25]}}\n";
  const Scene s = Scene::fromString(yaml, "shapes.yaml", sourcePath("environments"));
  CollisionWorld w(s);
  std::mt19937 rng(17);
  const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
  CollisionRequest contact_only;
  contact_only.enforce_safety_distance = false;
  int contacts = 0;
  int near_round = 0;  // states whose nearest obstacle is the cylinder or the sphere
  int near_beam = 0;
  for (int k = 0; k < 400; ++k) {
    Eigen::VectorXd q(s.totalDof());
    for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    // Bias the tool towards the obstacles: x and y near one of the three.
    const Eigen::Vector2d targets[4] = {{3.5, 2.0}, {1.5, 3.0}, {5.5, 1.0}, {7.0, 3.5}};
    q.head(2) = targets[k % 4] + Eigen::Vector2d(std::uniform_real_distribution<double>(-0.6, 0.6)(rng),
                                                 std::uniform_real_distribution<double>(-0.6, 0.6)(rng));
    const DistanceResult d = w.distance(q);
    const BruteForce b = bruteForce(s, w, q);
    // Pairs with the cylinder are GJK's on both sides (our world calls FCL's solver directly,
    // with its own tolerances): they agree to FCL's GJK tolerance (1e-6 relative), not better.
    EXPECT_NEAR(d.obstacle.distance, b.obstacle, 1e-5)
        << "state " << k << " nearest " << w.bodyName(d.obstacle.a) << " " << w.bodyName(d.obstacle.b);
    EXPECT_TRUE(sameDistance(d.self.distance, b.self)) << "state " << k;
    EXPECT_EQ(w.collide(q, contact_only).in_collision, b.contact) << "state " << k;
    contacts += b.contact;
    near_round += d.obstacle.b.obstacle == 0 || d.obstacle.b.obstacle == 1;
    near_beam += d.obstacle.b.obstacle == 3;
  }
  EXPECT_GT(contacts, 20);
  EXPECT_GT(near_round, 40);
  EXPECT_GT(near_beam, 20);
}

/// Every robot mask of the three-gantry scene against plain FCL restricted to the masked
/// robots' pairs: distances per category and the contact flag.
TEST(CollisionWorldRobotMask, EveryMaskMatchesPlainFclOverTheMaskedPairs) {
  const Scene s = Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  CollisionWorld w(s);
  std::mt19937 rng(23);
  const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
  CollisionRequest contact_only;
  contact_only.enforce_safety_distance = false;
  int masked_away = 0;  // states whose contact disappears under some mask
  for (int k = 0; k < 80; ++k) {
    Eigen::VectorXd q(s.totalDof());
    for (int i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
    const std::vector<BrutePair> pairs = brutePairs(s, w, q);
    const bool full_contact = reduce(pairs).contact;
    for (std::uint64_t mask = 0; mask < 8; ++mask) {
      SCOPED_TRACE("state " + std::to_string(k) + " mask " + std::to_string(mask));
      const BruteForce b = reduce(pairs, mask);
      DistanceRequest dr;
      dr.robots = mask;
      const DistanceResult d = w.distance(q, dr);
      EXPECT_TRUE(sameDistance(d.robot_robot.distance, b.robot_robot))
          << d.robot_robot.distance << " " << b.robot_robot;
      EXPECT_TRUE(sameDistance(d.self.distance, b.self)) << d.self.distance << " " << b.self;
      EXPECT_TRUE(sameDistance(d.obstacle.distance, b.obstacle)) << d.obstacle.distance << " " << b.obstacle;
      for (const PairDistance* p : {&d.robot_robot, &d.self, &d.obstacle}) {
        if (std::isfinite(p->distance)) {
          EXPECT_TRUE(inMask(mask, p->a) && inMask(mask, p->b));
        }
      }
      CollisionRequest cr = contact_only;
      cr.robots = mask;
      const CollisionResult c = w.collide(q, cr);
      EXPECT_EQ(c.in_collision, b.contact);
      if (c.in_collision) {
        EXPECT_TRUE(inMask(mask, c.first_a) && inMask(mask, c.first_b));
      }
      masked_away += full_contact && !b.contact;
      // The full (safety-enforcing) query under the mask: a violation names masked robots only.
      CollisionRequest strict;
      strict.robots = mask;
      const CollisionResult v = w.collide(q, strict);
      EXPECT_EQ(v.in_collision, b.contact);
      if (v.safety_violation) {
        EXPECT_TRUE(inMask(mask, v.first_a) && inMask(mask, v.first_b));
        EXPECT_LT(b.robot_robot, s.safetyDistance() + 1e-9);
      } else if (!v.in_collision) {
        EXPECT_GE(b.robot_robot, s.safetyDistance() - 1e-9);
      }
    }
  }
  EXPECT_GT(masked_away, 10);  // masks did take contacts away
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
