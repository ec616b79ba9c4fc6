// The motion bound is an upper bound: no corner of any collision box moves further, and no
// minimum distance changes faster, than it says, on seeded random segments of the shipped scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace multiarm::planning::certification {
namespace {

using multiarm::test::sandPool;

Eigen::VectorXd randomWithin(const scene::Scene& scene, std::mt19937& rng) {
  const Eigen::VectorXd lo = scene.compositeLower(), hi = scene.compositeUpper();
  Eigen::VectorXd q(lo.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return q;
}

/// World positions of the corners of every collision box of robot r at the world's last pose.
std::vector<Eigen::Vector3d> corners(const collision::CollisionWorld& world, int r) {
  std::vector<Eigen::Vector3d> out;
  const scene::Robot& robot = world.scene().robots()[r];
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
    for (const scene::CollisionShape& s : robot.links[l].shapes) {
      if (s.shape.kind != scene::ShapeKind::Box) continue;
      const Eigen::Vector3d h = s.shape.halfExtents();
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d local((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(), (c & 4 ? 1 : -1) * h.z());
        out.push_back(world.linkPose(r, l) * (s.origin * local));
      }
    }
  }
  return out;
}

TEST(MotionBound, BoundsCornerDisplacementAndDistanceChange) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  std::mt19937 rng(11);
  int distance_checks = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd qa = randomWithin(scene, rng);
    // Short and long segments alike: the bound is linear in |Δq| for a fixed lever arm.
    const double scale = k % 2 ? 1.0 : 0.02;
    const Eigen::VectorXd qb = qa + scale * (randomWithin(scene, rng) - qa);
    const MotionBoundResult bound = motionBound(scene, qa, qb);
    world.setConfiguration(qa);
    std::vector<std::vector<Eigen::Vector3d>> start(scene.robotCount());
    for (int r = 0; r < scene.robotCount(); ++r) start[r] = corners(world, r);
    const collision::DistanceResult d0 = world.distance(qa);
    for (int i = 1; i <= 20; ++i) {
      const double s = i / 20.0;
      const Eigen::VectorXd q = qa + s * (qb - qa);
      world.setConfiguration(q);
      for (int r = 0; r < scene.robotCount(); ++r) {
        const auto now = corners(world, r);
        for (std::size_t c = 0; c < now.size(); ++c) {
          ASSERT_LE((now[c] - start[r][c]).norm(), bound.robot[r] * s + 1e-12) << "segment " << k << " robot " << r;
        }
      }
      if (i % 5 == 0) {
        const collision::DistanceResult d = world.distance(q);
        ++distance_checks;
        EXPECT_LE(std::abs(d.robot_robot.distance - d0.robot_robot.distance), bound.robot_robot * s + 1e-9);
        EXPECT_LE(std::abs(d.obstacle.distance - d0.obstacle.distance), bound.obstacle * s + 1e-9);
        if (std::isfinite(d.self.distance) && std::isfinite(d0.self.distance)) {
          EXPECT_LE(std::abs(d.self.distance - d0.self.distance), bound.self_max * s + 1e-9);
        }
      }
    }
    EXPECT_DOUBLE_EQ(bound.robot_robot, bound.robot[0] + bound.robot[1]);
    EXPECT_DOUBLE_EQ(bound.obstacle, std::max(bound.robot[0], bound.robot[1]));
  }
  EXPECT_EQ(distance_checks, 800);
}

