// The certified segment check never calls a colliding segment free (against a brute-force check
// at 0.1 mm of maximum point motion), accepts clearly free segments, and catches collisions that
// OMPL's discrete validator at 1 % resolution misses.
#include <gtest/gtest.h>

#include <ompl/base/ScopedState.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/certified_segment.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"
#include "multiarm/planning/ompl/certified_motion_validator.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/scenes.hpp"
#include "support/test_support.hpp"

namespace multiarm::planning::ompl {
namespace {

constexpr double kBruteForceStep = 1e-4;  // [m] of maximum point motion between brute-force samples

using multiarm::test::sandPool;

double uniform(std::mt19937& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Eigen::VectorXd randomWithin(const scene::Scene& scene, std::mt19937& rng) {
  const Eigen::VectorXd lo = scene.compositeLower(), hi = scene.compositeUpper();
  Eigen::VectorXd q(lo.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = uniform(rng, lo[i], hi[i]);
  return q;
}

/// States where something is close: samples of the problems' synchronous executions around
/// their robot–robot collisions (robots near each other, antennas near the sand), perturbed,
/// or uniform states (the receiver's antenna often in the sand, masts against walls).
class SegmentSource {
 public:
  explicit SegmentSource(collision::CollisionWorld& world) : scene_(world.scene()) {
    for (const scene::Problem& p : scene_.problems()) {
      const auto samples = collision::synchronousSamples(scene_, p, {401});
      const collision::MotionCheckResult m = collision::checkMotion(world, samples);
      if (!m.robots_collide) continue;
      for (int k = std::max(0, m.sample - 40); k < std::min<int>(samples.size(), m.sample + 40); ++k) {
        near_.push_back(samples[k]);
      }
    }
  }
  std::size_t nearCount() const { return near_.size(); }

  /// A near state, perturbed: often one where the robots collide or come close.
  Eigen::VectorXd near(std::mt19937& rng) const {
    Eigen::VectorXd q = near_[rng() % near_.size()];
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] += uniform(rng, -0.05, 0.05);
    return q.cwiseMax(scene_.compositeLower()).cwiseMin(scene_.compositeUpper());
  }

  /// A state, then a segment from it whose largest point motion is about `reach` metres.
  std::pair<Eigen::VectorXd, Eigen::VectorXd> segment(std::mt19937& rng, double reach) const {
    Eigen::VectorXd qa;
    if (rng() % 3 != 0) {
      qa = near_[rng() % near_.size()];
      for (Eigen::Index i = 0; i < qa.size(); ++i) qa[i] += uniform(rng, -0.05, 0.05);
      qa = qa.cwiseMax(scene_.compositeLower()).cwiseMin(scene_.compositeUpper());
    } else {
      qa = randomWithin(scene_, rng);
    }
    Eigen::VectorXd dir(qa.size());
    for (Eigen::Index i = 0; i < dir.size(); ++i) dir[i] = uniform(rng, -1.0, 1.0);
    const certification::MotionBoundResult unit = certification::motionBound(scene_, qa, qa + dir);
    const double m = std::max({unit.robot_robot, unit.obstacle, unit.self_max});
    return {qa, qa + dir * (reach / m)};
  }

 private:
  const scene::Scene& scene_;
  std::vector<Eigen::VectorXd> near_;
};

/// First invalid brute-force sample parameter, -1 if none: samples so dense that no point of
/// any link moves more than kBruteForceStep between two of them.
double bruteForce(collision::CollisionWorld& world, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
  // The plain bound (not the segment's tighter one under test) sets the sample spacing.
  const certification::MotionBoundResult b = certification::motionBoundForDelta(world.scene(), qb - qa);
  const double m = std::max({b.robot_robot, b.obstacle, b.self_max});
  const int n = std::max(1, static_cast<int>(std::ceil(m / kBruteForceStep)));
  for (int k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    if (!world.collide(qa + s * (qb - qa)).valid()) return s;
  }
  return -1.0;
}

/// Runs `count` seeded random short segments of a scene against the brute force; returns the
/// number of segments the brute force found colliding.
int neverCallsACollidingSegmentFree(const scene::Scene& scene, int count, unsigned seed) {
  collision::CollisionWorld world(scene);
  const SegmentSource source(world);
  EXPECT_GE(source.nearCount(), 40u);  // states around at least one robot–robot collision
  std::mt19937 rng(seed);
  int colliding = 0, free_by_brute_force = 0, certified_free = 0, misses = 0;
  for (int k = 0; k < count; ++k) {
    const auto [qa, qb] = source.segment(rng, uniform(rng, 0.005, 0.04));
    const certification::SegmentCertificationResult c = certification::certifySegment(world, qa, qb);
    const double hit = bruteForce(world, qa, qb);
    if (hit >= 0.0) {
      ++colliding;
      if (c.free()) {
        ++misses;
        ADD_FAILURE() << "segment " << k << " collides at s = " << hit << " but was certified free";
      }
    } else {
      ++free_by_brute_force;
      if (c.free()) ++certified_free;
    }
  }
  EXPECT_EQ(misses, 0);
  // Not vacuous: most free segments are certified (the rest graze within a fraction of a
  // millimetre, where the certificate rightly cannot be given).
  EXPECT_GT(certified_free, free_by_brute_force * 8 / 10) << "of " << free_by_brute_force;
  return colliding;
}

TEST(CertifiedSegment, NeverCallsACollidingSegmentFree) {
  EXPECT_GT(neverCallsACollidingSegmentFree(sandPool(), 1000, 2024), 150);
}

TEST(CertifiedSegment, NeverCallsACollidingSegmentFreeWithThreeArms) {
  const scene::Scene scene = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  EXPECT_GT(neverCallsACollidingSegmentFree(scene, 300, 77), 30);
}

/// The least margin d_c - m_c over the three distance kinds at q, with a request's limits.
double leastMargin(collision::CollisionWorld& world, const Eigen::VectorXd& q,
                   const certification::SegmentCertificationRequest& r) {
  const collision::DistanceResult d = world.distance(q);
  const double safety = r.safety_distance.value_or(world.scene().safetyDistance());
  return std::min({d.robot_robot.distance - safety - 2.0 * r.padding, d.self.distance - 2.0 * r.padding,
                   d.obstacle.distance - r.padding});
}

/// Every segment certified free keeps every limit at dense samples (no point of any link moves
/// more than kBruteForceStep between two), and every blocked one has a real violation (margin
/// below min_margin) at blocked_at. The segments start near the problems' collisions; some
/// hold one robot still (its parts are then certified by one query each while the others go
/// on); the requests vary the limits (padding, a larger safety distance). Returns the number
/// of segments certified free whose dense margin came within 5 mm of a limit.
int certifiesOnlyWhatIsFree(const scene::Scene& scene, int count, unsigned seed) {
  collision::CollisionWorld world(scene);
  const SegmentSource source(world);
  std::mt19937 rng(seed);
  certification::SegmentCertificationRequest padded, wide;
  padded.padding = 0.01;
  wide.safety_distance = scene.safetyDistance() + 0.1;
  const certification::SegmentCertificationRequest requests[] = {{}, padded, wide};
  int free = 0, blocked = 0, close = 0, blocked_inside = 0;
  for (int k = 0; k < count; ++k) {
    const auto& request = requests[k % 3];
    Eigen::VectorXd qa, qb;
    do {  // both ends within the limits (but every fifth): what is blocked is blocked between them
      const bool raw = k % 5 == 4;  // short, its ends as they come: grazing contacts
      std::tie(qa, qb) = source.segment(rng, raw ? uniform(rng, 0.005, 0.04) : uniform(rng, 0.01, 0.3));
      if (!raw && rng() % 4 != 0) {
        // Through a state that breaks a limit, growing both ways until both ends keep them.
        Eigen::VectorXd qc = source.near(rng);
        while (leastMargin(world, qc, request) >= 0.0) qc = source.near(rng);
        // Off the middle, so that covering the rest matters.
        const Eigen::VectorXd dir = qb - qa;
        const double f = uniform(rng, 0.05, 1.0);
        double t = 0.5;
        do {
          qa = qc - t * dir;
          qb = qc + f * t * dir;
          t *= 1.5;
        } while (t < 8.0 &&
                 std::min(leastMargin(world, qa, request), leastMargin(world, qb, request)) < request.min_margin);
      } else if (const int still = static_cast<int>(rng() % (scene.robotCount() + 1)) - 1; still >= 0) {
        const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(still)];
        qb.segment(robot.offset, robot.dof()) = qa.segment(robot.offset, robot.dof());
      }
    } while (k % 5 != 4 && (leastMargin(world, qa, request) < request.min_margin ||
                            leastMargin(world, qb, request) < request.min_margin));
    const certification::SegmentCertificationResult c = certification::certifySegment(world, qa, qb, request);
    if (c.free()) {
      ++free;
      // The plain bound (not the segment's tighter one under test) sets the sample spacing.
      const certification::MotionBoundResult b = certification::motionBoundForDelta(scene, qb - qa);
      const double m = std::max({b.robot_robot, b.obstacle, b.self_max});
      const int n = std::max(1, static_cast<int>(std::ceil(m / kBruteForceStep)));
      double least = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= n; ++i) {
        least = std::min(least, leastMargin(world, qa + (static_cast<double>(i) / n) * (qb - qa), request));
      }
      EXPECT_GE(least, -1e-9) << "segment " << k << " certified free but a limit is broken by " << -least << " m";
      close += least < 0.005;
    } else {
      ++blocked;
      EXPECT_GE(c.blocked_at, 0.0);
      EXPECT_LE(c.blocked_at, 1.0);
      blocked_inside += c.blocked_at < 1.0;
      EXPECT_LT(leastMargin(world, qa + c.blocked_at * (qb - qa), request), request.min_margin + 1e-9)
          << "segment " << k << " blocked at s = " << c.blocked_at << " without a violation there";
    }
  }
  // Not vacuous: both outcomes, blocks between the ends (not only by the check of the end).
  EXPECT_GT(free, count / 2);
  EXPECT_GT(blocked, count / 10);
  EXPECT_GT(blocked_inside, count / 40);
  EXPECT_LT(blocked_inside, blocked);
  return close;
}

TEST(CertifiedSegment, CertifiesOnlyWhatIsFreeDenselyChecked) {
  EXPECT_GT(certifiesOnlyWhatIsFree(sandPool(), 600, 99), 10);
}

TEST(CertifiedSegment, CertifiesOnlyWhatIsFreeDenselyCheckedWithThreeArms) {
  const scene::Scene scene = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  EXPECT_GT(certifiesOnlyWhatIsFree(scene, 240, 5), 5);
}

/// A violation only `depth` deep is still never certified: for segments near the problems'
/// collisions, the least distance of each kind over dense samples sets the padding at which
/// the deepest of them breaks its limit by `depth` (1e-5 to 2e-3 m), where a coverage that
/// stretched a certified interval beyond its radius, or skipped one, would call it free.
/// Returns the number of segments so checked.
int shallowViolationsAreCaught(const scene::Scene& scene, int count, unsigned seed) {
  collision::CollisionWorld world(scene);
  const SegmentSource source(world);
  std::mt19937 rng(seed);
  int checked = 0;
  for (int k = 0; k < count; ++k) {
    const auto [qa, qb] = source.segment(rng, uniform(rng, 0.01, 0.2));
    const certification::MotionBoundResult b = certification::motionBoundForDelta(scene, qb - qa);
    const int n = std::max(1, static_cast<int>(std::ceil(std::max({b.robot_robot, b.obstacle, b.self_max}) / 1e-4)));
    double robot = std::numeric_limits<double>::infinity(), self = robot, obstacle = robot;
    for (int i = 0; i <= n; ++i) {
      const collision::DistanceResult d = world.distance(qa + (static_cast<double>(i) / n) * (qb - qa));
      robot = std::min(robot, d.robot_robot.distance);
      self = std::min(self, d.self.distance);
      obstacle = std::min(obstacle, d.obstacle.distance);
    }
    // Margins at padding p: robot - safety - 2p, self - 2p, obstacle - p; the least is -depth at
    // the least p solving one of them.
    const double depth = std::exp(uniform(rng, std::log(1e-5), std::log(2e-3)));
    const double padding =
        std::min({(robot - scene.safetyDistance() + depth) / 2.0, (self + depth) / 2.0, obstacle + depth});
    if (!(padding >= 0.0) || padding > 0.5) continue;  // too deep already, or nothing near
    certification::SegmentCertificationRequest request;
    request.padding = padding;
    ++checked;
    EXPECT_FALSE(certification::certifySegment(world, qa, qb, request).free())
        << "segment " << k << ": a violation " << depth << " m deep at padding " << padding << " m certified free";
  }
  return checked;
}

TEST(CertifiedSegment, ShallowViolationsAreNeverCertified) {
  EXPECT_GT(shallowViolationsAreCaught(sandPool(), 300, 11), 150);
  const scene::Scene three = scene::Scene::fromFile(test::sourcePath("environments/three_gantries.yaml"));
  EXPECT_GT(shallowViolationsAreCaught(three, 100, 12), 30);
}

// Where the bound is exact the certified radius has no slack to hide an error in: the
// transmitter's antenna lowered straight at the sand (z only, wrist still) closes its obstacle
// distance at exactly the bound's rate. The segment drops it from 0.32 m to 0.02 m against a
// padding of 0.05 m: blocked only past s = 0.9 (no contact: the validity screen passes it). The
// first probe, at s = 0.5 with a margin of 0.12 m, certifies [0.1, 0.9] exactly; a radius 1.5x
// too large would cover the whole segment and call it free.
TEST(CertifiedSegment, AnExactBoundLeavesNoSlack) {
  collision::CollisionWorld world(sandPool());
  Eigen::VectorXd q = sandPool().problem("crossing").start;
  q[0] = 4.0;  // the transmitter over the middle of the pool, far from the walls
  q[1] = 2.5;
  q.segment(3, 3).setZero();
  collision::DistanceRequest to_sand;
  to_sand.robot_robot = false;
  to_sand.self = false;
  to_sand.robots = 0b01;
  auto sandDistance = [&](double z) {
    Eigen::VectorXd x = q;
    x[2] = z;
    return world.distance(x, to_sand).obstacle.distance;
  };
  // The antenna's face over the sand's: the distance falls by exactly what z (pointing down) grows.
  const double d0 = sandDistance(0.0);
  ASSERT_NEAR(sandDistance(0.1), d0 - 0.1, 1e-12);
  ASSERT_GT(d0, 0.5);
  const double za = d0 - 0.32, zb = za + 0.30;  // 0.32 m above the sand, then 0.02 m
  ASSERT_NEAR(sandDistance(za), 0.32, 1e-12);
  ASSERT_NEAR(sandDistance(zb), 0.02, 1e-12);
  Eigen::VectorXd qa = q, qb = q;
  qa[2] = za;
  qb[2] = zb;
  certification::SegmentCertificationRequest request;
  request.padding = 0.05;
  ASSERT_NEAR(certification::motionBound(sandPool(), qa, qb).robot[0], 0.30, 1e-12);
  const auto blocked = certification::certifySegment(world, qa, qb, request);
  EXPECT_EQ(blocked.status, certification::SegmentStatus::Blocked);
  EXPECT_GT(blocked.blocked_at, 0.9);
  // Its first 0.85 alone (0.065 m left) is free: nothing else of the rig is near.
  const Eigen::VectorXd qc = qa + 0.85 * (qb - qa);
  EXPECT_TRUE(certification::certifySegment(world, qa, qc, request).free());
}

TEST(CertifiedSegment, SameInputsSameAnswer) {
  collision::CollisionWorld world(sandPool()), other(sandPool());
  const SegmentSource source(world);
  std::mt19937 rng(7);
  for (int k = 0; k < 100; ++k) {
    const auto [qa, qb] = source.segment(rng, uniform(rng, 0.005, 0.2));
    const certification::SegmentCertificationResult a = certification::certifySegment(world, qa, qb);
    world.distance(randomWithin(sandPool(), rng));  // a different last pose must not matter
    const certification::SegmentCertificationResult b = certification::certifySegment(world, qa, qb);
    const certification::SegmentCertificationResult c = certification::certifySegment(other, qa, qb);
    for (const auto* r : {&b, &c}) {
      EXPECT_EQ(a.status, r->status);
      EXPECT_EQ(a.distance_queries, r->distance_queries);
      EXPECT_EQ(a.blocked_at, r->blocked_at);
      EXPECT_EQ(a.min_robot_distance, r->min_robot_distance);
      EXPECT_EQ(a.min_self_distance, r->min_self_distance);
      EXPECT_EQ(a.min_obstacle_distance, r->min_obstacle_distance);
    }
  }
}

TEST(CertifiedSegment, AcceptsClearlyFreeSegmentsWithFewQueries) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  // Each robot alone moving along its path while the other stays at its start: free here.
  const scene::Problem& p = scene.problem("crossing");
  Eigen::VectorXd qa = p.start, qb = p.start;
  qb.segment(0, 6) = p.arms[0].lift_off.value();  // transmitter antenna rises 0.94 m
  certification::SegmentCertificationResult r = certification::certifySegment(world, qa, qb);
  EXPECT_TRUE(r.free());
  EXPECT_LT(r.distance_queries, 40);
  EXPECT_NEAR(r.min_obstacle_distance, 0.1, 1e-9);  // the receiver's girder over the walls
  // From the start, reporting the furthest point reached: the whole segment.
  certification::SegmentCertificationRequest forward;
  forward.from_start = true;
  r = certification::certifySegment(world, qa, qb, forward);
  EXPECT_TRUE(r.free());
  EXPECT_EQ(r.last_free, 1.0);
  // A segment of zero length is one query per part: the robot pair, each robot's obstacle and
  // self distances.
  r = certification::certifySegment(world, qa, qa);
  EXPECT_TRUE(r.free());
  EXPECT_EQ(r.distance_queries, 5);
}

