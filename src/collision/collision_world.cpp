#include "multiarm/collision/collision_world.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/sin_cos.hpp"
#include "world_workspace.hpp"

namespace multiarm::collision {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

using detail::Body;
using detail::Group;
using detail::inMask;
using detail::ModelData;

void CollisionWorld::Workspace::reserve(const ModelData& m) {
  active.reserve(m.max_rows);
  lanes.resize(m.max_lanes);
  lanes.flagged.reserve(m.max_rows);
  robot_active.reserve(m.max_rows);
  robot_lanes.resize(m.max_lanes);
  robot_lanes.flagged.reserve(m.max_rows);
  fcl.contacts.reserve(8);
}

CollisionWorld::CollisionWorld(std::shared_ptr<const CollisionModel> model) : model_(std::move(model)) {
  if (!model_) throw Error("collision world: no collision model (a null model pointer)");
  const ModelData& m = model_->data();
  const auto& robots = model_->scene().robots();
  work_ = std::make_unique<Workspace>();
  Workspace& w = *work_;
  for (const auto& robot : robots) {
    w.joint_frames.emplace_back(robot.chain.dof(), Eigen::Isometry3d::Identity());
    w.posed_q.emplace_back(Eigen::VectorXd::Zero(robot.dof()));
    w.has_posed_q.push_back(0);
    w.link_world.emplace_back(robot.links.size(), Eigen::Isometry3d::Identity());
    w.tip_world.push_back(robot.base);
  }
  const int n = static_cast<int>(m.bodies.size());
  w.pose.resize(n);
  w.aabb_half.resize(n);
  w.columns.resize(n);
  // Every shape at the model's rest pose: the constant ones (obstacles, shapes on a robot's
  // root) keep it; posing overwrites what moves.
  for (int k = 0; k < n; ++k) {
    const Body& b = m.bodies[k];
    w.pose[k] = b.rest_pose;
    w.aabb_half[k] = b.rest_aabb_half;
    detail::BodyColumns& c = w.columns;
    const Eigen::Matrix3d r = b.aligned_box ? Eigen::Matrix3d(Eigen::Matrix3d::Identity()) : b.rest_pose.linear();
    const Eigen::Vector3d h = b.aligned_box ? b.rest_aabb_half : b.half;
    for (int e = 0; e < 9; ++e) c.r[e][k] = r(e / 3, e % 3);
    c.hx[k] = h.x();
    c.hy[k] = h.y();
    c.hz[k] = h.z();
    c.ax[k] = b.rest_aabb_half.x();
    c.ay[k] = b.rest_aabb_half.y();
    c.az[k] = b.rest_aabb_half.z();
    c.radius[k] = b.radius;
    c.box[k] = b.kind == scene::ShapeKind::Box ? 1.0 : 0.0;
    c.aligned[k] = b.aligned_box ? 1.0 : 0.0;
    c.cx[k] = b.rest_pose.translation().x();
    c.cy[k] = b.rest_pose.translation().y();
    c.cz[k] = b.rest_pose.translation().z();
  }
  w.repose.assign(robots.size(), 0);
  // The joints about a coordinate axis (sinCos's angles), padded to whole vectors of the widest
  // SIMD target (sinCos then has no tail to copy).
  std::size_t axis_joints = 0;
  for (const auto& robot : robots) {
    for (const auto& d : robot.chain.dofJoints()) axis_joints += d.turnsAboutCoordinateAxis() ? 1 : 0;
  }
  axis_joints = (axis_joints + 7) / 8 * 8;
  w.angles.assign(axis_joints, 1.0);
  w.sin_q.assign(axis_joints, 0.0);
  w.cos_q.assign(axis_joints, 1.0);
  w.angle_first.assign(robots.size(), 0);
  w.robot_min.assign(robots.size(), Eigen::Vector3d::Zero());
  w.robot_max.assign(robots.size(), Eigen::Vector3d::Zero());
  w.reserve(m);
  // Pose at the rest configuration so linkPose/tipPose are defined before any query.
  pose(m.rest_q, ~std::uint64_t{0});
}

CollisionWorld::CollisionWorld(const scene::Scene& scene) : CollisionWorld(CollisionModel::build(scene)) {}

CollisionWorld::CollisionWorld(const CollisionWorld& other)
    : model_(other.model_), work_(std::make_unique<Workspace>(*other.work_)) {
  work_->reserve(model_->data());
}

CollisionWorld& CollisionWorld::operator=(const CollisionWorld& other) {
  if (this != &other) {
    model_ = other.model_;
    work_ = std::make_unique<Workspace>(*other.work_);
    work_->reserve(model_->data());
  }
  return *this;
}

CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;
CollisionWorld::~CollisionWorld() = default;

void CollisionWorld::checkSize(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const scene::Scene& s = model_->scene();
  if (q.size() != s.totalDof()) {
    throw Error(s.source() + ": a composite joint vector of this scene has " + std::to_string(s.totalDof()) +
                " entries, got " + std::to_string(q.size()));
  }
}

void CollisionWorld::setConfiguration(const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkSize(q);
  pose(q, ~std::uint64_t{0});
}

void CollisionWorld::pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::uint64_t mask) {
  Workspace& w = *work_;
  const ModelData& m = model_->data();
  const auto& robots = model_->scene().robots();
  detail::BodyColumns& col = w.columns;
  double* const cx = col.cx.data();
  double* const cy = col.cy.data();
  double* const cz = col.cz.data();
  // Which robots to pose, and the angles of their joints about a coordinate axis, one after
  // the other (one sinCos call for all wrists).
  const int robot_count = static_cast<int>(robots.size());
  bool any = false;
  int angle_count = 0;
  for (int r = 0; r < robot_count; ++r) {
    w.repose[r] = 0;
    if (!inMask(mask, r)) continue;  // not posed: its joint values may be anything
    const scene::Robot& robot = robots[r];
    const auto qr = q.segment(robot.offset, robot.dof());
    Eigen::VectorXd& last = w.posed_q[r];
    // The same joint values, bit for bit, pose the same shapes (a robot that waits or does not
    // move along a segment): nothing to redo.
    if (w.has_posed_q[r] &&
        std::memcmp(last.data(), qr.data(), sizeof(double) * static_cast<std::size_t>(qr.size())) == 0) {
      continue;
    }
    last = qr;
    w.has_posed_q[r] = 1;
    w.repose[r] = 1;
    any = true;
    w.angle_first[r] = angle_count;
    const auto& dofs = robot.chain.dofJoints();
    for (int i = 0; i < robot.dof(); ++i) {
      const kinematics::DofJoint& d = dofs[static_cast<std::size_t>(i)];
      if (d.turnsAboutCoordinateAxis()) w.angles[angle_count++] = d.axis_sign * qr[i];
    }
  }
  if (!any) return;
  // Whole vectors: the entries past angle_count are earlier angles or the initial 1.
  kinematics::sinCos(w.angles.data(), std::min((angle_count + 7) / 8 * 8, static_cast<int>(w.angles.size())),
                     w.sin_q.data(), w.cos_q.data());
  for (int r = 0; r < robot_count; ++r) {
    if (!w.repose[r]) continue;
    const scene::Robot& robot = robots[r];
    const auto qr = q.segment(robot.offset, robot.dof());
    kinematics::forwardKinematicsJointFrames(robot.chain, qr, w.sin_q.data() + w.angle_first[r],
                                             w.cos_q.data() + w.angle_first[r], w.joint_frames[r]);
    const detail::RobotPosing& rp = m.posing[r];
    int frame_dof = -1;  // the joint frame in the world last computed (shapes on one joint share it)
    // Plain arrays (column-major 3x3) rather than Eigen temporaries: Eigen's paired loads of a
    // matrix it has just stored in other pairs stalled store forwarding here.
    double fr[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, ft[3] = {0, 0, 0};
    const double* br = rp.base_r.data();
    double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};  // robot AABB
    for (int k = rp.first_body; k < rp.first_body + rp.body_count; ++k) {
      const Body& b = m.bodies[k];
      Eigen::Isometry3d& out = w.pose[k];
      if (b.attach_dof >= 0) {
        const Eigen::Isometry3d& f = w.joint_frames[r][b.attach_dof];
        const double* fl = f.linear().data();  // an Isometry3d's 4x4 storage: columns of 4
        const double* fp = f.translation().data();
        double t[3];
        if (b.fixed_rotation) {
          // Below the prismatic prefix only: a pure translation of the rest pose.
          for (int i = 0; i < 3; ++i) t[i] = br[i] * fp[0] + br[3 + i] * fp[1] + br[6 + i] * fp[2] + b.fixed_offset[i];
        } else {
          if (frame_dof != b.attach_dof) {
            for (int j = 0; j < 3; ++j) {
              for (int i = 0; i < 3; ++i) {
                fr[3 * j + i] = br[i] * fl[4 * j] + br[3 + i] * fl[4 * j + 1] + br[6 + i] * fl[4 * j + 2];
              }
            }
            for (int i = 0; i < 3; ++i) {
              ft[i] = br[i] * fp[0] + br[3 + i] * fp[1] + br[6 + i] * fp[2] + rp.base_t[i];
            }
            frame_dof = b.attach_dof;
          }
          double rot[9];
          if (b.attach_rotates) {
            const double* ar = b.attach_r.data();
            for (int j = 0; j < 3; ++j) {
              for (int i = 0; i < 3; ++i) {
                rot[3 * j + i] = fr[i] * ar[3 * j] + fr[3 + i] * ar[3 * j + 1] + fr[6 + i] * ar[3 * j + 2];
              }
            }
          } else {
            for (int e = 0; e < 9; ++e) rot[e] = fr[e];
          }
          const double* at = b.attach_t.data();
          const double* h = b.half.data();
          double* ah = w.aabb_half[k].data();
          for (int i = 0; i < 3; ++i) {
            t[i] = ft[i] + (fr[i] * at[0] + fr[3 + i] * at[1] + fr[6 + i] * at[2]);
            ah[i] = std::abs(rot[i]) * h[0] + std::abs(rot[3 + i]) * h[1] + std::abs(rot[6 + i]) * h[2];
            for (int j = 0; j < 3; ++j) {
              out.linear()(i, j) = rot[3 * j + i];
              col.r[3 * i + j][k] = rot[3 * j + i];
            }
          }
          col.ax[k] = ah[0];
          col.ay[k] = ah[1];
          col.az[k] = ah[2];
        }
        for (int i = 0; i < 3; ++i) out.translation()[i] = t[i];
        cx[k] = t[0];
        cy[k] = t[1];
        cz[k] = t[2];
      }
      const double* c = out.translation().data();
      const double* ah = w.aabb_half[k].data();
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], c[i] - ah[i]);
        hi[i] = std::max(hi[i], c[i] + ah[i]);
      }
    }
    w.robot_min[r] = Eigen::Vector3d(lo[0], lo[1], lo[2]);
    w.robot_max[r] = Eigen::Vector3d(hi[0], hi[1], hi[2]);
  }
}

