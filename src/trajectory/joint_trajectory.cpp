#include "multiarm/trajectory/joint_trajectory.hpp"

#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::trajectory {

JointTrajectory::JointTrajectory(std::vector<PiecewisePolynomial> joints) : joints_(std::move(joints)) {
  if (joints_.empty()) throw Error("joint trajectory: at least one joint is needed");
  const auto& ref = joints_.front().knots();
  for (size_t j = 1; j < joints_.size(); ++j) {
    const auto& k = joints_[j].knots();
    if (k.size() != ref.size()) {
      throw Error("joint trajectory: joint " + std::to_string(j) + " has " + std::to_string(k.size() - 1) +
                  " segments, joint 0 has " + std::to_string(ref.size() - 1));
    }
    for (size_t i = 0; i < k.size(); ++i) {
      if (k[i] != ref[i]) {
        throw Error("joint trajectory: joint " + std::to_string(j) + " knot " + std::to_string(i) + " = " +
                    formatValue(k[i]) + " differs from joint 0's " + formatValue(ref[i]));
      }
    }
  }
}

Eigen::VectorXd JointTrajectory::segmentDurations() const {
  Eigen::VectorXd d(segmentCount());
  for (int s = 0; s < segmentCount(); ++s) d[s] = joints_.front().segmentDuration(s);
  return d;
}

const PiecewisePolynomial& JointTrajectory::joint(int i) const {
  if (i < 0 || i >= dof()) throw Error("joint trajectory: joint index " + std::to_string(i) + " out of range");
  return joints_[static_cast<size_t>(i)];
}

JointState JointTrajectory::evaluate(double t) const {
  JointState state;
  evaluate(t, state);
  return state;
}

void JointTrajectory::evaluate(double t, JointState& state) const {
  const Eigen::Index n = dof();
  state.t = t;
  state.positions.resize(n);
  state.velocities.resize(n);
  state.accelerations.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    joints_[static_cast<size_t>(j)].evaluate(t, state.positions[j], state.velocities[j], state.accelerations[j]);
  }
}

std::vector<JointState> JointTrajectory::sample(double dt) const {
  const std::vector<double> times = sampleTimes(knots(), dt);
  std::vector<JointState> out(times.size());
  for (size_t i = 0; i < times.size(); ++i) evaluate(times[i], out[i]);
  return out;
}

Eigen::VectorXd JointTrajectory::peakVelocities() const {
  Eigen::VectorXd v(dof());
  for (int j = 0; j < dof(); ++j) v[j] = joints_[static_cast<size_t>(j)].maxAbsDerivative(1);
  return v;
}

Eigen::VectorXd JointTrajectory::peakAccelerations() const {
  Eigen::VectorXd a(dof());
  for (int j = 0; j < dof(); ++j) a[j] = joints_[static_cast<size_t>(j)].maxAbsDerivative(2);
  return a;
}

Eigen::VectorXd JointTrajectory::integratedSquaredJerk() const {
  Eigen::VectorXd e(dof());
  for (int j = 0; j < dof(); ++j) e[j] = joints_[static_cast<size_t>(j)].integratedSquaredJerk();
  return e;
}

JointTrajectory JointTrajectory::timeScaled(double factor) const {
  std::vector<PiecewisePolynomial> scaled;
  scaled.reserve(joints_.size());
  for (const auto& p : joints_) scaled.push_back(p.timeScaled(factor));
  return JointTrajectory(std::move(scaled));
}

}  // namespace multiarm::trajectory
