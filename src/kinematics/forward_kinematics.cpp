#include "multiarm/kinematics/forward_kinematics.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/sin_cos.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics {

Eigen::Matrix3d rodrigues(const Eigen::Vector3d& k, double angle) noexcept {
  const double s = std::sin(angle);
  const double c1 = 1.0 - std::cos(angle);
  // k̂² = k kᵀ - I for a unit k.
  Eigen::Matrix3d r = c1 * (k * k.transpose());
  r.diagonal().array() += 1.0 - c1;
  r(0, 1) -= s * k.z();
  r(1, 0) += s * k.z();
  r(0, 2) += s * k.y();
  r(2, 0) -= s * k.y();
  r(1, 2) -= s * k.x();
  r(2, 1) += s * k.x();
  return r;
}

ForwardKinematicsResult makeForwardKinematicsResult(const Chain& chain) {
  ForwardKinematicsResult r;
  r.body_frames.assign(chain.bodyCount(), Eigen::Isometry3d::Identity());
  r.link_poses.assign(chain.links().size(), Eigen::Isometry3d::Identity());
  r.dof_frames.assign(chain.dof(), Eigen::Isometry3d::Identity());
  return r;
}

namespace {

/// The joint-frame recursion; sinCosOf(i, s, c) gives the sine and cosine of axis_sign * q[i]
/// for a joint about a coordinate axis.
template <typename SinCosOf>
void jointFrames(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                 std::vector<Eigen::Isometry3d>& dof_frames, SinCosOf&& sinCosOf) noexcept {
  assert(q.size() == chain.dof());
  assert(static_cast<int>(dof_frames.size()) == chain.dof());
  const auto& dofs = chain.dofJoints();
  const int n = chain.dof();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  // Until the first rotation (a gantry's prismatic prefix) rot is I: offsets and axes add as
  // they are, without the products by I (which differ from them only in the sign of zeros).
  bool identity = true;
  for (int i = 0; i < n; ++i) {
    const DofJoint& d = dofs[i];
    // frame_i = frame_{i-1} * parent_offset * motion(q_i)
    if (identity) {
      pos += d.parent_offset.translation();
      if (d.offset_rotates) {
        rot = d.parent_offset.linear();
        identity = false;
      }
    } else {
      pos.noalias() += rot * d.parent_offset.translation();
      if (d.offset_rotates) rot = (rot * d.parent_offset.linear()).eval();
    }
    if (d.prismatic) {
      if (identity) {
        pos += d.local_axis * q[i];
      } else {
        pos.noalias() += rot * (d.local_axis * q[i]);
      }
    } else if (d.turnsAboutCoordinateAxis()) {
      // Rodrigues about a coordinate axis: only the other two columns mix.
      double s, c;
      sinCosOf(i, s, c);
      const int a = (d.axis_index + 1) % 3, b = (d.axis_index + 2) % 3;
      const Eigen::Vector3d ca = rot.col(a), cb = rot.col(b);
      rot.col(a) = c * ca + s * cb;
      rot.col(b) = c * cb - s * ca;
      identity = false;
    } else {
      rot = (rot * rodrigues(d.local_axis, q[i])).eval();
      identity = false;
    }
    Eigen::Isometry3d& f = dof_frames[i];
    f.linear() = rot;
    f.translation() = pos;
  }
}

}  // namespace

void forwardKinematicsJointFrames(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  std::vector<Eigen::Isometry3d>& dof_frames) noexcept {
  const auto& dofs = chain.dofJoints();
  jointFrames(chain, q, dof_frames, [&](int i, double& s, double& c) {
    const double angle = dofs[i].axis_sign * q[i];
    sinCos(&angle, 1, &s, &c);
  });
}

void forwardKinematicsJointFrames(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, const double* sin_q,
                                  const double* cos_q, std::vector<Eigen::Isometry3d>& dof_frames) noexcept {
  int next = 0;  // the joints about a coordinate axis come in q order
  jointFrames(chain, q, dof_frames, [&](int, double& s, double& c) {
    s = sin_q[next];
    c = cos_q[next];
    ++next;
  });
}

Eigen::Isometry3d linkPoseFromJointFrames(const Chain& chain, const std::vector<Eigen::Isometry3d>& dof_frames,
                                          int link) noexcept {
  assert(link >= 0 && link < static_cast<int>(chain.links().size()));
  const ChainLink& l = chain.links()[static_cast<std::size_t>(link)];
  if (l.dof < 0) return l.dof_offset;
  const Eigen::Isometry3d& f = dof_frames[static_cast<std::size_t>(l.dof)];
  if (l.dof_offset_rotates) return f * l.dof_offset;
  Eigen::Isometry3d pose;
  pose.linear() = f.linear();
  pose.translation() = f.translation() + f.linear() * l.dof_offset.translation();
  return pose;
}

Eigen::Isometry3d tipPoseFromJointFrames(const Chain& chain,
                                         const std::vector<Eigen::Isometry3d>& dof_frames) noexcept {
  const Eigen::Isometry3d& last = dof_frames.back();
  Eigen::Isometry3d tip;
  tip.linear().noalias() = last.linear() * chain.tipOffset().linear();
  tip.translation() = last.translation() + last.linear() * chain.tipOffset().translation();
  return tip;
}

void forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                       ForwardKinematicsResult& result) noexcept {
  forwardKinematicsJointFrames(chain, q, result.dof_frames);
  const auto& bodies = chain.joints();
  for (size_t k = 0; k < bodies.size(); ++k) {
    result.body_frames[k] = result.dof_frames[bodies[k].first_dof + bodies[k].dof_count - 1];
  }
  for (int l = 0; l < static_cast<int>(chain.links().size()); ++l) {
    result.link_poses[static_cast<std::size_t>(l)] = linkPoseFromJointFrames(chain, result.dof_frames, l);
  }
  result.tip_pose = tipPoseFromJointFrames(chain, result.dof_frames);
}

ForwardKinematicsResult forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != chain.dof()) {
    throw Error(chain.source() + ": forward kinematics needs " + std::to_string(chain.dof()) + " joint values, got " +
                std::to_string(q.size()));
  }
  ForwardKinematicsResult r = makeForwardKinematicsResult(chain);
  forwardKinematics(chain, q, r);
  return r;
}

}  // namespace multiarm::kinematics
