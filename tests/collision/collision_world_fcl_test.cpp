// CollisionWorld against plain FCL (fcl::distance with both GJK solvers, fcl::collide) over every
// non-allowed pair, no broad phase: the shipped scenes, cylinders, spheres and tilted boxes, and
// every robot mask of the three-gantry scene.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "support/test_support.hpp"

namespace multiarm::collision {
namespace {

using scene::Scene;
using test::sourcePath;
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

}  // namespace
}  // namespace multiarm::collision
