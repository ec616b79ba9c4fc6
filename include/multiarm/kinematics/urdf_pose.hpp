#pragma once
/// @file
/// A urdfdom pose as an Eigen isometry — the one conversion the URDF readers (kinematics'
/// Chain, scene's collision geometry) share. Kept out of chain.hpp so that users of the
/// kinematics API do not see urdfdom types.

#include <urdf_model/pose.h>
#include <Eigen/Geometry>

namespace multiarm::kinematics {

/// The rigid transform of a URDF `<origin xyz rpy>` (rotation normalized).
inline Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

}  // namespace multiarm::kinematics
