#pragma once
/// @file
/// Forward kinematics of every frame of a Chain (thesis eq. 2.24, Rodrigues' formula).

#include <Eigen/Geometry>
#include <vector>

#include "multiarm/kinematics/chain.hpp"

namespace multiarm::kinematics {

/// Poses in the chain's root frame for one configuration.
struct ForwardKinematicsResult {
  std::vector<Eigen::Isometry3d> body_frames;  ///< frame of each body k (origin O_k), bodyCount() entries
  std::vector<Eigen::Isometry3d> link_poses;   ///< pose of each Chain::links() entry
  /// Child frame of each actuated joint (dof() entries, q order); its rotation times the
  /// joint's local axis is the current world axis h_i, its translation a point on the axis.
  std::vector<Eigen::Isometry3d> dof_frames;
  Eigen::Isometry3d tip_pose = Eigen::Isometry3d::Identity();
};

/// Allocates and fills a result. @throws multiarm::Error when q.size() != chain.dof().
ForwardKinematicsResult forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Hot path: fills a result already sized by a previous call (or by makeForwardKinematicsResult);
/// does not allocate. q.size() must equal chain.dof() (checked only in debug builds).
void forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                       ForwardKinematicsResult& result) noexcept;

/// Hot path of a caller that reads only the actuated joints' child frames (collision posing:
/// every shape hangs on one of them): fills dof_frames (chain.dof() entries, sized by the
/// caller; ForwardKinematicsResult::dof_frames' meaning) and nothing else, so no body frame,
/// link pose or tip is written. The frames are those forwardKinematics computes, bit for bit
/// (it calls this). Does not allocate; sizes are checked only in debug builds.
void forwardKinematicsJointFrames(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  std::vector<Eigen::Isometry3d>& dof_frames) noexcept;

/// The same with the sines and cosines of the joints about a coordinate axis computed by the
/// caller (collision posing: every robot's wrist in one kinematics::sinCos call): sin_q[j] and
/// cos_q[j] are sinCos of axis_sign * q[i] for the j-th such joint i, in q order (one entry per
/// such joint). Gives the frames of the overload above bit for bit.
void forwardKinematicsJointFrames(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q, const double* sin_q,
                                  const double* cos_q, std::vector<Eigen::Isometry3d>& dof_frames) noexcept;

/// Pose of Chain::links()[link] from the joint frames of forwardKinematicsJointFrames (what
/// forwardKinematics stores as link_poses[link]). link must be in range (debug-checked).
Eigen::Isometry3d linkPoseFromJointFrames(const Chain& chain, const std::vector<Eigen::Isometry3d>& dof_frames,
                                          int link) noexcept;

/// The tip's pose from the joint frames (what forwardKinematics stores as tip_pose).
Eigen::Isometry3d tipPoseFromJointFrames(const Chain& chain, const std::vector<Eigen::Isometry3d>& dof_frames) noexcept;

/// Rodrigues' formula (eq. 2.24): rotation by angle about the unit axis k,
/// R = I + sin(angle) k̂ + (1 - cos(angle)) k̂².
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& unit_axis, double angle) noexcept;

/// A result sized for chain, for the hot path.
ForwardKinematicsResult makeForwardKinematicsResult(const Chain& chain);

}  // namespace multiarm::kinematics
