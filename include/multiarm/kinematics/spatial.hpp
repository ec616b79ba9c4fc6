#pragma once
/// @file
/// Spatial vectors ordered (angular; linear) as in the thesis (eq. 2.3), and the
/// skew-symmetric cross-product matrix.

#include <Eigen/Core>

namespace multiarm::kinematics {

using SpatialVector = Eigen::Matrix<double, 6, 1>;  ///< [ω (rad/s); v (m/s)]
using SpatialMatrix = Eigen::Matrix<double, 6, 6>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;  ///< rows ωx ωy ωz vx vy vz

/// The matrix â with â b = a × b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

}  // namespace multiarm::kinematics
