#pragma once
/// @file
/// The spatial operators of thesis ch. 2 as explicit matrices at a configuration q:
/// the rigid-body propagation φ (6n×6n, block lower-triangular, eqs. 2.8 and 2.20), the joint
/// map H (6n×dof, eqs. 2.10-2.13) and the tip pick-off σ_t (6×6n, eq. 2.22), for n SOA bodies.
/// J = σ_t φ H (eq. 2.21), V = φ H θ̇ (eq. 2.20). All vectors are in the root frame, spatial
/// vectors ordered (angular; linear). These matrices are for inspection and tests; the fast
/// path of jacobian.hpp computes J directly and agrees with σ_t φ H.

#include <Eigen/Core>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics {

/// φ_{k,j} = [I 0; -l̂ I] for the link vector l = l_{j,k} from O_j to O_k [m] (eq. 2.8).
/// It maps a spatial velocity at O_j to the same rigid motion at O_k:
/// ω_k = ω_j, v_k = v_j - l × ω_j = v_j + ω_j × l (the physically correct sign).
SpatialMatrix rigidTransformOperator(const Eigen::Vector3d& link_vector);

/// The three operators at one configuration.
struct SoaOperators {
  Eigen::MatrixXd phi;                        ///< φ, 6n×6n: block (k, j) = φ_{k,j} for j <= k (φ_{k,k} = I), else 0
  Eigen::MatrixXd H;                          ///< H, 6n×dof: block-diagonal H_k (prismatic [0; h], revolute [h; 0],
                                              ///< spherical [a1 a2 a3; 0] with the current world axes of its revolutes)
  Eigen::MatrixXd sigma;                      ///< σ_t, 6×6n: [0 ... 0 φ_{t,n}] (eq. 2.22)
  std::vector<Eigen::Vector3d> body_origins;  ///< O_k(q) in the root frame [m], n entries
  Eigen::Vector3d tip_point = Eigen::Vector3d::Zero();  ///< p_t(q) [m]
};

/// Builds φ, H, σ_t at q. @throws multiarm::Error when q.size() != chain.dof().
SoaOperators soaOperators(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);
/// Same, from a forward-kinematics result.
SoaOperators soaOperators(const Chain& chain, const ForwardKinematicsResult& fk);

/// J = σ_t φ H (eq. 2.21), 6×dof.
Jacobian jacobianFromOperators(const SoaOperators& ops);

/// Joint (body) spatial velocities V = φ H θ̇ (eq. 2.20), 6n entries: body k's
/// [ω_k; v_k] (v_k of the point O_k) in rows 6k..6k+5.
/// @throws multiarm::Error when qd.size() != ops.H.cols() or qd is not finite.
Eigen::VectorXd jointSpatialVelocities(const SoaOperators& ops, const Eigen::Ref<const Eigen::VectorXd>& qd);

/// Tip velocity V_t = J θ̇ (eq. 2.26). @throws multiarm::Error on a size mismatch or non-finite qd.
SpatialVector tipVelocity(const Jacobian& jacobian, const Eigen::Ref<const Eigen::VectorXd>& qd);

}  // namespace multiarm::kinematics
