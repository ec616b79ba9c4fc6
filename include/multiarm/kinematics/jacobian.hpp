#pragma once
/// @file
/// The tip Jacobian J = σ_t φ H (thesis eq. 2.21), computed directly (fast path).
/// The explicit operators φ, H, σ_t are in soa_operators.hpp; both agree.

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics {

/// Tip Jacobian at q in the chain's root frame: rows ωx ωy ωz vx vy vz of the tip point.
/// @throws multiarm::Error when q.size() != chain.dof().
Jacobian jacobian(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Hot path: J from a forward-kinematics result of the same q, without allocating.
/// Column i is [h_i; h_i × (p_t - o_i)] for a revolute coordinate (h_i its current world axis,
/// o_i a point on it, p_t the tip point) and [0; h_i] for a prismatic one; this equals the
/// columns of σ_t φ H (eq. 2.21) with φ_{k,j} = [I 0; -l̂_{j,k} I]. `jacobian_out` must be
/// 6×dof() (checked only in debug builds).
void jacobian(const Chain& chain, const ForwardKinematicsResult& fk, Jacobian& jacobian_out) noexcept;

}  // namespace multiarm::kinematics
