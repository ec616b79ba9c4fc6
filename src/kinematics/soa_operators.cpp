#include "multiarm/kinematics/soa_operators.hpp"

#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::kinematics {

SpatialMatrix rigidTransformOperator(const Eigen::Vector3d& l) {
  SpatialMatrix m = SpatialMatrix::Identity();
  m.block<3, 3>(3, 0) = -skew(l);
  return m;
}

SoaOperators soaOperators(const Chain& chain, const ForwardKinematicsResult& fk) {
  const int n = chain.bodyCount();
  const auto& bodies = chain.joints();
  const auto& dofs = chain.dofJoints();
  SoaOperators ops;
  ops.tip_point = fk.tip_pose.translation();
  ops.body_origins.resize(n);
  for (int k = 0; k < n; ++k) ops.body_origins[k] = fk.body_frames[k].translation();

  ops.phi = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j <= k; ++j) {
      ops.phi.block<6, 6>(6 * k, 6 * j) = rigidTransformOperator(ops.body_origins[k] - ops.body_origins[j]);
    }
  }
  ops.H = Eigen::MatrixXd::Zero(6 * n, chain.dof());
  for (int k = 0; k < n; ++k) {
    const Joint& b = bodies[k];
    for (int c = 0; c < b.dof_count; ++c) {
      const int i = b.first_dof + c;
      const Eigen::Vector3d h = fk.dof_frames[i].linear() * dofs[i].local_axis;
      ops.H.block<3, 1>(6 * k + (dofs[i].prismatic ? 3 : 0), i) = h;
    }
  }
  ops.sigma = Eigen::MatrixXd::Zero(6, 6 * n);
  ops.sigma.block<6, 6>(0, 6 * (n - 1)) = rigidTransformOperator(ops.tip_point - ops.body_origins[n - 1]);
  return ops;
}

SoaOperators soaOperators(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != chain.dof()) {
    throw Error(chain.source() + ": SOA operators need " + std::to_string(chain.dof()) + " joint values, got " +
                std::to_string(q.size()));
  }
  return soaOperators(chain, forwardKinematics(chain, q));
}

Jacobian jacobianFromOperators(const SoaOperators& ops) { return ops.sigma * ops.phi * ops.H; }

namespace {
void checkRates(Eigen::Index expected, const Eigen::Ref<const Eigen::VectorXd>& qd, const char* what) {
  if (qd.size() != expected) {
    throw Error(std::string(what) + ": joint velocities need " + std::to_string(expected) + " values, got " +
                std::to_string(qd.size()));
  }
  for (Eigen::Index i = 0; i < qd.size(); ++i) {
    if (!std::isfinite(qd[i])) {
      throw Error(std::string(what) + ": joint velocity [" + std::to_string(i) + "] = " + formatValue(qd[i]) +
                  " is not finite");
    }
  }
}
}  // namespace

Eigen::VectorXd jointSpatialVelocities(const SoaOperators& ops, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  checkRates(ops.H.cols(), qd, "V = phi H qd");
  return ops.phi * (ops.H * qd);
}

SpatialVector tipVelocity(const Jacobian& jacobian, const Eigen::Ref<const Eigen::VectorXd>& qd) {
  checkRates(jacobian.cols(), qd, "V_t = J qd");
  return jacobian * qd;
}

}  // namespace multiarm::kinematics
