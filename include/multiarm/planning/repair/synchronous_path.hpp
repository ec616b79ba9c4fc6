#pragma once
/// @file
/// The synchronous execution of per-robot trajectories (every robot follows its own trajectory
/// at once), sampled at common times: what path repair and the conflict windows work on.

#include <Eigen/Core>
#include <vector>

#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::scene {
class Scene;
}  // namespace multiarm::scene

namespace multiarm::planning::repair {

/// The synchronous execution sampled at common times.
struct SynchronousPath {
  std::vector<double> times;            ///< sample times [s], increasing, first 0, last the makespan
  std::vector<Eigen::VectorXd> states;  ///< composite joint vector at each time
};

/// Samples @p trajectories (one per robot, scene order) at @p samples equal time steps over
/// [0, longest end time]; a robot that has finished stays at its goal. A position within 1e-9 past
/// a joint limit (the rounding of a profile evaluated at a goal on the limit) is put on the limit.
/// @throws multiarm::Error when samples < 2 or the trajectories do not match the scene.
SynchronousPath sampleSynchronous(const scene::Scene& scene, const trajectory::RobotTrajectories& trajectories,
                                  int samples);

}  // namespace multiarm::planning::repair
