#include "multiarm/planning/motion_bound.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::planning {

namespace {

using Eigen::Ref;
using Eigen::VectorXd;

/// Displacement bound of the points of one collision link: Σ_{i <= dof(L)} |Δq_i| c_i(L), with
/// c_i = 1 for a prismatic joint and the lever arm bound for a revolute one (see the header).
/// When `revolute_only_to` >= 0, joints i <= revolute_only_to count only if revolute (the
/// prismatic ones move both links of a same-robot pair alike) — used for self pairs.
/// Number of leading joints 0..k-1 of @p chain that are prismatic along distinct coordinate
/// axes of one frame (no rotation between them, nothing revolute above them): they translate
/// every link by the vector Σ Δq_i u_i with orthonormal u_i, of length (Σ Δq_i²)^½ exactly —
/// a gantry's x, y, z — where the joint-by-joint sum Σ |Δq_i| would overestimate it up to √3 times.
int leadingOrthogonalPrismatic(const kinematics::Chain& chain) noexcept {
  bool seen[3] = {false, false, false};
  int lead = 0;
  for (const kinematics::DofJoint& j : chain.dofJoints()) {
    if (!j.prismatic || j.axis_index < 0 || j.axis_index > 2 || seen[j.axis_index]) break;
    if (lead > 0 && j.offset_rotates) break;  // the first joint's offset rotates all axes alike
    seen[j.axis_index] = true;
    ++lead;
  }
  return lead;
}

double linkBound(const scene::Robot& robot, int link, const Ref<const VectorXd>& abs_delta,
                 const Ref<const VectorXd>& extent, int revolute_only_to = -1) noexcept {
  const kinematics::Chain& chain = robot.chain;
  const kinematics::ChainLink& cl = chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(link)].chain_link)];
  if (cl.dof < 0) return 0.0;  // fixed to the robot's base
  const auto& joints = chain.dofJoints();
  const int lead = leadingOrthogonalPrismatic(chain);
  // Walk from the link's own joint up to the root, growing the lever arm as we go.
  double lever = cl.dof_offset.translation().norm() + linkOriginRadius(robot, link);
  double total = 0.0, lead_squared = 0.0;
  for (int i = cl.dof; i >= 0; --i) {
    const kinematics::DofJoint& j = joints[static_cast<std::size_t>(i)];
    if (j.prismatic) {
      if (i > revolute_only_to) {
        if (i < lead) {
          lead_squared += abs_delta[i] * abs_delta[i];
        } else {
          total += abs_delta[i];
        }
      }
      lever += extent[i];  // joint i's own travel separates joint i-1's axis from the link
    } else {
      total += abs_delta[i] * lever;
    }
    lever += j.parent_offset.translation().norm();
  }
  return total + std::sqrt(lead_squared);
}

void checkRobotSize(const scene::Robot& robot, Eigen::Index size, const char* what) {
  if (size != robot.dof()) {
    throw Error(std::string(what) + ": robot '" + robot.name + "' has " + std::to_string(robot.dof()) +
                " joints, got a vector of " + std::to_string(size));
  }
}

VectorXd limitExtent(const scene::Robot& robot) {
  return robot.lower.cwiseAbs().cwiseMax(robot.upper.cwiseAbs());
}

double selfBound(const scene::Scene& scene, int r, const Ref<const VectorXd>& abs_delta,
                 const Ref<const VectorXd>& extent) {
  const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
  const int n = static_cast<int>(robot.links.size());
  double best = 0.0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (scene.isAllowed(scene::BodyRef{r, a, -1}, scene::BodyRef{r, b, -1})) continue;
      const int da = robot.chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(a)].chain_link)].dof;
      const int db = robot.chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(b)].chain_link)].dof;
      // Joints above both links: prismatic ones translate both alike and do not count.
      const int common = std::min(da, db);
      best = std::max(best, linkBound(robot, a, abs_delta, extent, common) +
                                linkBound(robot, b, abs_delta, extent, common));
    }
  }
  return best;
}