void detail::activeRows(const CollisionWorld::Workspace& w, const std::vector<Group>& groups, const RowSet& set,
                        std::uint64_t mask, double margin, std::vector<int>& active) {
  active.clear();
  for (const Group& gr : groups) {
    if (!inMask(mask, gr.robot) || (gr.other_robot >= 0 && !inMask(mask, gr.other_robot))) continue;
    if (std::isfinite(margin)) {
      if (gr.other_robot >= 0 && separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot],
                                               w.robot_min[gr.other_robot], w.robot_max[gr.other_robot], margin)) {
        continue;
      }
      if (gr.other_body >= 0) {
        const Eigen::Vector3d& c = w.pose[gr.other_body].translation();
        const Eigen::Vector3d& h = w.aabb_half[gr.other_body];
        if (separatedAabb(w.robot_min[gr.robot], w.robot_max[gr.robot], c - h, c + h, margin)) continue;
      }
    }
    for (int r = gr.row_begin; r < gr.row_end; ++r) {
      if (gr.other_robot >= 0 && std::isfinite(margin)) {
        // A link of one robot against the other robot: its AABB against that robot's.
        const int f = set.rows[r].fixed;
        const Eigen::Vector3d& c = w.pose[f].translation();
        const Eigen::Vector3d& h = w.aabb_half[f];
        if (separatedAabb(c - h, c + h, w.robot_min[gr.other_robot], w.robot_max[gr.other_robot], margin)) continue;
      }
      active.push_back(r);
    }
  }
}

