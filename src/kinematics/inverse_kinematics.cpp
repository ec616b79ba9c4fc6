#include "multiarm/kinematics/inverse_kinematics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/jacobian.hpp"

namespace multiarm::kinematics {

namespace {

void requireFinite(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw Error(what + "[" + std::to_string(i) + "] = " + formatValue(v[i]) + " is not finite");
    }
  }
}

void checkRateRequest(const ResolvedRateRequest& r) {
  if (!(r.singular_threshold >= 0.0) || !std::isfinite(r.singular_threshold)) {
    throw Error("resolved rate: singular_threshold = " + formatValue(r.singular_threshold) + " must be >= 0");
  }
  if (!(r.damping > 0.0) || !std::isfinite(r.damping)) {
    throw Error("resolved rate: damping = " + formatValue(r.damping) + " must be > 0");
  }
  if (!(r.residual_tolerance >= 0.0) || !std::isfinite(r.residual_tolerance)) {
    throw Error("resolved rate: residual_tolerance = " + formatValue(r.residual_tolerance) + " must be >= 0");
  }
}

}  // namespace

ResolvedRateResult resolvedRate(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const SpatialVector& tip_twist, const ResolvedRateRequest& request) {
  if (q.size() != chain.dof()) {
    throw Error(chain.source() + ": resolved rate needs " + std::to_string(chain.dof()) + " joint values, got " +
                std::to_string(q.size()));
  }
  requireFinite(q, "resolved rate: q");
  requireFinite(tip_twist, "resolved rate: tip twist");
  checkRateRequest(request);

  const Jacobian j = jacobian(chain, q);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  ResolvedRateResult r;
  r.min_singular_value = s.size() ? s.minCoeff() : 0.0;
  if (r.min_singular_value >= request.singular_threshold && r.min_singular_value > 0.0) {
    // Regular: J⁻¹ V (eq. 5.3); the least-squares solution when dof() != 6.
    r.joint_velocity = svd.solve(tip_twist);
  } else {
    // Damped least squares θ̇ = Jᵀ(JJᵀ + λ²I)⁻¹V = Σ σ_i / (σ_i² + λ²) v_i u_iᵀ V: bounded by |V| / (2λ).
    const double l2 = request.damping * request.damping;
    const Eigen::VectorXd ut_v = svd.matrixU().transpose() * tip_twist;
    Eigen::VectorXd scaled(s.size());
    for (Eigen::Index i = 0; i < s.size(); ++i) scaled[i] = s[i] / (s[i] * s[i] + l2) * ut_v[i];
    r.joint_velocity = svd.matrixV() * scaled;
    r.damped = true;
  }
  r.residual = (j * r.joint_velocity - tip_twist).norm() / std::max(tip_twist.norm(), 1e-12);
  r.reachable = r.residual <= request.residual_tolerance;
  return r;
}

TipPathResult followTipPath(const Chain& chain, const TipPathRequest& request) {
  const int n = chain.dof();
  if (request.q0.size() != n) {
    throw Error(chain.source() + ": tip path: q0 needs " + std::to_string(n) + " values, got " +
                std::to_string(request.q0.size()));
  }
  requireFinite(request.q0, "tip path: q0");
  if (!(request.dt > 0.0) || !std::isfinite(request.dt)) {
    throw Error("tip path: dt = " + formatValue(request.dt) + " must be a positive number of seconds");
  }
  if (request.tip_twists.empty()) throw Error("tip path: tip_twists is empty");
  for (size_t k = 0; k < request.tip_twists.size(); ++k) {
    requireFinite(request.tip_twists[k], "tip path: tip_twists[" + std::to_string(k) + "]");
  }
  if (request.acceleration_limits) {
    const Eigen::VectorXd& a = *request.acceleration_limits;
    if (a.size() != n) {
      throw Error("tip path: acceleration_limits needs " + std::to_string(n) + " values, got " +
                  std::to_string(a.size()));
    }
    for (int i = 0; i < n; ++i) {
      if (!(a[i] > 0.0)) {
        throw Error("tip path: acceleration_limits[" + std::to_string(i) + "] = " + formatValue(a[i]) + " must be > 0");
      }
    }
  }
  checkRateRequest(request.rate);

  const int steps = static_cast<int>(request.tip_twists.size());
  TipPathResult result;
  result.positions.reserve(steps + 1);
  result.velocities.reserve(steps);
  result.positions.push_back(request.q0);
  for (int k = 0; k < steps; ++k) {
    const ResolvedRateResult rate = resolvedRate(chain, result.positions.back(), request.tip_twists[k], request.rate);
    result.damped = result.damped || rate.damped;
    result.max_residual = std::max(result.max_residual, rate.residual);
    if (!rate.reachable && result.reachable) {
      result.reachable = false;
      result.first_unreachable_step = k;
    }
    result.velocities.push_back(rate.joint_velocity);
    result.positions.push_back(result.positions.back() + request.dt * rate.joint_velocity);  // eq. 5.4
  }
  for (int k = 0; k + 1 < steps; ++k) {
    result.accelerations.push_back((result.velocities[k + 1] - result.velocities[k]) / request.dt);  // eq. 5.5
  }

  for (int k = 0; k <= steps && result.within_joint_limits; ++k) {
    const Eigen::VectorXd& p = result.positions[k];
    if ((p.array() < chain.lowerLimits().array()).any() || (p.array() > chain.upperLimits().array()).any()) {
      result.within_joint_limits = false;
      result.first_joint_limit_violation = k;
    }
  }
  for (int k = 0; k < steps && result.within_velocity_limits; ++k) {
    if ((result.velocities[k].array().abs() > chain.velocityLimits().array()).any()) {
      result.within_velocity_limits = false;
      result.first_velocity_violation = k;
    }
  }
  if (request.acceleration_limits) {
    for (size_t k = 0; k < result.accelerations.size() && result.within_acceleration_limits; ++k) {
      if ((result.accelerations[k].array().abs() > request.acceleration_limits->array()).any()) {
        result.within_acceleration_limits = false;
        result.first_acceleration_violation = static_cast<int>(k);
      }
    }
  }
  return result;
}

}  // namespace multiarm::kinematics
