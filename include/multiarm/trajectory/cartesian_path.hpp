#pragma once
/// @file
/// Cartesian straight-line motion between tool poses (thesis section 3.3.1, eqs. 3.61–3.64):
/// the position moves along the segment p0 → p1, the orientation turns about the single
/// axis n of R0⁻¹R1 (quaternion Q(θ, n) = cos θ/2 + n sin θ/2, eq. 3.60). Consecutive
/// lines are joined by the constant-acceleration blend of eqs. 3.65–3.72, which starts
/// τ before the intermediate pose and ends τ after it.

#include <Eigen/Geometry>
#include <vector>

namespace multiarm::trajectory {

/// Tool state at one time, everything in the base frame.
struct CartesianState {
  double t = 0.0;                                                   ///< [s]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               ///< p(t) [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< R(t), unit
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        ///< ṗ [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       ///< ω [rad/s]
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();    ///< p̈ [m/s²]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();   ///< ω̇ [rad/s²]
  /// The twist (ω; v) in the thesis's spatial-vector order.
  Eigen::Matrix<double, 6, 1> twist() const;
};

/// Straight lines F_0 → F_1 → … → F_m with durations T_1..T_m, uniform motion on each line
/// (λ(t) = (T − t)/T, eq. 3.62) and blends of half-width τ at F_1..F_{m−1}. Immutable.
class CartesianPath {
 public:
  /// @param poses m+1 ≥ 2 tool frames F_i (eq. 3.61) in the base frame.
  /// @param durations m segment times T_i > 0 [s].
  /// @param blend_half_width τ ≥ 0 [s]; needs τ ≤ T_1, τ ≤ T_m and 2τ ≤ T_i for interior lines.
  /// @throws multiarm::Error naming the index and value of a bad input.
  CartesianPath(std::vector<Eigen::Isometry3d> poses, std::vector<double> durations, double blend_half_width = 0.0);

  double duration() const { return knot_times_.back(); }  ///< Σ T_i [s]
  int lineCount() const { return static_cast<int>(durations_.size()); }
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  const std::vector<double>& durations() const { return durations_; }
  /// Times at which the unblended path reaches F_0..F_m [s].
  const std::vector<double>& knotTimes() const { return knot_times_; }
  double blendHalfWidth() const { return tau_; }
  /// Unit rotation axis n_i of R_{i−1}⁻¹ R_i, in the frame of R_{i−1} (x axis when θ_i = 0).
  const Eigen::Vector3d& lineAxis(int line) const;
  /// Rotation angle θ_i ∈ [0, π] of R_{i−1}⁻¹ R_i [rad].
  double lineAngle(int line) const;

  /// The state at time t ∈ [0, duration()] (clamped; at rest outside).
  CartesianState evaluate(double t) const;

 private:
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<double> durations_;
  std::vector<double> knot_times_;
  std::vector<Eigen::Vector3d> axes_;
  std::vector<double> angles_;
  double tau_ = 0.0;
};

}  // namespace multiarm::trajectory
