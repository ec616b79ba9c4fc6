#pragma once
// An independent dense re-check of time-parameterized robot trajectories, shared by the
// planning tests: it uses the collision world directly, not the certifier.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::test {

namespace ms = multiarm::scene;
namespace mc = multiarm::collision;
namespace mt = multiarm::trajectory;

/// What an independent dense check at 1 ms finds.
struct DenseCheck {
  bool collision = false;
  bool safety = false;
  bool limits = false;
  bool continuity = false;
  double first_violation = -1.0;  ///< [s], -1 when none
  double first_geometric = -1.0;  ///< first collision or safety-distance violation [s], -1 when none
  std::string what;
  bool clean() const { return !collision && !safety && !limits && !continuity; }
};

/// Independent of the certifier: poses the world every dt and asks collide() with the scene's
/// safety distance; checks positions / velocities / accelerations against the robots' limits and
/// that positions and velocities change no faster than the velocity / acceleration limits allow
/// from one step to the next (continuity).
inline DenseCheck denseCheck(const ms::Scene& scene, const std::vector<mt::JointTrajectory>& trajectories,
                             double dt = 1e-3) {
  DenseCheck out;
  mc::CollisionWorld world(scene);
  double end = 0.0;
  for (const auto& t : trajectories) end = std::max(end, t.endTime());
  const int steps = static_cast<int>(std::ceil(end / dt));
  const double tol = 1e-6;
  std::vector<mt::JointState> previous(trajectories.size());
  auto flag = [&](bool& which, double t, const std::string& what) {
    if (!which) which = true;
    if ((&which == &out.collision || &which == &out.safety) && out.first_geometric < 0.0) out.first_geometric = t;
    if (out.first_violation < 0.0) {
      out.first_violation = t;
      out.what = what;
    }
  };
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(end, k * dt);
    Eigen::VectorXd q(scene.totalDof());
    for (size_t r = 0; r < trajectories.size(); ++r) {
      const ms::Robot& robot = scene.robots()[r];
      const mt::JointState s = trajectories[r].evaluate(t);
      q.segment(robot.offset, robot.dof()) = s.positions;
      for (int j = 0; j < robot.dof(); ++j) {
        if (s.positions[j] < robot.lower[j] - 1e-9 || s.positions[j] > robot.upper[j] + 1e-9) {
          flag(out.limits, t, "position limit " + robot.name);
        }
        if (std::abs(s.velocities[j]) > robot.velocity[j] * (1 + tol))
          flag(out.limits, t, "velocity limit " + robot.name);
        if (std::abs(s.accelerations[j]) > robot.acceleration[j] * (1 + tol)) {
          flag(out.limits, t, "acceleration limit " + robot.name);
        }
        if (k > 0) {
          const double h = t - previous[r].t;
          if (std::abs(s.positions[j] - previous[r].positions[j]) > robot.velocity[j] * h * (1 + tol) + 1e-12) {
            flag(out.continuity, t, "position jump " + robot.name);
          }
          if (std::abs(s.velocities[j] - previous[r].velocities[j]) > robot.acceleration[j] * h * (1 + tol) + 1e-12) {
            flag(out.continuity, t, "velocity jump " + robot.name);
          }
        }
      }
      previous[r] = s;
    }
    const mc::CollisionResult c = world.collide(q);
    if (c.in_collision)
      flag(out.collision, t, "collision " + world.bodyName(c.first_a) + " / " + world.bodyName(c.first_b));
    if (c.safety_violation)
      flag(out.safety, t, "safety distance " + world.bodyName(c.first_a) + " / " + world.bodyName(c.first_b));
  }
  return out;
}

}  // namespace multiarm::test
