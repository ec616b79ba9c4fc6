#include "multiarm/planning/certification/motion_bound.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::certification {

namespace {

using Eigen::Ref;
using Eigen::VectorXd;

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

/// A link's displacement bound in two parts: `lead_squared`, Σ Δq_i² over the leading
/// orthogonal prismatic joints above it (a pure translation, see above), and `rest`, the bound
/// of what the other joints add.
struct LinkBoundParts {
  double rest = 0.0;
  double lead_squared = 0.0;
  int lead_joints = 0;  ///< how many leading joints (0..lead_joints-1) move the link
};

/// Lever arms of one collision link about the joint whose child frame carries it (its own
/// joint): the largest distance of its points from that joint's origin and from its axis. A
/// revolute joint moves a point at exactly |q̇| times its distance from the axis, and the
/// distance from the origin starts the chain of triangle inequalities of the joints above.
/// Boxes by their corners (both distances are convex, so their largest over a box is at a
/// corner), other shapes by their centre plus their bounding radius. At most the
/// |dof_offset| + linkOriginRadius() of the plain bound; for an antenna under a spherical
/// wrist's yaw joint the axis lever is less than half of it.
struct LinkLevers {
  double origin = 0.0;
  double axis = 0.0;
};

LinkLevers linkLevers(const scene::Robot& robot, int link, const kinematics::ChainLink& cl) noexcept {
  const Eigen::Vector3d u = robot.chain.dofJoints()[static_cast<std::size_t>(cl.dof)].local_axis.normalized();
  LinkLevers out;
  auto add = [&](const Eigen::Vector3d& p, double grow) {
    out.origin = std::max(out.origin, p.norm() + grow);
    out.axis = std::max(out.axis, (p - p.dot(u) * u).norm() + grow);
  };
  for (const scene::CollisionShape& s : robot.links[static_cast<std::size_t>(link)].shapes) {
    const Eigen::Isometry3d t = cl.dof_offset * s.origin;
    if (s.shape.kind == scene::ShapeKind::Box) {
      const Eigen::Vector3d h = 0.5 * s.shape.size;
      for (int c = 0; c < 8; ++c) {
        add(t * Eigen::Vector3d(c & 1 ? h.x() : -h.x(), c & 2 ? h.y() : -h.y(), c & 4 ? h.z() : -h.z()), 0.0);
      }
    } else {
      add(t.translation(), s.shape.boundingRadius());
    }
  }
  return out;
}

/// True when revolute joint i and revolute joint i - 1 share their origin (joint i's offset
/// does not translate) and turn about orthogonal axes: joint i's axis in joint i - 1's child
/// frame stays orthogonal to joint i - 1's axis whatever joint i - 1's angle.
bool orthogonalPair(const std::vector<kinematics::DofJoint>& joints, int i) noexcept {
  const kinematics::DofJoint& a = joints[static_cast<std::size_t>(i) - 1];
  const kinematics::DofJoint& b = joints[static_cast<std::size_t>(i)];
  if (a.prismatic || b.prismatic || b.parent_offset.translation().norm() != 0.0) return false;
  return std::abs((b.parent_offset.linear() * b.local_axis).dot(a.local_axis)) <
         1e-12 * b.local_axis.norm() * a.local_axis.norm();
}

/// Displacement bound of the points of one collision link: Σ_{i <= dof(L)} |Δq_i| c_i(L), with
/// c_i = 1 for a prismatic joint and the lever arm bound for a revolute one (see the header),
/// the leading orthogonal prismatic joints counted together. When `revolute_only_to` >= 0,
/// joints i <= revolute_only_to count only if revolute (the prismatic ones move both links of
/// a same-robot pair alike) — used for self pairs. @p levers (the robot's, by link; the
/// straight-segment bounds of motionBound()): the link's lever arms from linkLevers();
/// null: the plain |dof_offset| + linkOriginRadius() for every revolute joint.
LinkBoundParts linkBoundParts(const scene::Robot& robot, int link, const Ref<const VectorXd>& abs_delta,
                              const Ref<const VectorXd>& extent, int revolute_only_to = -1,
                              const LinkLevers* levers = nullptr) noexcept {
  LinkBoundParts out;
  const kinematics::Chain& chain = robot.chain;
  const kinematics::ChainLink& cl =
      chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(link)].chain_link)];
  if (cl.dof < 0) return out;  // fixed to the robot's base
  const auto& joints = chain.dofJoints();
  const int lead = leadingOrthogonalPrismatic(chain);
  out.lead_joints = std::min(lead, cl.dof + 1);
  // Walk from the link's own joint up to the root, growing the lever arm as we go.
  double lever =
      levers != nullptr ? levers[link].origin : cl.dof_offset.translation().norm() + linkOriginRadius(robot, link);
  const double own_axis = levers != nullptr ? levers[link].axis : lever;  // the link's own joint's, if revolute
  for (int i = cl.dof; i >= 0; --i) {
    const kinematics::DofJoint& j = joints[static_cast<std::size_t>(i)];
    if (j.prismatic) {
      if (i > revolute_only_to) {
        if (i < lead) {
          out.lead_squared += abs_delta[i] * abs_delta[i];
        } else {
          out.rest += abs_delta[i];
        }
      }
      lever += extent[i];  // joint i's own travel separates joint i-1's axis from the link
    } else if (levers != nullptr && i < cl.dof && i > 0 && orthogonalPair(joints, i)) {
      // Joints i - 1 and i turn about orthogonal axes through one point (a wrist's roll and
      // pitch): their angular velocities are orthogonal, of length (Δ_{i-1}² + Δ_i²)^½ together.
      out.rest += std::hypot(abs_delta[i - 1], abs_delta[i]) * lever;
      --i;
      lever += joints[static_cast<std::size_t>(i)].parent_offset.translation().norm();  // joint i's is 0
      continue;
    } else {
      out.rest += abs_delta[i] * (i == cl.dof ? own_axis : lever);
    }
    lever += j.parent_offset.translation().norm();
  }
  return out;
}