TEST(CertifiedSegment, StopsAtTheFirstBlockedPointFromTheStart) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  // Transmitter drives its antenna (lifted over the receiver's girder) along x straight into the
  // receiver's carriage, which stands at the crossing point with its tool at (7, 3, 1.15).
  Eigen::VectorXd qa = scene.problem("crossing").start;
  qa.segment(0, 3) << 4.5, 2.5, 0.04;  // transmitter tool (5, 3, 1.61)
  qa.segment(6, 3) << 2.5, 2.5, 0.0;   // receiver tool (7, 3, 1.15)
  Eigen::VectorXd qb = qa;
  qb[0] = 8.5;  // transmitter tool to (9, 3)
  certification::SegmentCertificationRequest forward;
  forward.from_start = true;
  const certification::SegmentCertificationResult r = certification::certifySegment(world, qa, qb, forward);
  EXPECT_EQ(r.status, certification::SegmentStatus::Blocked);
  // The transmitter's antenna (0.3 m wide, z 1.61-1.96) reaches the receiver's mast guide (x from
  // 6.85, z 1.80-2.10): the 0.1 m safety distance is lost at tool x = 6.85 - 0.15 - 0.1 = 6.6,
  // s = 0.4 (its wrist would follow at 6.65). Blocking happens within min_margin of that, every
  // sample before it was free.
  EXPECT_NEAR(r.blocked_at, 0.4, 0.002);
  EXPECT_LE(r.last_free, r.blocked_at);
  EXPECT_GT(r.last_free, 0.35);
  EXPECT_TRUE(world.collide(qa + r.last_free * (qb - qa)).valid());
  EXPECT_EQ(bruteForce(world, qa, qb) >= 0.0, true);
}

