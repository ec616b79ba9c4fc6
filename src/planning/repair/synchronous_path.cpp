#include "multiarm/planning/repair/synchronous_path.hpp"

#include <algorithm>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning {

namespace tr = multiarm::trajectory;

SynchronousPath sampleSynchronous(const scene::Scene& scene, const std::vector<tr::JointTrajectory>& trajectories,
                                  int samples) {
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
      path.states[static_cast<size_t>(k)].segment(robot.offset, robot.dof()) = js.positions;
    }
  }
  return path;
}

}  // namespace multiarm::planning