TEST(MotionBound, RobotPairBoundTakesTheTranslationsAsVectors) {
  // No corner of the transmitter moves relative to any corner of the receiver by more than the
  // pair bound (so no distance between the robots changes by more), and it never exceeds the
  // sum of both robots' bounds.
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  std::mt19937 rng(17);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd qa = randomWithin(scene, rng);
    const double scale = k % 2 ? 1.0 : 0.05;
    Eigen::VectorXd qb = qa + scale * (randomWithin(scene, rng) - qa);
    if (k % 4 == 3) qb.segment(3, 3) = qa.segment(3, 3);  // wrists still: translations only
    const double pair = robotRobotMotionBound(scene, qa, qb);
    EXPECT_LE(pair, motionBound(scene, qa, qb).robot_robot + 1e-12) << "segment " << k;
    world.setConfiguration(qa);
    const auto start0 = corners(world, 0), start1 = corners(world, 1);
    const double d0 = world.distance(qa).robot_robot.distance;
    for (int i = 1; i <= 10; ++i) {
      const double s = i / 10.0;
      const Eigen::VectorXd q = qa + s * (qb - qa);
      world.setConfiguration(q);
      const auto now0 = corners(world, 0), now1 = corners(world, 1);
      for (std::size_t a = 0; a < now0.size(); ++a) {
        for (std::size_t b = 0; b < now1.size(); ++b) {
          ASSERT_LE(((now0[a] - now1[b]) - (start0[a] - start1[b])).norm(), pair * s + 1e-12) << "segment " << k;
        }
      }
      EXPECT_LE(std::abs(world.distance(q).robot_robot.distance - d0), pair * s + 1e-9) << "segment " << k;
    }
  }
  // The transmitter's x and the receiver's -y both run along world +x: moving both by 0.5 m
  // moves the receiver's carriage and what hangs from it along with the whole transmitter; only
  // the receiver's girder, which its y axis does not carry, moves relative to the transmitter:
  // 0.5 m, where the sum of the robots' bounds says 1 m.
  Eigen::VectorXd qa = scene.problem("crossing").start, qb = qa;
  qb[0] += 0.5;
  qb[7] -= 0.5;
  EXPECT_NEAR(robotRobotMotionBound(scene, qa, qb), 0.5, 1e-12);
  EXPECT_NEAR(motionBound(scene, qa, qb).robot_robot, 1.0, 1e-12);
  EXPECT_THROW(robotRobotMotionBound(scene, qa, Eigen::VectorXd::Zero(11)), Error);
}

TEST(MotionBound, RobotPairsOfThreeArms) {
  const scene::Scene scene = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  ASSERT_EQ(scene.robotCount(), 3);
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd qa = randomWithin(scene, rng), qb = randomWithin(scene, rng);
    const MotionBoundResult b = motionBound(scene, qa, qb);
    std::vector<double> m = b.robot;
    std::sort(m.begin(), m.end());
    EXPECT_DOUBLE_EQ(b.robot_robot, m[1] + m[2]);  // the two fastest robots bound every pair
    EXPECT_DOUBLE_EQ(b.obstacle, m[2]);
  }
}

TEST(MotionBound, PrismaticStepMovesPointsOneToOne) {
  const scene::Scene& scene = sandPool();
  const scene::Robot& tx = scene.robots()[0];
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(6), qb = qa;
  qa << 1.0, 2.0, 0.5, 0.0, 0.0, 0.0;
  qb = qa;
  qb[0] += 0.3;  // bridge along x
  qb[2] -= 0.4;  // mast up
  // x, y, z are orthogonal axes of one frame: every point moves by exactly (0.3² + 0.4²)^½.
  EXPECT_NEAR(robotMotionBound(tx, qa, qb), 0.5, 1e-12);
}

TEST(MotionBound, WristLeverArmCoversTheAntenna) {
  const scene::Scene& scene = sandPool();
  const scene::Robot& tx = scene.robots()[0];
  Eigen::VectorXd qa = Eigen::VectorXd::Zero(6);
  qa << 1.0, 2.0, 0.5, 0.0, 0.0, 0.0;
  Eigen::VectorXd qb = qa;
  qb[4] = 0.1;  // wrist pitch by 0.1 rad
  // The antenna box (0.3 × 0.3 × 0.35) hangs with its centre 0.275 m below the wrist: its far
  // corners are sqrt(0.15² + 0.15² + 0.45²) = 0.497 m from the wrist centre; the mast box reaches
  // 1.7 m above it. The bound is the lever arm times 0.1 rad, at least the antenna corner's arc.
  const double bound = robotMotionBound(tx, qa, qb);
  EXPECT_GE(bound, 0.1 * std::sqrt(0.15 * 0.15 + 0.15 * 0.15 + 0.45 * 0.45));
  EXPECT_LE(bound, 0.1 * 2.0);  // and not absurdly larger than the link sizes allow
  // A delta without endpoints uses the limit extents: never smaller.
  EXPECT_GE(robotMotionBoundForDelta(tx, (qb - qa).cwiseAbs()), bound - 1e-15);
  EXPECT_THROW(robotMotionBound(tx, qa, Eigen::VectorXd::Zero(5)), Error);
  EXPECT_THROW(motionBound(scene, qa, qb), Error);  // robot vectors where composite ones are needed
}

