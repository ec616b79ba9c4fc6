#include "multiarm/trajectory/cartesian_path.hpp"

#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

namespace {

constexpr double kRotationTolerance = 1e-6;  // |RᵀR − I| accepted as a rotation
constexpr double kZeroAngle = 1e-12;         // below this a line does not rotate

/// Q(θ, n) = cos(θ/2) + sin(θ/2) n (eq. 3.60).
Eigen::Quaterniond axisQuaternion(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis));
}

}  // namespace

Eigen::Matrix<double, 6, 1> CartesianState::twist() const {
  Eigen::Matrix<double, 6, 1> v;
  v << angular_velocity, linear_velocity;
  return v;
}

CartesianPath::CartesianPath(std::vector<Eigen::Isometry3d> poses, std::vector<double> durations,
                             double blend_half_width)
    : poses_(std::move(poses)), durations_(std::move(durations)), tau_(blend_half_width) {
  if (poses_.size() < 2) throw Error("cartesian path: poses: need at least 2, got " + std::to_string(poses_.size()));
  if (durations_.size() != poses_.size() - 1) {
    throw Error("cartesian path: durations: expected " + std::to_string(poses_.size() - 1) + " for " +
                std::to_string(poses_.size()) + " poses, got " + std::to_string(durations_.size()));
  }
  for (size_t i = 0; i < poses_.size(); ++i) {
    const Eigen::Matrix4d& m = poses_[i].matrix();
    if (!m.allFinite()) throw Error("cartesian path: poses[" + std::to_string(i) + "] is not finite");
    const Eigen::Matrix3d R = poses_[i].linear();
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > kRotationTolerance || R.determinant() < 0.0) {
      throw Error("cartesian path: poses[" + std::to_string(i) +
                  "] rotation is not orthonormal (|RᵀR − I| = " + formatValue(err) + ")");
    }
  }
  for (size_t i = 0; i < durations_.size(); ++i) {
    if (!std::isfinite(durations_[i]) || !(durations_[i] > 0.0)) {
      throw Error("cartesian path: durations[" + std::to_string(i) + "] must be positive and finite, got " +
                  formatValue(durations_[i]));
    }
  }
  if (!std::isfinite(tau_) || tau_ < 0.0) {
    throw Error("cartesian path: blend half-width τ must be >= 0 and finite, got " + formatValue(tau_));
  }
  const size_t m = durations_.size();
  if (m >= 2) {
    for (size_t i = 0; i < m; ++i) {
      // A line carries a blend at each end that has a neighbour: 2τ for interior lines.
      const double needed = (i == 0 || i == m - 1) ? tau_ : 2.0 * tau_;
      if (needed > durations_[i]) {
        throw Error("cartesian path: blend half-width τ = " + formatValue(tau_) + " does not fit durations[" +
                    std::to_string(i) + "] = " + formatValue(durations_[i]) + " (need " +
                    ((i == 0 || i == m - 1) ? std::string("τ") : std::string("2τ")) + " <= T)");
      }
    }
  }
  knot_times_.resize(poses_.size());
  knot_times_[0] = 0.0;
  for (size_t i = 0; i < m; ++i) knot_times_[i + 1] = knot_times_[i] + durations_[i];
  for (size_t i = 0; i < m; ++i) {
    const Eigen::AngleAxisd aa(poses_[i].linear().transpose() * poses_[i + 1].linear());
    if (std::abs(aa.angle()) < kZeroAngle) {
      axes_.push_back(Eigen::Vector3d::UnitX());
      angles_.push_back(0.0);
    } else {
      axes_.push_back(aa.axis().normalized());
      angles_.push_back(aa.angle());
    }
  }
}

const Eigen::Vector3d& CartesianPath::lineAxis(int line) const {
  if (line < 0 || line >= lineCount())
    throw Error("cartesian path: line index " + std::to_string(line) + " out of range");
  return axes_[static_cast<size_t>(line)];
}

double CartesianPath::lineAngle(int line) const {
  if (line < 0 || line >= lineCount())
    throw Error("cartesian path: line index " + std::to_string(line) + " out of range");
  return angles_[static_cast<size_t>(line)];
}

