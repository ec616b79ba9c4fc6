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
  Eigen::VectorXd joint_velocity;   ///< θ̇ [m/s or rad/s], dof()
  double min_singular_value = 0.0;  ///< of J at q
  bool damped = false;              ///< DLS was used
  double residual = 0.0;            ///< |J θ̇ - V| / max(|V|, 1e-12)
  bool reachable = true;            ///< residual <= residual_tolerance
};

/// θ̇ for a requested tip twist V (angular; linear) at q. Never throws for singular q:
/// it damps and says so. @throws multiarm::Error on size mismatch or NaN input.
ResolvedRateResult resolvedRate(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const SpatialVector& tip_twist, const ResolvedRateRequest& request = {});

struct TipPathRequest {
  Eigen::VectorXd q0;                                  ///< start configuration
  std::vector<SpatialVector> tip_twists;               ///< V_tip at t = k dt, k = 0..N-1
  double dt = 0.01;                                    ///< [s]
  std::optional<Eigen::VectorXd> acceleration_limits;  ///< [m/s² or rad/s²], dof(); checked when set
  ResolvedRateRequest rate;
};

struct TipPathResult {
  std::vector<Eigen::VectorXd> positions;      ///< θ(k), N+1 samples
  std::vector<Eigen::VectorXd> velocities;     ///< θ̇(k), N samples
  std::vector<Eigen::VectorXd> accelerations;  ///< θ̈(k) by eq. 5.5, N-1 samples
  bool reachable = true;                       ///< every step's twist was reachable
  bool within_acceleration_limits = true;
  int first_acceleration_violation = -1;  ///< sample index, -1 if none
  bool damped = false;                    ///< some step was damped
  int first_unreachable_step = -1;        ///< first k whose twist was unreachable, -1 if none
  double max_residual = 0.0;              ///< largest ResolvedRateResult::residual over the steps
  /// Every θ(k) is inside the URDF position limits and every θ̇(k) inside its velocity limits.
  bool within_joint_limits = true;
  bool within_velocity_limits = true;
  int first_joint_limit_violation = -1;  ///< position sample index, -1 if none
  int first_velocity_violation = -1;     ///< velocity sample index, -1 if none
};

/// Follows a tip twist sequence from q0 (eqs. 5.3-5.5): θ̇(k) = J⁻¹(θ(k)) V_tip(k),
/// θ(k+1) = θ(k) + dt θ̇(k), θ̈(k) = (θ̇(k+1) - θ̇(k)) / dt (the forward difference; the thesis's
/// eq. 5.5 prints the opposite sign). Limits are checked, never enforced: the result says where
/// they are first exceeded. @throws multiarm::Error on bad sizes, dt <= 0, non-finite input or
/// non-positive acceleration limits.
TipPathResult followTipPath(const Chain& chain, const TipPathRequest& request);

}  // namespace multiarm::kinematics
