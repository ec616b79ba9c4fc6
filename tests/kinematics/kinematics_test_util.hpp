#pragma once
// Helpers for the kinematics tests: seeded random configurations inside the limits,
// and the tip Jacobian by central finite differences of the forward kinematics.

#include <Eigen/Geometry>
#include <algorithm>
#include <random>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics::test {

/// A configuration drawn uniformly inside the limits, shrunk by `margin` (fraction of the range)
/// at both ends; infinite limits are treated as ±π.
inline Eigen::VectorXd randomConfiguration(const Chain& chain, std::mt19937& rng, double margin = 0.02) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const double lo = std::max(chain.lowerLimits()[i], -3.14159);
    const double hi = std::min(chain.upperLimits()[i], 3.14159);
    const double pad = margin * (hi - lo);
    q[i] = std::uniform_real_distribution<double>(lo + pad, hi - pad)(rng);
  }
  return q;
}

/// Angular velocity ω with R(q + ε e_i) ≈ (I + ε ω̂) R(q): the vee of the log of Rplus Rminusᵀ / (2ε).
inline Jacobian finiteDifferenceJacobian(const Chain& chain, const Eigen::VectorXd& q, double eps = 1e-6) {
  Jacobian j(6, chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += eps;
    qm[i] -= eps;
    const Eigen::Isometry3d tp = forwardKinematics(chain, qp).tip_pose;
    const Eigen::Isometry3d tm = forwardKinematics(chain, qm).tip_pose;
    const Eigen::AngleAxisd delta(Eigen::Matrix3d(tp.linear() * tm.linear().transpose()));
    j.col(i).head<3>() = delta.axis() * delta.angle() / (2.0 * eps);
    j.col(i).tail<3>() = (tp.translation() - tm.translation()) / (2.0 * eps);
  }
  return j;
}

}  // namespace multiarm::kinematics::test