CartesianState CartesianPath::evaluate(double t) const {
  CartesianState s;
  s.t = t;
  const int m = lineCount();
  if (t < 0.0 || t > duration()) {
    const Eigen::Isometry3d& F = t < 0.0 ? poses_.front() : poses_.back();
    s.position = F.translation();
    s.orientation = Eigen::Quaterniond(F.linear());
    return s;
  }
  // Blend around pose i (1..m−1), eqs. 3.65–3.72, with t' = t − t_i the time from the
  // intersection (the thesis prints T1 − t; its boundary conditions 3.65–3.68 need t − T1).
  if (tau_ > 0.0) {
    for (int i = 1; i < m; ++i) {
      const double tp = t - knot_times_[static_cast<size_t>(i)];
      if (tp < -tau_ || tp > tau_) continue;
      const double T1 = durations_[static_cast<size_t>(i) - 1], T2 = durations_[static_cast<size_t>(i)];
      const Eigen::Vector3d& pi = poses_[static_cast<size_t>(i)].translation();
      const Eigen::Vector3d dp1 = pi - poses_[static_cast<size_t>(i) - 1].translation();
      const Eigen::Vector3d dp2 = poses_[static_cast<size_t>(i) + 1].translation() - pi;
      const double u = tau_ - tp, w = tau_ + tp;
      s.position = pi - (u * u) / (4.0 * tau_ * T1) * dp1 + (w * w) / (4.0 * tau_ * T2) * dp2;
      s.linear_velocity = u / (2.0 * tau_ * T1) * dp1 + w / (2.0 * tau_ * T2) * dp2;
      s.linear_acceleration = -dp1 / (2.0 * tau_ * T1) + dp2 / (2.0 * tau_ * T2);
      // R = R_i Q(α, n1) Q(β, n2), eq. 3.72.
      const double th1 = angles_[static_cast<size_t>(i) - 1], th2 = angles_[static_cast<size_t>(i)];
      const Eigen::Vector3d& n1 = axes_[static_cast<size_t>(i) - 1];
      const Eigen::Vector3d& n2 = axes_[static_cast<size_t>(i)];
      const double alpha = -(u * u) / (4.0 * tau_ * T1) * th1, beta = (w * w) / (4.0 * tau_ * T2) * th2;
      const double dalpha = u / (2.0 * tau_ * T1) * th1, dbeta = w / (2.0 * tau_ * T2) * th2;
      const double ddalpha = -th1 / (2.0 * tau_ * T1), ddbeta = th2 / (2.0 * tau_ * T2);
      const Eigen::Quaterniond Ri(poses_[static_cast<size_t>(i)].linear());
      const Eigen::Quaterniond A = axisQuaternion(alpha, n1);
      s.orientation = (Ri * A * axisQuaternion(beta, n2)).normalized();
      const Eigen::Vector3d An2 = A * n2;
      s.angular_velocity = Ri * (dalpha * n1 + dbeta * An2);
      s.angular_acceleration = Ri * (ddalpha * n1 + dalpha * n1.cross(dbeta * An2) + ddbeta * An2);
      return s;
    }
  }
  // On line ℓ (0-based): λ = (t_{ℓ+1} − t)/T (eq. 3.62), p = p1 − λ(p1 − p0) (3.63),
  // R = R1 Q(−θλ, n) = R0 Q(θ(1 − λ), n) (3.64).
  int line = 0;
  while (line < m - 1 && t >= knot_times_[static_cast<size_t>(line) + 1]) ++line;
  const double T = durations_[static_cast<size_t>(line)];
  const double lambda = (knot_times_[static_cast<size_t>(line) + 1] - t) / T;
  const Eigen::Vector3d& p0 = poses_[static_cast<size_t>(line)].translation();
  const Eigen::Vector3d& p1 = poses_[static_cast<size_t>(line) + 1].translation();
  s.position = p1 - lambda * (p1 - p0);
  s.linear_velocity = (p1 - p0) / T;
  const double th = angles_[static_cast<size_t>(line)];
  const Eigen::Vector3d& n = axes_[static_cast<size_t>(line)];
  const Eigen::Quaterniond R1(poses_[static_cast<size_t>(line) + 1].linear());
  s.orientation = (R1 * axisQuaternion(-th * lambda, n)).normalized();
  s.angular_velocity = Eigen::Quaterniond(poses_[static_cast<size_t>(line)].linear()) * (n * (th / T));
  return s;
}

}  // namespace multiarm::trajectory