MotionBoundResult assemble(const scene::Scene& scene, const VectorXd& abs_delta, const VectorXd& extent) {
  MotionBoundResult out;
  const int n = scene.robotCount();
  out.robot.resize(static_cast<std::size_t>(n));
  out.self.resize(static_cast<std::size_t>(n));
  for (int r = 0; r < n; ++r) {
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
    const auto d = abs_delta.segment(robot.offset, robot.dof());
    const auto e = extent.segment(robot.offset, robot.dof());
    out.robot[static_cast<std::size_t>(r)] = robotDisplacementBound(robot, d, e);
    out.self[static_cast<std::size_t>(r)] = selfBound(scene, r, d, e);
    out.obstacle = std::max(out.obstacle, out.robot[static_cast<std::size_t>(r)]);
    out.self_max = std::max(out.self_max, out.self[static_cast<std::size_t>(r)]);
  }
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      out.robot_robot = std::max(out.robot_robot, out.robot[static_cast<std::size_t>(a)] + out.robot[static_cast<std::size_t>(b)]);
    }
  }
  return out;
}

void checkCompositeSize(const scene::Scene& scene, Eigen::Index size, const char* what) {
  if (size != scene.totalDof()) {
    throw Error(std::string(what) + ": scene '" + scene.name() + "' has " + std::to_string(scene.totalDof()) +
                " joints in all, got a vector of " + std::to_string(size));
  }
}

}  // namespace

double linkOriginRadius(const scene::Robot& robot, int link) {
  double radius = 0.0;
  for (const scene::CollisionShape& s : robot.links[static_cast<std::size_t>(link)].shapes) {
    radius = std::max(radius, s.origin.translation().norm() + s.shape.boundingRadius());
  }
  return radius;
}

double robotDisplacementBound(const scene::Robot& robot, const Ref<const VectorXd>& abs_delta,
                              const Ref<const VectorXd>& prismatic_extent) noexcept {
  double best = 0.0;
  for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
    best = std::max(best, linkBound(robot, l, abs_delta, prismatic_extent));
  }
  return best;
}

double robotSelfDisplacementBound(const scene::Scene& scene, int robot, const Ref<const VectorXd>& abs_delta,
                                  const Ref<const VectorXd>& prismatic_extent) {
  return selfBound(scene, robot, abs_delta, prismatic_extent);
}

double robotMotionBound(const scene::Robot& robot, const Ref<const VectorXd>& qa, const Ref<const VectorXd>& qb) {
  checkRobotSize(robot, qa.size(), "robotMotionBound");
  checkRobotSize(robot, qb.size(), "robotMotionBound");
  const VectorXd delta = (qb - qa).cwiseAbs();
  const VectorXd extent = qa.cwiseAbs().cwiseMax(qb.cwiseAbs());  // |q_j(s)| peaks at an end of a straight segment
  return robotDisplacementBound(robot, delta, extent);
}

double robotMotionBoundForDelta(const scene::Robot& robot, const Ref<const VectorXd>& abs_delta) {
  checkRobotSize(robot, abs_delta.size(), "robotMotionBoundForDelta");
  return robotDisplacementBound(robot, abs_delta.cwiseAbs(), limitExtent(robot));
}

MotionBoundResult motionBound(const scene::Scene& scene, const Ref<const VectorXd>& qa, const Ref<const VectorXd>& qb) {
  checkCompositeSize(scene, qa.size(), "motionBound");
  checkCompositeSize(scene, qb.size(), "motionBound");
  return assemble(scene, (qb - qa).cwiseAbs(), qa.cwiseAbs().cwiseMax(qb.cwiseAbs()));
}

MotionBoundResult motionBoundForDelta(const scene::Scene& scene, const Ref<const VectorXd>& abs_delta) {
  checkCompositeSize(scene, abs_delta.size(), "motionBoundForDelta");
  VectorXd extent(scene.totalDof());
  for (const scene::Robot& robot : scene.robots()) extent.segment(robot.offset, robot.dof()) = limitExtent(robot);
  return assemble(scene, abs_delta.cwiseAbs(), extent);
}

}  // namespace multiarm::planning
