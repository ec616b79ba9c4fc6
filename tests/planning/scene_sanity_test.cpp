// Every shipped scene is a rig its problems can actually be performed on: each problem's start
// and goal are free with the full geometry, at least one strategy solves it, and the plan holds on
// a dense 1 ms re-check (collision world, safety distance, limits) and on an independent exact
// box test that takes every link's URDF <visual> boxes as well as its <collision> boxes as the
// physical bodies — read from the URDF here with urdfdom, posed by forward kinematics, not
// through the planner's collision world.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dense_check.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/urdf_pose.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/test_support.hpp"

namespace multiarm {
namespace {

namespace ms = multiarm::scene;
namespace mp = multiarm::planning;

/// A box (centre frame, half extents) attached to one chain link of one robot, or to the world.
struct Box {
  int robot = -1;           ///< -1: a static obstacle
  int chain_link = -1;      ///< index into Chain::links()
  int collision_link = -1;  ///< index into Robot::links (-1: visual only) — for the allowed pairs
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  std::string name;
};

/// Exact overlap of two boxes by the 15-axis separating-axis test, with each box grown by
/// @p grow on every face (0: contact).
bool overlap(const Eigen::Isometry3d& pa, const Eigen::Vector3d& ha, const Eigen::Isometry3d& pb,
             const Eigen::Vector3d& hb, double grow) {
  const Eigen::Matrix3d A = pa.linear(), B = pb.linear();
  const Eigen::Vector3d d = pb.translation() - pa.translation();
  const Eigen::Vector3d ea = ha.array() + grow, eb = hb.array() + grow;
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(A.col(i));
  for (int i = 0; i < 3; ++i) axes.push_back(B.col(i));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d c = A.col(i).cross(B.col(j));
      if (c.norm() > 1e-9) axes.push_back(c.normalized());
    }
  }
  for (const Eigen::Vector3d& n : axes) {
    double ra = 0, rb = 0;
    for (int k = 0; k < 3; ++k) {
      ra += ea[k] * std::abs(A.col(k).dot(n));
      rb += eb[k] * std::abs(B.col(k).dot(n));
    }
    if (std::abs(d.dot(n)) > ra + rb) return false;
  }
  return true;
}

/// Every box of every robot link (visual and collision) and every box obstacle.
std::vector<Box> allBoxes(const ms::Scene& scene) {
  std::vector<Box> boxes;
  for (int r = 0; r < scene.robotCount(); ++r) {
    const ms::Robot& robot = scene.robots()[r];
    std::ifstream in(robot.urdf_path);
    std::stringstream text;
    text << in.rdbuf();
    const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
    EXPECT_TRUE(model) << robot.urdf_path;
    if (!model) continue;
    for (size_t l = 0; l < robot.chain.links().size(); ++l) {
      const std::string& name = robot.chain.links()[l].name;
      const urdf::LinkConstSharedPtr link = model->getLink(name);
      if (!link) continue;
      auto add = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const char* kind) {
        if (!g) return;
        ASSERT_EQ(g->type, urdf::Geometry::BOX)
            << robot.name << "/" << name << " " << kind << ": the shipped robots are boxes";
        const auto& b = static_cast<const urdf::Box&>(*g);
        boxes.push_back(Box{r, static_cast<int>(l), robot.linkIndex(name), kinematics::toIsometry(origin),
                            0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z), robot.name + "/" + name + " " + kind});
      };
      for (const auto& v : link->visual_array) add(v->geometry, v->origin, "visual");
      for (const auto& c : link->collision_array) add(c->geometry, c->origin, "collision");
    }
  }
  for (int o = 0; o < static_cast<int>(scene.obstacles().size()); ++o) {
    const ms::Obstacle& ob = scene.obstacles()[o];
    if (ob.shape.kind != ms::ShapeKind::Box) continue;
    boxes.push_back(Box{-1, o, -1, ob.pose, 0.5 * ob.shape.size, ob.name});
  }
  return boxes;
}

