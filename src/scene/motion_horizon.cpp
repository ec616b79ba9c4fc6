#include "multiarm/scene/motion_horizon.hpp"

#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::scene {

double minimumMotionDuration(const Robot& robot, const ArmTask& task, int* limiting_joint) {
  const std::vector<Eigen::VectorXd> knots = task.knots();
  double longest = 0.0;
  int limiting = -1;
  for (int j = 0; j < robot.dof(); ++j) {
    double path = 0.0;
    for (std::size_t k = 1; k < knots.size(); ++k) path += std::abs(knots[k][j] - knots[k - 1][j]);
    const double net = std::abs(task.goal[j] - task.start[j]);
    // Velocity bound on the whole path; from rest to rest, half the net displacement is covered
    // while accelerating at most a: t >= 2·sqrt(|Δq|/a).
    const double t = std::max(path / robot.velocity[j], 2.0 * std::sqrt(net / robot.acceleration[j]));
    if (t > longest || (std::isnan(t) && limiting < 0)) {
      longest = t;
      limiting = j;
    }
  }
  if (limiting_joint) *limiting_joint = limiting;
  return longest;
}

void checkMotionHorizon(const Scene& scene, double horizon_s) {
  if (!(horizon_s > 0.0)) throw Error("motion horizon: " + formatValue(horizon_s) + " s (must be positive)");
  for (const Problem& problem : scene.problems()) {
    for (std::size_t r = 0; r < problem.arms.size() && r < scene.robots().size(); ++r) {
      const Robot& robot = scene.robots()[r];
      const ArmTask& task = problem.arms[r];
      const std::string where = scene.source() + ": problem '" + problem.name + "': robot '" + robot.name + "'";
      if (task.durations) {
        for (int k = 0; k < 3; ++k) {
          const double d = (*task.durations)[static_cast<std::size_t>(k)];
          if (d < kMinSegmentDuration_s) {
            throw Error(where + ": durations[" + std::to_string(k) + "]: " + formatValue(d) + " s is shorter than " +
                        formatValue(kMinSegmentDuration_s) + " s (the profiles cannot be solved)");
          }
        }
        const double total = (*task.durations)[0] + (*task.durations)[1] + (*task.durations)[2];
        if (!(total <= horizon_s)) {
          throw Error(where + ": durations add up to " + formatValue(total) + " s, beyond the motion horizon of " +
                      formatValue(horizon_s) + " s");
        }
      }
      int j = -1;
      const double t = minimumMotionDuration(robot, task, &j);
      if (!(t <= horizon_s)) {
        throw Error(where + ": needs at least " + formatValue(t) + " s at its limits (joint '" + robot.jointNames()[j] +
                    "': velocity limit " + formatValue(robot.velocity[j]) + ", acceleration limit " +
                    formatValue(robot.acceleration[j]) + "), beyond the motion horizon of " + formatValue(horizon_s) +
                    " s; are the limits in SI units?");
      }
    }
  }
}

}  // namespace multiarm::scene