TEST(CertifiedSegment, RejectsBadRequests) {
  collision::CollisionWorld world(sandPool());
  const Eigen::VectorXd q = sandPool().problem("crossing").start;
  certification::SegmentCertificationRequest r;
  r.min_margin = 0.0;
  EXPECT_THROW(certification::certifySegment(world, q, q, r), Error);
  r = {};
  r.padding = -1.0;
  EXPECT_THROW(certification::certifySegment(world, q, q, r), Error);
  r = {};
  r.max_distance_queries = 0;
  EXPECT_THROW(certification::certifySegment(world, q, q, r), Error);
  EXPECT_THROW(certification::certifySegment(world, q, Eigen::VectorXd::Zero(3)), Error);
  // Either end too short or too long: one error naming the scene and both sizes, before the
  // segment's direction qb - qa is formed.
  for (const auto& [a, b] : {std::pair<Eigen::VectorXd, Eigen::VectorXd>{Eigen::VectorXd::Zero(3), q},
                             std::pair<Eigen::VectorXd, Eigen::VectorXd>{q, Eigen::VectorXd::Zero(20)}}) {
    try {
      certification::certifySegment(world, a, b);
      FAIL() << "ends of " << a.size() << " and " << b.size() << " entries accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("sand_pool"), std::string::npos) << what;
      EXPECT_NE(what.find("12"), std::string::npos) << what;
      EXPECT_NE(what.find(std::to_string(a.size() == 12 ? b.size() : a.size())), std::string::npos) << what;
    }
  }
  // A NaN or infinite joint value at either end (the world would pose no shape there): an
  // error naming the end and the index, in both modes, never "free".
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    for (const bool from_start : {false, true}) {
      for (const bool at_end : {false, true}) {
        Eigen::VectorXd a = q, b = q;
        (at_end ? b : a)[7] = bad;
        certification::SegmentCertificationRequest fs;
        fs.from_start = from_start;
        try {
          const auto res = certification::certifySegment(world, a, b, fs);
          ADD_FAILURE() << "non-finite end accepted, status " << certification::toString(res.status);
        } catch (const Error& e) {
          const std::string what = e.what();
          EXPECT_NE(what.find(at_end ? "end qb" : "start qa"), std::string::npos) << what;
          EXPECT_NE(what.find("index 7"), std::string::npos) << what;
        }
      }
    }
  }
  // A query budget too small to cover a long segment: unresolved, never free.
  r = {};
  r.max_distance_queries = 2;
  Eigen::VectorXd qb = q;
  qb[0] += 3.0;
  const auto res = certification::certifySegment(world, q, qb, r);
  EXPECT_EQ(res.status, certification::SegmentStatus::Unresolved);
  EXPECT_EQ(res.distance_queries, 2);
}