/// The first pair of physical bodies in contact at q (or, for two robots, clearly closer than the
/// safety distance: each box grown by s / (2 sqrt 3), so an overlap proves a distance below s),
/// "" when none. Pairs within one robot whose collision links the scene allows (adjacent links,
/// allowed_collisions) and the links of one arm that share a rigid body are not checked.
std::string firstContact(const ms::Scene& scene, const std::vector<Box>& boxes, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> pose(boxes.size());
  std::vector<kinematics::ForwardKinematicsResult> fk;
  for (int r = 0; r < scene.robotCount(); ++r) {
    fk.push_back(kinematics::forwardKinematics(scene.robots()[r].chain, scene.slice(q, r)));
  }
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    pose[i] = b.robot < 0 ? b.local : scene.robots()[b.robot].base * fk[b.robot].link_poses[b.chain_link] * b.local;
  }
  const double grow_robots = scene.safetyDistance() / (2.0 * std::sqrt(3.0));
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (size_t j = i + 1; j < boxes.size(); ++j) {
      const Box& a = boxes[i];
      const Box& b = boxes[j];
      if (a.robot < 0 && b.robot < 0) continue;
      if (a.robot == b.robot) {
        if (a.chain_link == b.chain_link) continue;
        if (a.collision_link >= 0 && b.collision_link >= 0 &&
            scene.isAllowed(ms::BodyRef{a.robot, a.collision_link, -1}, ms::BodyRef{b.robot, b.collision_link, -1})) {
          continue;
        }
        // Links of one arm on the same moving body (wrist and antenna; between the wrist's revolutes).
        const auto& links = scene.robots()[a.robot].chain.links();
        if (links[a.chain_link].dof == links[b.chain_link].dof) continue;
      }
      if (a.robot >= 0 && b.robot < 0 && a.collision_link >= 0 &&
          scene.isAllowed(ms::BodyRef{a.robot, a.collision_link, -1}, ms::BodyRef{-1, -1, b.chain_link})) {
        continue;
      }
      const bool robots = a.robot >= 0 && b.robot >= 0 && a.robot != b.robot;
      if (overlap(pose[i], a.half, pose[j], b.half, robots ? grow_robots : 0.0)) return a.name + " — " + b.name;
    }
  }
  return "";
}

TEST(SceneSanity, EveryShippedProblemIsPerformableOnItsRig) {
  int problems = 0;
  for (const char* f : {"sand_pool.yaml", "thesis_robots.yaml", "three_gantries.yaml", "portal_cell.yaml"}) {
    const ms::Scene scene = ms::Scene::fromFile(test::sourcePath(std::string("environments/") + f));
    const std::vector<Box> boxes = allBoxes(scene);
    collision::CollisionWorld world(scene);
    for (const ms::Problem& p : scene.problems()) {
      SCOPED_TRACE(std::string(f) + " / " + p.name);
      ++problems;
      collision::CollisionRequest request;
      EXPECT_TRUE(world.collide(p.start, request).valid()) << "start in collision or within the safety distance";
      EXPECT_TRUE(world.collide(p.goal, request).valid()) << "goal in collision or within the safety distance";
      EXPECT_EQ(firstContact(scene, boxes, p.start), "") << "start";
      EXPECT_EQ(firstContact(scene, boxes, p.goal), "") << "goal";

      // The fastest strategy first: time adjustment reports head-on / San-Diego as not
      // time-adjustable within milliseconds; path modification then solves them.
      mp::types::PlanOptions options;
      options.seed = 1;
      options.strategy = mp::types::Strategy::TimeAdjustment;
      mp::types::PlanResult result = mp::plan(scene, p, options);
      if (!result.solved()) {
        options.strategy = mp::types::Strategy::PathModification;
        result = mp::plan(scene, p, options);
      }
      ASSERT_TRUE(result.solved()) << result.reason;
      EXPECT_TRUE(result.report.certified);

      const test::DenseCheck dense = test::denseCheck(scene, result.trajectories, 1e-3);
      EXPECT_TRUE(dense.clean()) << dense.what << " at t = " << dense.first_violation;
      std::string first;
      double at = -1.0;
      for (double t = 0.0; t <= result.report.makespan_s + 1e-12 && first.empty(); t += 1e-3) {
        first = firstContact(scene, boxes, result.positionsAt(t));
        at = t;
      }
      EXPECT_EQ(first, "") << "independent box check at t = " << at << " s";
    }
  }
  EXPECT_GE(problems, 9);
}

}  // namespace
}  // namespace multiarm
