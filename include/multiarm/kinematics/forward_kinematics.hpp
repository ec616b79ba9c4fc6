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
  Eigen::Isometry3d tip_pose = Eigen::Isometry3d::Identity();
};

/// Allocates and fills a result. @throws multiarm::Error when q.size() != chain.dof().
ForwardKinematicsResult forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Hot path: fills a result already sized by a previous call (or by makeForwardKinematicsResult);
/// does not allocate. q.size() must equal chain.dof() (checked only in debug builds).
void forwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                       ForwardKinematicsResult& result) noexcept;

/// A result sized for chain, for the hot path.
ForwardKinematicsResult makeForwardKinematicsResult(const Chain& chain);

}  // namespace multiarm::kinematics
