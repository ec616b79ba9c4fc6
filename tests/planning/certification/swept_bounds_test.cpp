// Swept-volume boxes (swept_bounds.hpp) and the certifier's pair pruning built on them: a box
// holds every shape at every instant (dense 1 ms check), a pair left out never comes within the
// safety distance, and with three or more robots the certifier still finds a collision.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/certification/certification.hpp"
#include "multiarm/planning/certification/swept_bounds.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::planning::certification {
namespace {

namespace tr = multiarm::trajectory;

scene::Scene load(const std::string& name) { return scene::Scene::fromFile(test::sourcePath("environments/" + name)); }

Eigen::VectorXd at(const scene::Scene& s, const std::vector<tr::JointTrajectory>& trajs, double t) {
  Eigen::VectorXd q(s.totalDof());
  for (int r = 0; r < s.robotCount(); ++r)
    q.segment(s.robots()[r].offset, s.robots()[r].dof()) = trajs[r].evaluate(t).positions;
  return q;
}

double endOf(const std::vector<tr::JointTrajectory>& trajs) {
  double T = 0.0;
  for (const auto& t : trajs) T = std::max(T, t.endTime());
  return T;
}

TEST(SweptBounds, BoxesHoldEveryShapeAtEveryMillisecond) {
  for (const char* name : {"gantry_row_4.yaml", "three_gantries.yaml"}) {
    SCOPED_TRACE(name);
    const scene::Scene s = load(name);
    const auto trajs = fixed_paths::profiledTrajectories(s, s.problems().front(), tr::ProfileType::CubicSpline);
    collision::CollisionWorld world(s);
    const auto boxes = sweptBoxes(world, trajs);
    ASSERT_EQ(static_cast<int>(boxes.size()), s.robotCount());
    const double T = endOf(trajs);
    for (double t = 0.0; t <= T; t += 1e-3) {
      world.setConfiguration(at(s, trajs, t));
      for (int r = 0; r < s.robotCount(); ++r)
        for (int l = 0; l < static_cast<int>(s.robots()[r].links.size()); ++l)
          for (int k = 0; k < static_cast<int>(s.robots()[r].links[l].shapes.size()); ++k) {
            const Eigen::Isometry3d& pose = world.shapePose(r, l, k);
            const Eigen::Vector3d half =
                pose.linear().cwiseAbs() * s.robots()[r].links[l].shapes[k].shape.halfExtents();
            ASSERT_TRUE(boxes[r].contains(pose.translation() - half) && boxes[r].contains(pose.translation() + half))
                << s.robots()[r].name << " link " << l << " at t = " << t;
          }
    }
  }
}

TEST(SweptBounds, PairsLeftOutNeverComeWithinTheSafetyDistance) {
  const scene::Scene s = load("gantry_row_8.yaml");
  const auto trajs = fixed_paths::profiledTrajectories(s, s.problems().front(), tr::ProfileType::CubicSpline);
  collision::CollisionWorld world(s);
  const auto pairs = interactingPairs(sweptBoxes(world, trajs), s.safetyDistance());
  // In a row, neighbours only: fewer pairs than all of them, and every neighbour pair kept.
  EXPECT_LT(pairs.size(), static_cast<std::size_t>(s.robotCount() * (s.robotCount() - 1) / 2));
  for (int i = 0; i + 1 < s.robotCount(); ++i)
    EXPECT_NE(std::find(pairs.begin(), pairs.end(), std::make_pair(i, i + 1)), pairs.end()) << i;
  // Any timing of the paths: the robots at independent path times (a grid of 40 x 40 times).
  const int kTimes = 40;
  for (int a = 0; a < s.robotCount(); ++a)
    for (int b = a + 1; b < s.robotCount(); ++b) {
      if (std::find(pairs.begin(), pairs.end(), std::make_pair(a, b)) != pairs.end()) continue;
      collision::DistanceRequest request;
      request.self = false;
      request.obstacles = false;
      request.robots = (std::uint64_t{1} << a) | (std::uint64_t{1} << b);
      for (int i = 0; i <= kTimes; ++i)
        for (int j = 0; j <= kTimes; ++j) {
          Eigen::VectorXd q = at(s, trajs, 0.0);
          q.segment(s.robots()[a].offset, 6) = trajs[a].evaluate(trajs[a].endTime() * i / kTimes).positions;
          q.segment(s.robots()[b].offset, 6) = trajs[b].evaluate(trajs[b].endTime() * j / kTimes).positions;
          ASSERT_GT(world.distance(q, request).robot_robot.distance, s.safetyDistance()) << a << " " << b;
        }
    }
}

TEST(SweptBounds, CertifierWithPrunedPairsStillFindsTheCollision) {
  // All gantries start at once on shift_east: the fast ones run into the slow ones ahead.
  const scene::Scene s = load("gantry_row_4.yaml");
  const auto trajs = fixed_paths::profiledTrajectories(s, s.problems().front(), tr::ProfileType::CubicSpline);
  collision::CollisionWorld world(s);
  const CertificationResult c = certifyTrajectories(world, trajs);
  EXPECT_FALSE(c.collision_free);
  EXPECT_FALSE(c.certified);
  // Either the pair itself or a clearance too small to step past, before the first violation.
  EXPECT_TRUE(c.violation.find("robots g") != std::string::npos ||
              c.violation.find("too small to certify") != std::string::npos)
      << c.violation;
  // A brute-force 1 ms sampling finds its first violation no earlier than the certifier stopped.
  double first = -1.0;
  for (double t = 0.0; t <= endOf(trajs) && first < 0.0; t += 1e-3)
    if (!world.collide(at(s, trajs, t)).valid()) first = t;
  ASSERT_GE(first, 0.0);
  EXPECT_LE(c.first_violation_time_s, first + 1e-3);
}

}  // namespace
}  // namespace multiarm::planning::certification
