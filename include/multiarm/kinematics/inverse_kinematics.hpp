#pragma once
/// @file
/// Resolved-rate inverse (velocity) kinematics θ̇ = J⁻¹ V_tip (thesis eq. 5.3), damped
/// least squares near singular configurations, and following a tip path by integrating
/// θ(k+1) = θ(k) + dt θ̇(k) (eq. 5.4) with accelerations by differences (eq. 5.5).

#include <optional>
#include <vector>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/spatial.hpp"

namespace multiarm::kinematics {

struct ResolvedRateRequest {
  /// Below this smallest singular value of J the solve is damped (DLS) [-].
  double singular_threshold = 1e-3;
  /// Damping factor λ of (JᵀJ + λ²I)⁻¹Jᵀ when damped [-].
  double damping = 1e-2;
  /// Residual |J θ̇ - V| / |V| above which the twist is "unreachable" [-].
  double residual_tolerance = 1e-6;
};

struct ResolvedRateResult {
  Eigen::VectorXd joint_velocity;  ///< θ̇ [m/s or rad/s], dof()
  double min_singular_value = 0.0; ///< of J at q
  bool damped = false;             ///< DLS was used
  double residual = 0.0;           ///< |J θ̇ - V| / max(|V|, 1e-12)
  bool reachable = true;           ///< residual <= residual_tolerance
};

/// θ̇ for a requested tip twist V (angular; linear) at q. Never throws for singular q:
/// it damps and says so. @throws multiarm::Error on size mismatch or NaN input.
ResolvedRateResult resolvedRate(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const SpatialVector& tip_twist, const ResolvedRateRequest& request = {});

struct TipPathRequest {
  Eigen::VectorXd q0;                    ///< start configuration
  std::vector<SpatialVector> tip_twists; ///< V_tip at t = k dt, k = 0..N-1
  double dt = 0.01;                      ///< [s]
  std::optional<Eigen::VectorXd> acceleration_limits;  ///< [m/s² or rad/s²], dof(); checked when set
  ResolvedRateRequest rate;
};

struct TipPathResult {
  std::vector<Eigen::VectorXd> positions;      ///< θ(k), N+1 samples
  std::vector<Eigen::VectorXd> velocities;     ///< θ̇(k), N samples
  std::vector<Eigen::VectorXd> accelerations;  ///< θ̈(k) by eq. 5.5, N-1 samples
  bool reachable = true;              ///< every step's twist was reachable
  bool within_acceleration_limits = true;
  int first_acceleration_violation = -1;  ///< sample index, -1 if none
  bool damped = false;                    ///< some step was damped
};

/// Follows a tip twist sequence from q0 (eqs. 5.3-5.5). @throws multiarm::Error on bad sizes/dt.
TipPathResult followTipPath(const Chain& chain, const TipPathRequest& request);

}  // namespace multiarm::kinematics
