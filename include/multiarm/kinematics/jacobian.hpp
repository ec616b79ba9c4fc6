#pragma once
/// @file
/// The tip Jacobian J = σ_t φ H (thesis eq. 2.21), computed directly (fast path).
/// The explicit operators φ, H, σ_t are in soa_operators.hpp; both agree.

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics {

/// Tip Jacobian at q in the chain's root frame: rows ωx ωy ωz vx vy vz of the tip point.
/// @throws multiarm::Error when q.size() != chain.dof().
Jacobian jacobian(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace multiarm::kinematics
