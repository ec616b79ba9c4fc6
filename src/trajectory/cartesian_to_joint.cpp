#include "multiarm/trajectory/cartesian_to_joint.hpp"

#include <cmath>
#include <functional>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/kinematics/forward_kinematics.hpp"

namespace multiarm::trajectory {

namespace {

CartesianToJointResult follow(const kinematics::Chain& chain, double t0, double t1,
                              const std::function<CartesianState(double)>& tip_at, bool check_orientation,
                              const CartesianToJointRequest& request) {
  if (!(request.dt > 0.0) || !std::isfinite(request.dt)) {
    throw Error("cartesian to joint: dt must be positive and finite, got " + formatValue(request.dt));
  }
  if (request.q0.size() != chain.dof()) {
    throw Error("cartesian to joint: q0 has " + std::to_string(request.q0.size()) + " values, chain " + chain.source() +
                " has " + std::to_string(chain.dof()) + " joints");
  }
  const CartesianState start = tip_at(t0);
  const Eigen::Isometry3d F0 = kinematics::forwardKinematics(chain, request.q0).tip_pose;
  if (request.start_tolerance >= 0.0) {
    const double dp = (F0.translation() - start.position).norm();
    const double dr = check_orientation ? Eigen::Quaterniond(F0.linear()).angularDistance(start.orientation) : 0.0;
    if (dp > request.start_tolerance || dr > request.start_tolerance) {
      throw Error("cartesian to joint: q0 puts the tip " + formatValue(dp) + " m and " + formatValue(dr) +
                  " rad away from the path's start (tolerance " + formatValue(request.start_tolerance) + ")");
    }
  }
  // N steps of dt cover [t0, t1]; the last sample time is t1 itself.
  const int steps = std::max(1, static_cast<int>(std::ceil((t1 - t0) / request.dt - 1e-9)));
  CartesianToJointResult result;
  kinematics::TipPathRequest tp;
  tp.q0 = request.q0;
  tp.dt = request.dt;
  tp.acceleration_limits = request.acceleration_limits;
  tp.rate = request.rate;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(t0 + k * request.dt, t1);
    result.times.push_back(t);
    result.tip.push_back(tip_at(t));
    if (k < steps) tp.tip_twists.push_back(result.tip.back().twist());
  }
  result.joints = kinematics::followTipPath(chain, tp);
  kinematics::ForwardKinematicsResult fk = kinematics::makeForwardKinematicsResult(chain);
  for (size_t k = 0; k < result.joints.positions.size(); ++k) {
    kinematics::forwardKinematics(chain, result.joints.positions[k], fk);
    const Eigen::Vector3d e = fk.tip_pose.translation() - result.tip[k].position;
    result.tip_error.push_back(e.cwiseAbs());
    result.max_position_error = std::max(result.max_position_error, e.norm());
  }
  return result;
}

}  // namespace

CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain, const CartesianPath& path,
                                        const CartesianToJointRequest& request) {
  return follow(
      chain, 0.0, path.duration(), [&](double t) { return path.evaluate(t); }, true, request);
}

CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain,
                                        const std::function<CartesianState(double)>& tip_at, double t0, double t1,
                                        const CartesianToJointRequest& request) {
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0)) {
    throw Error("cartesian to joint: the time span [" + formatValue(t0) + ", " + formatValue(t1) + "] is empty");
  }
  return follow(chain, t0, t1, tip_at, true, request);
}

CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain, const JointTrajectory& tip_xyz,
                                        const CartesianToJointRequest& request) {
  if (tip_xyz.dof() != 3) {
    throw Error("cartesian to joint: the tip trajectory must have 3 coordinates (x, y, z), got " +
                std::to_string(tip_xyz.dof()));
  }
  Eigen::Quaterniond q0 = Eigen::Quaterniond::Identity();
  if (request.q0.size() == chain.dof())
    q0 = Eigen::Quaterniond(kinematics::forwardKinematics(chain, request.q0).tip_pose.linear());
  return follow(
      chain, tip_xyz.startTime(), tip_xyz.endTime(),
      [&](double t) {
        const JointState s = tip_xyz.evaluate(t);
        CartesianState c;
        c.t = t;
        c.position = s.positions;
        c.linear_velocity = s.velocities;
        c.linear_acceleration = s.accelerations;
        c.orientation = q0;
        return c;
      },
      false, request);
}

}  // namespace multiarm::trajectory