TEST(MotionBound, SegmentBoundUsesTheDistanceFromTheOwnJointsAxis) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  Eigen::VectorXd qa = scene.problem("crossing").start, qb = qa;
  qb[5] += 0.5;  // transmitter wrist yaw: turns the wrist box and the antenna about the vertical
  const MotionBoundResult b = motionBound(scene, qa, qb);
  // The antenna's corners are sqrt(0.15² + 0.15²) = 0.212 m from the yaw axis (0.497 m from
  // the wrist centre, which the plain bound's 0.275 + 0.275 m lever exceeds): an arc of
  // 0.5 × 0.212 m, a bound that tight and far below the plain one.
  EXPECT_NEAR(b.robot[0], 0.5 * std::sqrt(0.15 * 0.15 + 0.15 * 0.15), 1e-9);
  EXPECT_LT(b.robot[0], 0.5 * robotMotionBound(scene.robots()[0], qa.head(6), qb.head(6)));
  // Still a bound: no corner moves further at any point of the segment.
  world.setConfiguration(qa);
  const auto start = corners(world, 0);
  double furthest = 0.0;
  for (int i = 1; i <= 50; ++i) {
    world.setConfiguration(qa + (i / 50.0) * (qb - qa));
    const auto now = corners(world, 0);
    for (std::size_t c = 0; c < now.size(); ++c) {
      furthest = std::max(furthest, (now[c] - start[c]).norm() / (i / 50.0));
    }
  }
  EXPECT_LE(furthest, b.robot[0] + 1e-12);
  EXPECT_GT(furthest, 0.9 * b.robot[0]);  // the chord of the far corners: the bound is tight
  // The robot pair's share is the relative bound of the one pair.
  ASSERT_EQ(b.robot_pair_relative.size(), 4u);
  EXPECT_EQ(b.robot_pair_relative[1], b.robot_robot_relative);
  EXPECT_EQ(b.robot_pair_relative[2], b.robot_robot_relative);
  EXPECT_EQ(b.robot_pair_relative[0], 0.0);
}

TEST(MotionBound, SegmentBoundTakesOrthogonalWristAxesTogether) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  Eigen::VectorXd qa = scene.problem("crossing").start, qb = qa;
  qb[3] += 0.3;  // transmitter wrist roll and pitch: orthogonal axes through the wrist centre
  qb[4] += 0.3;
  const MotionBoundResult b = motionBound(scene, qa, qb);
  // Angular speed (0.3² + 0.3²)^½ rad per segment (not 0.6) times the antenna's far corners'
  // 0.497 m from the wrist centre.
  const double corner = std::sqrt(0.15 * 0.15 + 0.15 * 0.15 + 0.45 * 0.45);
  EXPECT_NEAR(b.robot[0], std::hypot(0.3, 0.3) * corner, 1e-9);
  world.setConfiguration(qa);
  const auto start = corners(world, 0);
  for (int i = 1; i <= 50; ++i) {
    world.setConfiguration(qa + (i / 50.0) * (qb - qa));
    const auto now = corners(world, 0);
    for (std::size_t c = 0; c < now.size(); ++c) EXPECT_LE((now[c] - start[c]).norm(), b.robot[0] * (i / 50.0) + 1e-12);
  }
}

TEST(MotionBound, RobotPairSharesOfThreeArms) {
  const scene::Scene scene = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  std::mt19937 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd qa = randomWithin(scene, rng), qb = qa + 0.1 * (randomWithin(scene, rng) - qa);
    const MotionBoundResult b = motionBound(scene, qa, qb);
    double largest = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double pair = b.robot_pair_relative[static_cast<std::size_t>(i * 3 + j)];
        EXPECT_EQ(pair, b.robot_pair_relative[static_cast<std::size_t>(j * 3 + i)]);
        if (i == j) {
          EXPECT_EQ(pair, 0.0);
          continue;
        }
        EXPECT_LE(pair, b.robot[static_cast<std::size_t>(i)] + b.robot[static_cast<std::size_t>(j)] + 1e-15);
        largest = std::max(largest, pair);
      }
    }
    EXPECT_EQ(largest, b.robot_robot_relative);
  }
}

TEST(MotionBound, SelfBoundIgnoresSharedPrismaticJoints) {
  const scene::Scene& scene = sandPool();
  Eigen::VectorXd qa = scene.problem("crossing").start, qb = qa;
  qb[0] += 1.0;  // transmitter bridge: moves all its links alike
  const MotionBoundResult b = motionBound(scene, qa, qb);
  EXPECT_NEAR(b.robot[0], 1.0, 1e-12);
  EXPECT_EQ(b.robot[1], 0.0);
  EXPECT_EQ(b.self[0], 0.0);
  EXPECT_NEAR(b.robot_robot, 1.0, 1e-12);
}

}  // namespace
}  // namespace multiarm::planning::certification