TEST(CertifiedSegment, PaddingAndSafetyDistanceTightenTheCheck) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  // The crossing start's antennas hang 0.15 m above the sand: free, but not with 0.2 m padding.
  const Eigen::VectorXd q = scene.problem("crossing").start;
  certification::SegmentCertificationRequest r;
  EXPECT_TRUE(certification::certifySegment(world, q, q, r).free());
  r.padding = 0.2;
  EXPECT_FALSE(certification::certifySegment(world, q, q, r).free());
  // San Diego start: robots 0.54 m apart; blocked with a 0.6 m safety distance.
  const Eigen::VectorXd sd = scene.problem("san_diego").start;
  r = {};
  EXPECT_TRUE(certification::certifySegment(world, sd, sd, r).free());
  r.safety_distance = 0.6;
  EXPECT_FALSE(certification::certifySegment(world, sd, sd, r).free());
}

TEST(CertifiedSegment, ASmallerSafetyDistanceThanTheScenesIsNotScreenedOut) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  // The transmitter's lifted antenna and the receiver's mast guide corner to corner 0.07 m
  // apart (see CatchesWhatTheDiscreteValidatorMisses): within the scene's 0.1 m.
  Eigen::VectorXd q = scene.problem("head_on").start;
  const double c = 0.07 / std::sqrt(2.0);
  q.segment(0, 3) << 6.5, 2.5, 0.04;
  q.segment(6, 3) << 2.5 - (0.35 + c), 2.5 - (0.3 + c), 0.0;
  ASSERT_NEAR(world.distance(q).robot_robot.distance, 0.07, 1e-6);
  Eigen::VectorXd qb = q;
  qb[1] += 0.2;  // from 0.2 m further along y
  EXPECT_FALSE(certification::certifySegment(world, qb, q).free());
  certification::SegmentCertificationRequest r;
  r.safety_distance = 0.05;  // the end's validity check must not use the scene's 0.1 m
  const certification::SegmentCertificationResult free = certification::certifySegment(world, qb, q, r);
  EXPECT_TRUE(free.free()) << toString(free.status) << " at s = " << free.blocked_at;
  EXPECT_EQ(free.validity_checks, 2);
  r.safety_distance = 0.08;
  const certification::SegmentCertificationResult blocked = certification::certifySegment(world, qb, q, r);
  EXPECT_FALSE(blocked.free());
  EXPECT_LT(world.distance(qb + blocked.blocked_at * (q - qb)).robot_robot.distance, 0.08 + r.min_margin);
}

