#pragma once
/// @file
/// Cartesian tip motions turned into joint trajectories with the resolved-rate inverse
/// kinematics of the kinematics module: θ̇ = J⁻¹ V_tip (thesis eq. 5.3), θ(k+1) = θ(k) +
/// dt θ̇(k) (5.4), θ̈ by differences (5.5), as in the thesis's section 5.3 example.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "multiarm/kinematics/chain.hpp"
#include "multiarm/kinematics/inverse_kinematics.hpp"
#include "multiarm/trajectory/cartesian_path.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::trajectory {

struct CartesianToJointRequest {
  Eigen::VectorXd q0;  ///< start configuration, chain.dof(); its tip pose must be the path's start
  double dt = 0.01;    ///< integration step [s]
  /// Largest accepted |FK(q0) − start| in position [m] and orientation [rad]; negative: not checked.
  double start_tolerance = 1e-6;
  std::optional<Eigen::VectorXd> acceleration_limits;  ///< forwarded to followTipPath, [unit/s²]
  kinematics::ResolvedRateRequest rate;
};

struct CartesianToJointResult {
  std::vector<double> times;               ///< t_k = t_0 + k dt, N+1 entries (the last is the end time) [s]
  std::vector<CartesianState> tip;         ///< commanded tip state at each time (N+1)
  kinematics::TipPathResult joints;        ///< θ (N+1), θ̇ (N), θ̈ (N−1) and the limit flags
  std::vector<Eigen::Vector3d> tip_error;  ///< |FK(θ_k) − p(t_k)| per axis (integration drift) [m]
  double max_position_error = 0.0;         ///< max_k |FK(θ_k) − p(t_k)| [m]
};

/// Follows a CartesianPath (position and orientation). @throws multiarm::Error on bad sizes,
/// dt, or when q0 does not put the tip at the path's first pose.
CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain, const CartesianPath& path,
                                        const CartesianToJointRequest& request);

/// Follows any tip motion @p tip_at (the tip state at a time, base frame) over [t0, t1], position
/// and orientation, e.g. a CartesianPath under a time warp (tool_path.hpp). Same rules as above.
CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain,
                                        const std::function<CartesianState(double)>& tip_at, double t0, double t1,
                                        const CartesianToJointRequest& request);

/// Follows a tip POSITION trajectory (a 3-dof JointTrajectory over x, y, z, e.g. a 4-3-4
/// profile per axis as in thesis section 5.3.1) with zero angular velocity; the orientation
/// stays that of q0. @throws multiarm::Error when tip_xyz.dof() != 3 or as above.
CartesianToJointResult cartesianToJoint(const kinematics::Chain& chain, const JointTrajectory& tip_xyz,
                                        const CartesianToJointRequest& request);

}  // namespace multiarm::trajectory
