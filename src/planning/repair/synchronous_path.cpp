#include "multiarm/planning/repair/synchronous_path.hpp"

#include <algorithm>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::repair {

namespace tr = multiarm::trajectory;

namespace {
// [m or rad] a sample this far past a joint limit is the polynomial's rounding, not motion past
// the limit: evaluating a profile at its end knot (a goal exactly at a limit) may land 1e-16
// beyond it, and OMPL's bounds check would call the goal invalid. Same tolerance as the scene's.
constexpr double kLimitRounding = 1e-9;
}  // namespace

SynchronousPath sampleSynchronous(const scene::Scene& scene, const tr::RobotTrajectories& trajectories, int samples) {
  if (samples < 2) throw Error("synchronous sampling: samples = " + std::to_string(samples) + ", need >= 2");
  if (static_cast<int>(trajectories.size()) != scene.robotCount()) {
    throw Error("synchronous sampling: " + std::to_string(trajectories.size()) + " trajectories for " +
                std::to_string(scene.robotCount()) + " robots");
  }
  double end = 0.0;
  for (const auto& t : trajectories) end = std::max(end, t.endTime());
  SynchronousPath path;
  path.times.resize(static_cast<size_t>(samples));
  path.states.assign(static_cast<size_t>(samples), Eigen::VectorXd(scene.totalDof()));
  tr::JointState js;
  for (int k = 0; k < samples; ++k) {
    const double t = (k + 1 == samples) ? end : end * k / (samples - 1);
    path.times[static_cast<size_t>(k)] = t;
    for (int r = 0; r < scene.robotCount(); ++r) {
      const scene::Robot& robot = scene.robots()[static_cast<size_t>(r)];
      if (trajectories[static_cast<size_t>(r)].dof() != robot.dof()) {
        throw Error("synchronous sampling: trajectory " + std::to_string(r) + " has " +
                    std::to_string(trajectories[static_cast<size_t>(r)].dof()) + " joints, robot '" + robot.name +
                    "' has " + std::to_string(robot.dof()));
      }
      trajectories[static_cast<size_t>(r)].evaluate(t, js);
      for (int j = 0; j < robot.dof(); ++j) {
        double& v = js.positions[j];
        if (v > robot.upper[j] && v <= robot.upper[j] + kLimitRounding) v = robot.upper[j];
        if (v < robot.lower[j] && v >= robot.lower[j] - kLimitRounding) v = robot.lower[j];
      }
      path.states[static_cast<size_t>(k)].segment(robot.offset, robot.dof()) = js.positions;
    }
  }
  return path;
}

}  // namespace multiarm::planning::repair
