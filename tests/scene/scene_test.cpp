// The shipped scenes load with the documented content.
#include <gtest/gtest.h>

#include <cmath>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm::scene {
namespace {

using test::matrixNear;
using test::sourcePath;

class SandPool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(Scene::fromFile(sourcePath("environments/sand_pool.yaml"))); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static Scene* scene_;
};
Scene* SandPool::scene_ = nullptr;

TEST_F(SandPool, RobotsAndComposite) {
  const Scene& s = *scene_;
  EXPECT_EQ(s.name(), "sand_pool");
  EXPECT_EQ(s.source(), sourcePath("environments/sand_pool.yaml"));
  ASSERT_EQ(s.robotCount(), 2);
  EXPECT_EQ(s.robotIndex("transmitter"), 0);
  EXPECT_EQ(s.robotIndex("receiver"), 1);
  EXPECT_EQ(s.robotIndex("nobody"), -1);
  EXPECT_EQ(s.totalDof(), 12);
  EXPECT_EQ(s.robots()[0].offset, 0);
  EXPECT_EQ(s.robots()[1].offset, 6);
  EXPECT_DOUBLE_EQ(s.safetyDistance(), 0.1);
  const Robot& rx = s.robots()[1];
  EXPECT_EQ(rx.jointNames().front(), "x_axis");
  EXPECT_EQ(rx.jointNames().back(), "wrist_yaw");
  // The low gantry: base at floor level, yaw +pi/2 (its x axis along world +y).
  EXPECT_TRUE(matrixNear(rx.base.translation(), Eigen::Vector3d(9.5, 0.5, 0.0), 1e-12));
  EXPECT_TRUE(matrixNear(rx.base.linear() * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-12));
  // Limits: the low gantry's x_axis [0, 5] and z_axis [0, 0.6]; velocities from the URDF;
  // accelerations from the scene.
  EXPECT_DOUBLE_EQ(rx.upper[0], 5.0);
  EXPECT_DOUBLE_EQ(rx.upper[2], 0.6);
  EXPECT_DOUBLE_EQ(s.robots()[0].upper[0], 9.0);
  EXPECT_DOUBLE_EQ(rx.velocity[2], 0.3);
  EXPECT_DOUBLE_EQ(rx.acceleration[3], 2.0);
  const Eigen::VectorXd lo = s.compositeLower(), hi = s.compositeUpper();
  EXPECT_DOUBLE_EQ(hi[6], 5.0);
  EXPECT_DOUBLE_EQ(hi[0], 9.0);
  EXPECT_EQ(s.compositeAcceleration().size(), 12);
  // Slice / compose round trip.
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(12, 0.0, 1.1);
  EXPECT_TRUE(matrixNear(s.compose({s.slice(q, 0), s.slice(q, 1)}), q, 0.0));
  EXPECT_THROW(s.compose({q}), Error);
}

TEST_F(SandPool, LinkGeometryFromUrdf) {
  const Robot& tx = scene_->robots()[0];
  ASSERT_EQ(tx.links.size(), 5u);
  EXPECT_EQ(tx.links[0].name, "bridge");  // every drawn body is a collision body
  EXPECT_EQ(tx.links[1].name, "carriage");
  EXPECT_EQ(tx.links[2].name, "mast");
  EXPECT_EQ(tx.links[3].name, "wrist");
  EXPECT_EQ(tx.links[4].name, "antenna");
  EXPECT_EQ(tx.linkIndex("antenna"), 4);
  EXPECT_TRUE(tx.visual_only.empty());
  EXPECT_TRUE(matrixNear(tx.links[0].shapes.at(0).shape.size, Eigen::Vector3d(0.3, 6.6, 0.4), 1e-12));
  const CollisionShape& mast = tx.links[2].shapes.at(0);
  EXPECT_EQ(mast.shape.kind, ShapeKind::Box);
  EXPECT_TRUE(matrixNear(mast.shape.size, Eigen::Vector3d(0.15, 0.15, 1.6), 1e-12));
  EXPECT_TRUE(matrixNear(mast.origin.translation(), Eigen::Vector3d(0, 0, 0.9), 1e-12));
  EXPECT_EQ(tx.chain.links()[tx.links[4].chain_link].name, "antenna");
  EXPECT_NEAR(mast.shape.boundingRadius(), 0.5 * std::sqrt(0.15 * 0.15 * 2 + 1.6 * 1.6), 1e-12);
}

TEST_F(SandPool, ObstaclesAndAllowedPairs) {
  const Scene& s = *scene_;
  ASSERT_EQ(s.obstacles().size(), 5u);
  const int sand = s.obstacleIndex("sand");
  ASSERT_GE(sand, 0);
  const Obstacle& o = s.obstacles()[sand];
  // The sand fills less than half of the 1.2 m deep pool.
  EXPECT_LT(o.shape.size.z(), 0.6);
  EXPECT_NEAR(o.pose.translation().z() + 0.5 * o.shape.size.z(), 0.5, 1e-12);
  // Adjacent links allowed by default (bridge-carriage, ..., wrist-antenna); mast-antenna is
  // checked; the bridge-mast pairs that cannot touch are allowed by the scene, the receiver's
  // bridge-antenna is checked.
  EXPECT_TRUE(s.isAllowed(BodyRef{0, 0, -1}, BodyRef{0, 1, -1}));
  EXPECT_TRUE(s.isAllowed(BodyRef{1, 4, -1}, BodyRef{1, 3, -1}));
  EXPECT_FALSE(s.isAllowed(BodyRef{0, 2, -1}, BodyRef{0, 4, -1}));
  EXPECT_TRUE(s.isAllowed(BodyRef{0, 0, -1}, BodyRef{0, 2, -1}));
  EXPECT_FALSE(s.isAllowed(BodyRef{1, 0, -1}, BodyRef{1, 4, -1}));
  EXPECT_FALSE(s.isAllowed(BodyRef{0, 0, -1}, BodyRef{1, 0, -1}));
  EXPECT_EQ(s.bodyName(BodyRef{1, 4, -1}), "receiver/antenna");
  EXPECT_EQ(s.bodyName(BodyRef{-1, -1, sand}), "sand");
}

