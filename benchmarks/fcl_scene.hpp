#pragma once
/// @file
/// The plain OMPL + FCL anchors' common part (collision_benchmark, time_adjustment_benchmark):
/// the scene's collision shapes as FCL objects, posed as a user of FCL poses them.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::benchmarks {

/// The anchors' common part, as a user of plain OMPL + FCL writes it: every collision shape an
/// fcl::CollisionObjectd, the robots posed by kinematics::forwardKinematics, and which pairs are
/// checked (CollisionWorld's choice: not two obstacles, not two shapes of one link, not an allowed
/// pair of the scene).
class FclScene {
 public:
  explicit FclScene(const scene::Scene& scene) : scene_(scene) {
    for (int r = 0; r < scene.robotCount(); ++r) {
      const scene::Robot& robot = scene.robots()[r];
      fk_.push_back(kinematics::makeForwardKinematicsResult(robot.chain));
      for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
        for (const auto& cs : robot.links[l].shapes) add(cs.shape, scene::BodyRef{r, l, -1}, cs.origin);
      }
    }
    for (int o = 0; o < static_cast<int>(scene.obstacles().size()); ++o) {
      add(scene.obstacles()[o].shape, scene::BodyRef{-1, -1, o}, scene.obstacles()[o].pose);
    }
  }

  void pose(const Eigen::VectorXd& q) {
    for (int r = 0; r < scene_.robotCount(); ++r) {
      const scene::Robot& robot = scene_.robots()[r];
      kinematics::forwardKinematics(robot.chain, q.segment(robot.offset, robot.dof()), fk_[r]);
    }
    for (auto& b : bodies_) {
      if (!b.ref.isRobot()) continue;
      const scene::Robot& robot = scene_.robots()[b.ref.robot];
      b.object->setTransform(robot.base * fk_[b.ref.robot].link_poses[robot.links[b.ref.link].chain_link] * b.origin);
      b.object->computeAABB();
    }
  }

  int size() const { return static_cast<int>(bodies_.size()); }
  fcl::CollisionObjectd* object(int k) const { return bodies_[k].object.get(); }
  /// Index of an object (its user data).
  static int index(const fcl::CollisionObjectd* o) {
    return static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData()));
  }
  /// Whether the pair is checked; robots_only: links of two different robots only.
  bool checked(int i, int j, bool robots_only) const {
    const scene::BodyRef& a = bodies_[i].ref;
    const scene::BodyRef& b = bodies_[j].ref;
    if (!a.isRobot() && !b.isRobot()) return false;
    if (a.robot == b.robot && a.link == b.link) return false;
    if (robots_only && (!a.isRobot() || !b.isRobot() || a.robot == b.robot)) return false;
    return !scene_.isAllowed(a, b);
  }
  double safetyDistance() const { return scene_.safetyDistance(); }

 private:
  struct Body {
    scene::BodyRef ref;
    Eigen::Isometry3d origin;  // in the link frame (robots) or the world (obstacles)
    std::unique_ptr<fcl::CollisionObjectd> object;
  };

  void add(const scene::Shape& s, const scene::BodyRef& ref, const Eigen::Isometry3d& origin) {
    std::shared_ptr<fcl::CollisionGeometryd> g;
    if (s.kind == scene::ShapeKind::Box) g = std::make_shared<fcl::Boxd>(s.size);
    if (s.kind == scene::ShapeKind::Cylinder) g = std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    if (s.kind == scene::ShapeKind::Sphere) g = std::make_shared<fcl::Sphered>(s.radius);
    Body b{ref, origin, std::make_unique<fcl::CollisionObjectd>(g, origin)};
    b.object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(bodies_.size())));
    b.object->computeAABB();
    bodies_.push_back(std::move(b));
  }

  const scene::Scene& scene_;
  std::vector<kinematics::ForwardKinematicsResult> fk_;
  std::vector<Body> bodies_;
};

}  // namespace multiarm::benchmarks