double linkBound(const scene::Robot& robot, int link, const Ref<const VectorXd>& abs_delta,
                 const Ref<const VectorXd>& extent, int revolute_only_to = -1,
                 const LinkLevers* levers = nullptr) noexcept {
  const LinkBoundParts p = linkBoundParts(robot, link, abs_delta, extent, revolute_only_to, levers);
  return p.rest + std::sqrt(p.lead_squared);
}

void checkRobotSize(const scene::Robot& robot, Eigen::Index size, const char* what) {
  if (size != robot.dof()) {
    throw Error(std::string(what) + ": robot '" + robot.name + "' has " + std::to_string(robot.dof()) +
                " joints, got a vector of " + std::to_string(size));
  }
}

VectorXd limitExtent(const scene::Robot& robot) { return robot.lower.cwiseAbs().cwiseMax(robot.upper.cwiseAbs()); }

double selfBound(const scene::Scene& scene, int r, const Ref<const VectorXd>& abs_delta,
                 const Ref<const VectorXd>& extent, const LinkLevers* levers = nullptr) {
  const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
  const int n = static_cast<int>(robot.links.size());
  double best = 0.0;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      if (scene.isAllowed(scene::BodyRef{r, a, -1}, scene::BodyRef{r, b, -1})) continue;
      const int da =
          robot.chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(a)].chain_link)].dof;
      const int db =
          robot.chain.links()[static_cast<std::size_t>(robot.links[static_cast<std::size_t>(b)].chain_link)].dof;
      // Joints above both links: prismatic ones translate both alike and do not count.
      const int common = std::min(da, db);
      best = std::max(best, linkBound(robot, a, abs_delta, extent, common, levers) +
                                linkBound(robot, b, abs_delta, extent, common, levers));
    }
  }
  return best;
}

/// One collision link's motion along a straight segment: the world-frame translation by its
/// leading prismatic joints [m] and the bound of what its other joints add [m].
struct LinkMotion {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double rest = 0.0;
};

