#include "multiarm/kinematics/jacobian.hpp"

#include <cassert>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::kinematics {

void jacobian(const Chain& chain, const ForwardKinematicsResult& fk, Jacobian& j) noexcept {
  assert(j.cols() == chain.dof());
  const auto& dofs = chain.dofJoints();
  const Eigen::Vector3d tip = fk.tip_pose.translation();
  for (int i = 0; i < chain.dof(); ++i) {
    const Eigen::Isometry3d& f = fk.dof_frames[i];
    const Eigen::Vector3d h = f.linear() * dofs[i].local_axis;
    if (dofs[i].prismatic) {
      j.col(i) << 0.0, 0.0, 0.0, h;
    } else {
      j.col(i) << h, h.cross(tip - f.translation());
    }
  }
}

Jacobian jacobian(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != chain.dof()) {
    throw Error(chain.source() + ": Jacobian needs " + std::to_string(chain.dof()) + " joint values, got " +
                std::to_string(q.size()));
  }
  const ForwardKinematicsResult fk = forwardKinematics(chain, q);
  Jacobian j(6, chain.dof());
  jacobian(chain, fk, j);
  return j;
}

}  // namespace multiarm::kinematics
