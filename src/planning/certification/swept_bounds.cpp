#include "multiarm/planning/certification/swept_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/motion_bound.hpp"

namespace multiarm::planning::certification {

namespace tr = multiarm::trajectory;

std::vector<Eigen::AlignedBox3d> sweptBoxes(collision::CollisionWorld& world, const tr::RobotTrajectories& trajectories,
                                            int samples, std::uint64_t robots) {
  const scene::Scene& scene = world.scene();
  if (static_cast<int>(trajectories.size()) != scene.robotCount())
    throw Error("sweptBoxes: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(scene.robotCount()) + " robots");
  if (samples < 1) throw Error("sweptBoxes: samples must be >= 1, got " + std::to_string(samples));
  std::vector<Eigen::AlignedBox3d> boxes(trajectories.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(scene.totalDof());
  collision::CollisionRequest pose_only;  // poses robot r, checks nothing
  pose_only.self_collision = false;
  pose_only.obstacles = false;
  pose_only.robot_robot = false;
  pose_only.enforce_safety_distance = false;
  for (int r = 0; r < scene.robotCount(); ++r) {
    if (robots != ~std::uint64_t{0} && (r >= 64 || !(robots >> r & 1u))) continue;
    const scene::Robot& robot = scene.robots()[r];
    const tr::JointTrajectory& traj = trajectories[r];
    if (traj.dof() != robot.dof())
      throw Error("sweptBoxes: trajectory " + std::to_string(r) + " has " + std::to_string(traj.dof()) +
                  " joints, robot " + robot.name + " has " + std::to_string(robot.dof()));
    if (robot.links.empty()) continue;
    const double T = traj.endTime();
    const double dt = T / samples;
    // Between samples δ apart a joint moves at most |Δq| + â δ² (â its peak acceleration).
    const Eigen::VectorXd pad = traj.peakAccelerations() * dt * dt;
    pose_only.robots = std::uint64_t{1} << r;
    Eigen::VectorXd previous(robot.dof());
    double grow = 0.0;
    Eigen::AlignedBox3d box;
    for (int k = 0; k <= samples; ++k) {
      const double t = k == samples ? T : k * dt;
      for (int j = 0; j < robot.dof(); ++j) q[robot.offset + j] = traj.joint(j).position(t);
      const Eigen::VectorXd now = q.segment(robot.offset, robot.dof());
      if (k > 0) grow = std::max(grow, robotMotionBoundForDelta(robot, (now - previous).cwiseAbs() + pad));
      previous = now;
      world.collide(q, pose_only);
      for (int l = 0; l < static_cast<int>(robot.links.size()); ++l)
        for (int s = 0; s < static_cast<int>(robot.links[l].shapes.size()); ++s) {
          const Eigen::Isometry3d& pose = world.shapePose(r, l, s);
          const Eigen::Vector3d half = pose.linear().cwiseAbs() * robot.links[l].shapes[s].shape.halfExtents();
          box.extend(pose.translation() - half);
          box.extend(pose.translation() + half);
        }
    }
    box.min().array() -= grow;
    box.max().array() += grow;
    boxes[r] = box;
  }
  return boxes;
}

double boxDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  if (a.isEmpty() || b.isEmpty()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

std::vector<std::pair<int, int>> interactingPairs(const std::vector<Eigen::AlignedBox3d>& boxes, double margin) {
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(boxes.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (boxDistance(boxes[a], boxes[b]) < margin + 1e-9) pairs.emplace_back(a, b);
  return pairs;
}

}  // namespace multiarm::planning::certification