TEST(CertifiedMotionValidator, OmplInterfaceAndLastValid) {
  const scene::Scene& scene = sandPool();
  auto si = makeSpaceInformation(scene);
  const auto& space = compositeSpace(*si);
  auto mv = std::dynamic_pointer_cast<CertifiedMotionValidator>(si->getMotionValidator());
  ASSERT_NE(mv, nullptr);
  Eigen::VectorXd qa = scene.problem("crossing").start;
  qa.segment(0, 3) << 4.5, 2.5, 0.04;  // as in StopsAtTheFirstBlockedPointFromTheStart
  qa.segment(6, 3) << 2.5, 2.5, 0.0;
  Eigen::VectorXd qb = qa;
  qb[0] = 8.5;
  ::ompl::base::ScopedState<> a(si), b(si), last(si);
  space.fromVector(qa, a.get());
  space.fromVector(qb, b.get());
  EXPECT_FALSE(si->checkMotion(a.get(), b.get()));
  std::pair<::ompl::base::State*, double> lv{last.get(), -1.0};
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get(), lv));
  EXPECT_GT(lv.second, 0.35);
  EXPECT_LT(lv.second, 0.4);
  EXPECT_TRUE(si->isValid(last.get()));
  EXPECT_NEAR(space.view(last.get())[0], 4.5 + 4.0 * lv.second, 1e-9);
  // The free half of it.
  qb[0] = 5.5;
  space.fromVector(qb, b.get());
  EXPECT_TRUE(si->checkMotion(a.get(), b.get()));
  EXPECT_EQ(mv->getValidMotionCount(), 1u);
  EXPECT_EQ(mv->getInvalidMotionCount(), 2u);
  EXPECT_GT(mv->distanceQueries(), 3u);
  // An end state outside the bounds is invalid.
  qb[0] = -0.5;
  space.fromVector(qb, b.get());
  EXPECT_FALSE(si->checkMotion(a.get(), b.get()));
}