/// All bounds; @p delta (signed q_b - q_a) when the segment's directions are known, else null
/// (robot_robot_relative is then robot_robot). A straight segment (@p delta known) also gets the
/// links' lever arms from linkLevers() (see linkBoundParts()).
MotionBoundResult assemble(const scene::Scene& scene, const VectorXd& abs_delta, const VectorXd& extent,
                           const VectorXd* delta) {
  const bool tight = delta != nullptr;
  MotionBoundResult out;
  const int n = scene.robotCount();
  out.robot.resize(static_cast<std::size_t>(n));
  out.self.resize(static_cast<std::size_t>(n));
  out.robot_pair_relative.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0);
  std::vector<LinkMotion> motions;  // all robots' links, robot by robot
  std::vector<LinkLevers> levers;   // one robot's, by link (tight)
  std::vector<std::size_t> first(static_cast<std::size_t>(n) + 1, 0);
  if (delta != nullptr) {
    std::size_t links = 0;
    for (const scene::Robot& robot : scene.robots()) links += robot.links.size();
    motions.reserve(links);
  }
  for (int r = 0; r < n; ++r) {
    const scene::Robot& robot = scene.robots()[static_cast<std::size_t>(r)];
    const auto d = abs_delta.segment(robot.offset, robot.dof());
    const auto e = extent.segment(robot.offset, robot.dof());
    const auto& joints = robot.chain.dofJoints();
    // The leading block's axes in the world: the base's rotation, then the first joint's offset.
    const Eigen::Matrix3d frame = joints.empty()
                                      ? Eigen::Matrix3d(robot.base.linear())
                                      : Eigen::Matrix3d(robot.base.linear() * joints.front().parent_offset.linear());
    if (tight) {
      // Only links with a revolute joint at or above them use lever arms.
      levers.assign(robot.links.size(), LinkLevers{});
      for (std::size_t l = 0; l < robot.links.size(); ++l) {
        const kinematics::ChainLink& cl = robot.chain.links()[static_cast<std::size_t>(robot.links[l].chain_link)];
        bool revolute = false;
        for (int i = 0; i <= cl.dof; ++i) revolute = revolute || !joints[static_cast<std::size_t>(i)].prismatic;
        if (revolute) levers[l] = linkLevers(robot, static_cast<int>(l), cl);
      }
    }
    double& bound = out.robot[static_cast<std::size_t>(r)];
    for (int l = 0; l < static_cast<int>(robot.links.size()); ++l) {
      const LinkBoundParts p = linkBoundParts(robot, l, d, e, -1, tight ? levers.data() : nullptr);
      bound = std::max(bound, p.rest + std::sqrt(p.lead_squared));
      if (delta == nullptr) continue;
      LinkMotion m;
      m.rest = p.rest;
      Eigen::Vector3d local = Eigen::Vector3d::Zero();
      for (int i = 0; i < p.lead_joints; ++i) {
        const kinematics::DofJoint& j = joints[static_cast<std::size_t>(i)];
        local[j.axis_index] += j.axis_sign * (*delta)[robot.offset + i];
      }
      m.translation = frame * local;
      motions.push_back(m);
    }
    first[static_cast<std::size_t>(r) + 1] = motions.size();
    out.self[static_cast<std::size_t>(r)] = selfBound(scene, r, d, e, tight ? levers.data() : nullptr);
    out.obstacle = std::max(out.obstacle, bound);
    out.self_max = std::max(out.self_max, out.self[static_cast<std::size_t>(r)]);
  }
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double sum = out.robot[static_cast<std::size_t>(a)] + out.robot[static_cast<std::size_t>(b)];
      out.robot_robot = std::max(out.robot_robot, sum);
      const std::size_t ab = static_cast<std::size_t>(a * n + b), ba = static_cast<std::size_t>(b * n + a);
      out.robot_pair_relative[ab] = out.robot_pair_relative[ba] = sum;
      if (delta == nullptr) continue;
      // Two points of different robots close in by at most the difference of their
      // translations plus both rests.
      double pair = 0.0;
      for (std::size_t i = first[static_cast<std::size_t>(a)]; i < first[static_cast<std::size_t>(a) + 1]; ++i) {
        for (std::size_t k = first[static_cast<std::size_t>(b)]; k < first[static_cast<std::size_t>(b) + 1]; ++k) {
          pair = std::max(pair,
                          (motions[i].translation - motions[k].translation).norm() + motions[i].rest + motions[k].rest);
        }
      }
      out.robot_pair_relative[ab] = out.robot_pair_relative[ba] = std::min(pair, sum);
      out.robot_robot_relative = std::max(out.robot_robot_relative, std::min(pair, sum));
    }
  }
  if (delta == nullptr) out.robot_robot_relative = out.robot_robot;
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
  checkCompositeSize(scene, qa.size(), "motionBound (the segment's start qa)");
  checkCompositeSize(scene, qb.size(), "motionBound (the segment's end qb)");
  const VectorXd delta = qb - qa;
  return assemble(scene, delta.cwiseAbs(), qa.cwiseAbs().cwiseMax(qb.cwiseAbs()), &delta);
}

double robotRobotMotionBound(const scene::Scene& scene, const Ref<const VectorXd>& qa, const Ref<const VectorXd>& qb) {
  checkCompositeSize(scene, qa.size(), "robotRobotMotionBound");
  checkCompositeSize(scene, qb.size(), "robotRobotMotionBound");
  return motionBound(scene, qa, qb).robot_robot_relative;
}

MotionBoundResult motionBoundForDelta(const scene::Scene& scene, const Ref<const VectorXd>& abs_delta) {
  checkCompositeSize(scene, abs_delta.size(), "motionBoundForDelta");
  VectorXd extent(scene.totalDof());
  for (const scene::Robot& robot : scene.robots()) extent.segment(robot.offset, robot.dof()) = limitExtent(robot);
  return assemble(scene, abs_delta.cwiseAbs(), extent, nullptr);
}

}  // namespace multiarm::planning::certification