namespace {

/// Reports pair (i, j) as the result's first pair; returns true.
bool report(const ModelData& m, int i, int j, CollisionResult& result) {
  result.first_a = m.bodies[i].ref;
  result.first_b = m.bodies[j].ref;
  return true;
}

/// The rows' lanes scanned (the flagged rows, in order) for the first pair `decide` finds.
template <typename Decide>
bool firstPair(const detail::RowSet& set, const std::vector<int>& active, const detail::LaneResults& lanes,
               Decide&& decide) {
  for (const int a : lanes.flagged) {
    const detail::Row& row = set.rows[active[a]];
    for (int k = 0; k < row.count; ++k) {
      const double status = lanes.value[row.lanes + k];
      if (status == 0.0) continue;
      int i, j;
      detail::rowPair(row, k, i, j);
      if (decide(status, i, j)) return true;
    }
  }
  return false;
}

/// One category of pairs through the SIMD contact scan, then, in the model's pair order, the
/// first pair the scan found touching or that the exact scalar test finds so.
bool contactIn(const ModelData& m, CollisionWorld::Workspace& w, const std::vector<Group>& groups,
               const detail::RowSet& set, std::uint64_t mask, CollisionResult& result) {
  detail::activeRows(w, groups, set, mask, 0.0, w.active);
  if (w.active.empty()) return false;
  detail::scanRows(w.columns, set, w.active.data(), static_cast<int>(w.active.size()), 0.0, detail::ScanMode::Contact,
                   w.lanes);
  return firstPair(set, w.active, w.lanes, [&](double status, int i, int j) {
    if (status == 1.0) return report(m, i, j, result);
    ++result.narrow_phase_checks;
    return detail::shapesIntersect(w.posed(m, i), w.posed(m, j), w.fcl) && report(m, i, j, result);
  });
}

}  // namespace