/// The measured fact in one segment: OMPL's discrete validator at 1 % resolution
/// accepts a segment that collides between its samples; the certified validator rejects it.
///
/// Both robots stand at cruise height; the transmitter's lifted antenna at the crossing point
/// (7, 3). The receiver drives diagonally past it (its x and y axes at once, 4 m in joint space),
/// so that its mast guide passes the transmitter's antenna corner to corner at 0.099 m: within
/// the 0.1 m safety distance for only ±14 mm of travel, placed midway between two of the
/// discrete validator's samples.
TEST(CertifiedMotionValidator, CatchesWhatTheDiscreteValidatorMisses) {
  const scene::Scene& scene = sandPool();
  collision::CollisionWorld world(scene);
  SpaceInformationOptions discrete_options;
  discrete_options.motion_validation = MotionValidation::Discrete;
  discrete_options.discrete_resolution = 0.01;
  auto discrete = makeSpaceInformation(world, discrete_options);
  auto certified = makeSpaceInformation(world);
  const auto& space = compositeSpace(*discrete);

  // The transmitter's lifted antenna (half widths 0.15 x 0.15, z 1.61-1.96) and the receiver's
  // mast guide (half widths 0.15 along x, 0.2 along y, z 1.80-2.10) pass corner to corner, the
  // receiver south-east of the transmitter (its shoe and girder lie farther south).
  const Eigen::Vector2d half_sum(0.15 + 0.15, 0.15 + 0.2);  // [m]
  const double travel = 4.0;                                // along the diagonal [m]
  auto segment = [&](double graze_s, double closest) {      // closest: corner-to-corner distance [m]
    // Receiver tool relative to the transmitter's: p = (2.5 - y_r, x_r - 2.5) (sand_pool.yaml frames).
    const Eigen::Vector2d corner(half_sum.x() + closest / std::sqrt(2.0), -(half_sum.y() + closest / std::sqrt(2.0)));
    const Eigen::Vector2d along = Eigen::Vector2d(1.0, 1.0) / std::sqrt(2.0);
    std::pair<Eigen::VectorXd, Eigen::VectorXd> ends{scene.problem("head_on").start, scene.problem("head_on").start};
    for (auto [q, s] : {std::pair{&ends.first, 0.0}, std::pair{&ends.second, 1.0}}) {
      const Eigen::Vector2d p = corner + (s - graze_s) * travel * along;
      q->segment(0, 3) << 6.5, 2.5, 0.04;                 // transmitter tool (7, 3, 1.61)
      q->segment(6, 3) << 2.5 + p.y(), 2.5 - p.x(), 0.0;  // receiver tool (7, 3, 1.15) + p
    }
    return ends;
  };
  ::ompl::base::ScopedState<> a(discrete), b(discrete);
  auto [qa, qb] = segment(0.5, 0.099);
  space.fromVector(qa, a.get());
  space.fromVector(qb, b.get());
  // The graze midway between two discrete samples (at j / n, j = 1..n).
  const unsigned n = discrete->getStateSpace()->validSegmentCount(a.get(), b.get());
  ASSERT_GT(n, 10u);
  std::tie(qa, qb) = segment((n / 2 + 0.5) / n, 0.099);
  space.fromVector(qa, a.get());
  space.fromVector(qb, b.get());
  ASSERT_TRUE(discrete->isValid(a.get()));
  ASSERT_TRUE(discrete->isValid(b.get()));
  EXPECT_TRUE(discrete->checkMotion(a.get(), b.get())) << "the discrete validator caught it after all";
  const double hit = bruteForce(world, qa, qb);
  EXPECT_NEAR(hit, (n / 2 + 0.5) / n, 0.01) << "brute force: first invalid sample";
  EXPECT_FALSE(certified->checkMotion(a.get(), b.get()));
  // With a little more room the same pass is certified free.
  std::tie(qa, qb) = segment((n / 2 + 0.5) / n, 0.11);
  space.fromVector(qa, a.get());
  space.fromVector(qb, b.get());
  EXPECT_LT(bruteForce(world, qa, qb), 0.0);
  EXPECT_TRUE(certified->checkMotion(a.get(), b.get()));
}

}  // namespace
}  // namespace multiarm::planning::ompl
