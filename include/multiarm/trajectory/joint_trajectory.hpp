#pragma once
/// @file
/// A multi-joint trajectory: one PiecewisePolynomial per joint, all sharing the same
/// knot times (thesis ch. 3: the same profile planned for every joint of an arm).

#include <Eigen/Core>
#include <vector>

#include "multiarm/trajectory/piecewise_polynomial.hpp"

namespace multiarm::trajectory {

/// Joint state at one time. Sizes: dof().
struct JointState {
  double t = 0.0;                 ///< [s]
  Eigen::VectorXd positions;      ///< [m or rad]
  Eigen::VectorXd velocities;     ///< [m/s or rad/s]
  Eigen::VectorXd accelerations;  ///< [m/s² or rad/s²]
};

/// dof × segments piecewise polynomials with shared knots. Immutable.
class JointTrajectory {
 public:
  /// @throws multiarm::Error when `joints` is empty or their knot times differ.
  explicit JointTrajectory(std::vector<PiecewisePolynomial> joints);

  int dof() const { return static_cast<int>(joints_.size()); }
  int segmentCount() const { return joints_.front().segmentCount(); }
  const std::vector<double>& knots() const { return joints_.front().knots(); }  ///< [s]
  double startTime() const { return joints_.front().startTime(); }              ///< [s]
  double endTime() const { return joints_.front().endTime(); }                  ///< [s]
  double duration() const { return joints_.front().duration(); }                ///< [s]
  /// Segment durations τ_{s+1} − τ_s [s], segmentCount() entries.
  Eigen::VectorXd segmentDurations() const;
  const PiecewisePolynomial& joint(int i) const;
  const std::vector<PiecewisePolynomial>& joints() const { return joints_; }

  /// Positions, velocities and accelerations at t (clamped outside, as PiecewisePolynomial).
  JointState evaluate(double t) const;
  /// Same, into a preallocated state (resized when needed).
  void evaluate(double t, JointState& state) const;
  /// evaluate() at sampleTimes(knots(), dt): every dt plus every knot.
  std::vector<JointState> sample(double dt) const;

  /// Exact per-joint max |velocity| [unit/s] (segment extrema from polynomial roots).
  Eigen::VectorXd peakVelocities() const;
  /// Exact per-joint max |acceleration| [unit/s²].
  Eigen::VectorXd peakAccelerations() const;
  /// Per-joint ∫ jerk² dτ [unit²/s⁵], exact.
  Eigen::VectorXd integratedSquaredJerk() const;

  /// Uniform slow-down by factor > 0 (see PiecewisePolynomial::timeScaled).
  JointTrajectory timeScaled(double factor) const;

 private:
  std::vector<PiecewisePolynomial> joints_;
};

/// A trajectory per robot: entry r is robot r's JointTrajectory, in scene order (Scene::robots()),
/// the form every multi-robot motion takes (fixed paths, plans, certification, plan files).
using RobotTrajectories = std::vector<JointTrajectory>;

}  // namespace multiarm::trajectory