CollisionResult CollisionWorld::collide(const Eigen::Ref<const Eigen::VectorXd>& q, const CollisionRequest& request) {
  checkSize(q);
  const std::uint64_t mask = request.robots;
  pose(q, mask);
  Workspace& w = *work_;
  const ModelData& m = model_->data();
  const double margin = model_->scene().safetyDistance();
  const bool safety = request.enforce_safety_distance && request.robot_robot && margin > 0.0;
  CollisionResult result;
  auto distanceBelowMargin = [&](int i, int j) {
    Eigen::Vector3d pa, pb;
    return detail::shapeDistance(w.posed(m, i), w.posed(m, j), 0.0, pa, pb, result.narrow_phase_checks, w.fcl) < margin;
  };
  // Robot-robot pairs: with a safety distance, one scan answers contact and the margin (the
  // margin's lanes kept for after the other categories' contact scans).
  bool contact = false;
  if (safety) {
    detail::activeRows(w, m.robot_groups, m.robot_rows, mask, margin, w.robot_active);
    detail::scanRows(w.columns, m.robot_rows, w.robot_active.data(), static_cast<int>(w.robot_active.size()), margin,
                     detail::ScanMode::ContactAndMargin, w.robot_lanes);
    contact = firstPair(m.robot_rows, w.robot_active, w.robot_lanes, [&](double status, int i, int j) {
      if (status == 1.0) return report(m, i, j, result);
      if (status != 4.0) return false;
      ++result.narrow_phase_checks;
      return detail::shapesIntersect(w.posed(m, i), w.posed(m, j), w.fcl) && report(m, i, j, result);
    });
  } else if (request.robot_robot) {
    contact = contactIn(m, w, m.robot_groups, m.robot_rows, mask, result);
  }
  if (contact || (request.obstacles && contactIn(m, w, m.obstacle_groups, m.obstacle_rows, mask, result)) ||
      (request.self_collision && contactIn(m, w, m.self_groups, m.self_rows, mask, result))) {
    result.in_collision = true;
    if (request.enforce_safety_distance && result.first_a.isRobot() && result.first_b.isRobot() &&
        result.first_a.robot != result.first_b.robot) {
      result.safety_violation = true;  // contact between robots violates any safety distance
    }
    return result;
  }
  // Safety distance: pairs of different robots nearer than the margin by the bounds, or by the
  // exact distance where the bounds (spheres and AABBs, then the separating axes) cannot tell.
  if (safety) {
    result.safety_violation = firstPair(m.robot_rows, w.robot_active, w.robot_lanes, [&](double status, int i, int j) {
      return (status == 3.0 || distanceBelowMargin(i, j)) && report(m, i, j, result);
    });
  }
  return result;
}

const Eigen::Isometry3d& CollisionWorld::linkPose(int robot, int link) const {
  const scene::Scene& s = model_->scene();
  if (robot < 0 || robot >= s.robotCount() || link < 0 || link >= static_cast<int>(work_->link_world[robot].size())) {
    throw Error(s.source() + ": no collision link " + std::to_string(link) + " of robot " + std::to_string(robot));
  }
  const scene::Robot& r = s.robots()[robot];
  work_->link_world[robot][link] =
      r.base * kinematics::linkPoseFromJointFrames(r.chain, work_->joint_frames[robot], r.links[link].chain_link);
  return work_->link_world[robot][link];
}

const Eigen::Isometry3d& CollisionWorld::tipPose(int robot) const {
  const scene::Scene& s = model_->scene();
  if (robot < 0 || robot >= s.robotCount()) throw Error(s.source() + ": no robot " + std::to_string(robot));
  const scene::Robot& r = s.robots()[robot];
  work_->tip_world[robot] = r.base * kinematics::tipPoseFromJointFrames(r.chain, work_->joint_frames[robot]);
  return work_->tip_world[robot];
}

const Eigen::Isometry3d& CollisionWorld::shapePose(int robot, int link, int shape) const {
  const scene::Scene& s = model_->scene();
  if (robot < 0 || robot >= s.robotCount() || link < 0 || link >= static_cast<int>(s.robots()[robot].links.size()) ||
      shape < 0 || shape >= static_cast<int>(s.robots()[robot].links[link].shapes.size())) {
    throw Error(s.source() + ": no collision shape " + std::to_string(shape) + " of link " + std::to_string(link) +
                " of robot " + std::to_string(robot));
  }
  return work_->pose[model_->data().link_first_body[robot][link] + shape];
}

}  // namespace multiarm::collision
