// The shipped problems: start and goal are free, and moving every robot at once along its
// straight joint path collides with the type the problem is named after.
#include <gtest/gtest.h>

#include "multiarm/collision/synchronous_motion.hpp"
#include "support/test_support.hpp"

namespace multiarm::collision {
namespace {

using scene::Scene;
using test::sourcePath;

class SandPoolProblems : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(Scene::fromFile(sourcePath("environments/sand_pool.yaml"))); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static Scene* scene_;
};
Scene* SandPoolProblems::scene_ = nullptr;

TEST_F(SandPoolProblems, StartsAndGoalsAreValid) {
  CollisionWorld w(*scene_);
  for (const auto& p : scene_->problems()) {
    SCOPED_TRACE(p.name);
    for (const auto& arm : p.arms) {
      for (const auto& knot : arm.knots()) EXPECT_EQ(knot.size(), 6);
    }
    for (const Eigen::VectorXd& q : {p.start, p.goal}) {
      const CollisionResult c = w.collide(q);
      EXPECT_TRUE(c.valid()) << w.bodyName(c.first_a) << " vs " << w.bodyName(c.first_b);
      const DistanceResult d = w.distance(q);
      EXPECT_GE(d.robot_robot.distance, scene_->safetyDistance());
      EXPECT_GT(d.obstacle.distance, 0.1);
    }
  }
}

TEST_F(SandPoolProblems, EachCollidesWithItsType) {
  CollisionWorld w(*scene_);
  struct Expect {
    const char* problem;
    CollisionType type;
  };
  for (const Expect& e : {Expect{"crossing", CollisionType::Perpendicular}, Expect{"acute", CollisionType::Acute},
                          Expect{"obtuse", CollisionType::Obtuse}, Expect{"head_on", CollisionType::HeadOn},
                          Expect{"san_diego", CollisionType::SanDiego}}) {
    SCOPED_TRACE(e.problem);
    const auto& p = scene_->problem(e.problem);
    const auto samples = synchronousSamples(*scene_, p, {501});
    ASSERT_EQ(samples.size(), 501u);
    EXPECT_TRUE(test::matrixNear(samples.front(), p.start, 1e-12));
    EXPECT_TRUE(test::matrixNear(samples.back(), p.goal, 1e-12));
    const MotionCheckResult m = checkMotion(w, samples);
    EXPECT_TRUE(m.robots_collide);
    EXPECT_FALSE(m.other_collision);  // the paths themselves clear the sand, walls and own links
    EXPECT_EQ(m.robot_a, 0);
    EXPECT_EQ(m.robot_b, 1);
    EXPECT_GT(m.sample, 0);
    EXPECT_EQ(m.type.type, e.type) << toString(m.type.type) << " angle " << m.type.angle;
    EXPECT_EQ(m.type.time_adjustable, timeAdjustable(e.type));
    ASSERT_EQ(m.tip_paths.size(), 2u);
    EXPECT_EQ(m.tip_paths[0].size(), samples.size());
  }
}

TEST_F(SandPoolProblems, OneRobotAloneIsFree) {
  // Each robot's path is free when the other stays at its start: only the synchronous motion collides
  // (so time adjustment is the right tool for types 1-3).
  CollisionWorld w(*scene_);
  for (const char* name : {"crossing", "acute", "obtuse"}) {
    SCOPED_TRACE(name);
    const auto& p = scene_->problem(name);
    auto samples = synchronousSamples(*scene_, p, {401});
    for (auto& q : samples) q.segment(6, 6) = p.arms[1].start;
    EXPECT_FALSE(checkMotion(w, samples).robots_collide);
  }
}

TEST_F(SandPoolProblems, LiftOffKnotsAreHit) {
  // With durations [6, 16, 6] s the lift-off knot is at t = 6 s of 28 s, the set-down at 22 s.
  const auto& p = scene_->problem("crossing");
  const auto samples = synchronousSamples(*scene_, p, {29});
  EXPECT_TRUE(test::matrixNear(samples[6].head(6), *p.arms[0].lift_off, 1e-12));
  EXPECT_TRUE(test::matrixNear(samples[22].tail(6), *p.arms[1].set_down, 1e-12));
}

TEST(OtherScenes, ThreeGantriesAndThesisRobots) {
  const Scene three = Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  CollisionWorld w3(three);
  for (const auto& p : three.problems()) {
    EXPECT_TRUE(w3.collide(p.start).valid()) << p.name;
    EXPECT_TRUE(w3.collide(p.goal).valid()) << p.name;
  }
  EXPECT_TRUE(checkMotion(w3, synchronousSamples(three, three.problem("three_way"), {401})).robots_collide);
  EXPECT_FALSE(checkMotion(w3, synchronousSamples(three, three.problem("parallel_scan"), {401})).robots_collide);

  const Scene thesis = Scene::fromFile(sourcePath("environments/thesis_robots.yaml"));
  CollisionWorld wt(thesis);
  const auto& p = thesis.problem("crossing");
  EXPECT_TRUE(wt.collide(p.start).valid());
  EXPECT_TRUE(wt.collide(p.goal).valid());
  const MotionCheckResult m = checkMotion(wt, synchronousSamples(thesis, p, {401}));
  EXPECT_TRUE(m.robots_collide);
  EXPECT_EQ(m.type.type, CollisionType::Perpendicular);
}

}  // namespace
}  // namespace multiarm::collision