TEST_F(SandPool, Problems) {
  const Scene& s = *scene_;
  for (const char* name : {"crossing", "acute", "obtuse", "head_on", "san_diego"}) {
    EXPECT_GE(s.problemIndex(name), 0) << name;
  }
  const Problem& p = s.problem("crossing");
  ASSERT_EQ(p.arms.size(), 2u);
  ASSERT_TRUE(p.arms[0].lift_off.has_value());
  ASSERT_TRUE(p.arms[1].set_down.has_value());
  ASSERT_TRUE(p.arms[0].durations.has_value());
  EXPECT_DOUBLE_EQ((*p.arms[0].durations)[1], 16.0);
  EXPECT_EQ(p.arms[0].knots().size(), 4u);
  EXPECT_EQ(p.start.size(), 12);
  EXPECT_TRUE(matrixNear(s.slice(p.goal, 1), p.arms[1].goal, 0.0));
  const Problem& h = s.problem("head_on");
  EXPECT_FALSE(h.arms[0].lift_off.has_value());
  EXPECT_EQ(h.arms[0].knots().size(), 2u);
  try {
    s.problem("nope");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("sand_pool.yaml"), std::string::npos);
  }
}

TEST(Scenes, AllShippedScenesLoad) {
  for (const char* file : {"environments/sand_pool.yaml", "environments/three_gantries.yaml",
                           "environments/thesis_robots.yaml", "environments/portal_cell.yaml"}) {
    SCOPED_TRACE(file);
    const Scene s = Scene::fromFile(sourcePath(file));
    EXPECT_GE(s.robotCount(), 2);
    EXPECT_GE(s.problems().size(), 1u);
    for (const auto& r : s.robots()) {
      EXPECT_TRUE(r.acceleration.allFinite());
      EXPECT_TRUE((r.lower.array() <= r.upper.array()).all());
      EXPECT_FALSE(r.links.empty());
    }
  }
  EXPECT_EQ(Scene::fromFile(sourcePath("environments/three_gantries.yaml")).robotCount(), 3);
}

// A scene restricted to some of its robots: same obstacles and safety distance, robots
// renumbered in the order given, allowed pairs and problems restricted to them.
TEST(Scenes, WithRobotsKeepsTheWorldAndRenumbers) {
  const Scene full = Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  const Scene two = full.withRobots({2, 0});
  ASSERT_EQ(two.robotCount(), 2);
  EXPECT_EQ(two.robots()[0].name, "surveyor");
  EXPECT_EQ(two.robots()[1].name, "transmitter");
  EXPECT_EQ(two.robots()[0].offset, 0);
  EXPECT_EQ(two.robots()[1].offset, full.robots()[2].dof());
  EXPECT_EQ(two.totalDof(), full.robots()[0].dof() + full.robots()[2].dof());
  EXPECT_EQ(two.obstacles().size(), full.obstacles().size());
  EXPECT_EQ(two.safetyDistance(), full.safetyDistance());
  ASSERT_EQ(two.problems().size(), full.problems().size());
  for (size_t i = 0; i < full.problems().size(); ++i) {
    const Problem& p = two.problems()[i];
    const Problem& f = full.problems()[i];
    EXPECT_EQ(p.name, f.name);
    ASSERT_EQ(p.arms.size(), 2u);
    EXPECT_TRUE(matrixNear(p.arms[0].start, f.arms[2].start, 0.0));
    EXPECT_TRUE(matrixNear(p.arms[1].goal, f.arms[0].goal, 0.0));
    EXPECT_TRUE(matrixNear(p.start, two.compose({f.arms[2].start, f.arms[0].start}), 0.0));
  }
  // Allowed pairs: every kept pair refers to kept robots, and the surveyor's adjacent pairs
  // are now robot 0's.
  int adjacent_of_surveyor = 0, adjacent_of_robot0 = 0;
  for (const auto& a : full.allowedPairs())
    if (a.a.robot == 2 && a.b.robot == 2) ++adjacent_of_surveyor;
  for (const auto& a : two.allowedPairs()) {
    EXPECT_LT(a.a.robot, 2);
    EXPECT_LT(a.b.robot, 2);
    if (a.a.robot == 0 && a.b.robot == 0) ++adjacent_of_robot0;
  }
  EXPECT_EQ(adjacent_of_robot0, adjacent_of_surveyor);
  EXPECT_GT(adjacent_of_robot0, 0);
  EXPECT_TRUE(two.isAllowed(BodyRef{0, 0, -1}, BodyRef{0, 1, -1}));
}

TEST(Scenes, WithRobotsRejectsBadLists) {
  const Scene full = Scene::fromFile(sourcePath("environments/three_gantries.yaml"));
  EXPECT_THROW(full.withRobots({}), Error);
  EXPECT_THROW(full.withRobots({3}), Error);
  EXPECT_THROW(full.withRobots({-1}), Error);
  try {
    full.withRobots({1, 1});
    ADD_FAILURE() << "no error for a repeated robot";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("receiver"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("three_gantries.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace multiarm::scene
