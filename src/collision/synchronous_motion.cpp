#include "multiarm/collision/synchronous_motion.hpp"

#include <algorithm>

#include "multiarm/core/error.hpp"

namespace multiarm::collision {

std::vector<Eigen::VectorXd> synchronousSamples(const scene::Scene& scene, const scene::Problem& problem,
                                                const SynchronousSamplingRequest& request) {
  if (request.samples < 2) {
    throw Error("synchronousSamples: samples must be >= 2, got " + std::to_string(request.samples));
  }
  const int n_robots = scene.robotCount();
  if (static_cast<int>(problem.arms.size()) != n_robots) {
    throw Error(scene.source() + ": problem '" + problem.name + "' has " + std::to_string(problem.arms.size()) +
                " arms, the scene " + std::to_string(n_robots) + " robots");
  }
  // Knot times per robot: durations where given; robots without durations spread their
  // segments evenly over the longest given total (or over 1 when none is given).
  double longest = 0.0;
  for (const auto& arm : problem.arms) {
    if (arm.durations) longest = std::max(longest, (*arm.durations)[0] + (*arm.durations)[1] + (*arm.durations)[2]);
  }
  const double horizon = longest > 0.0 ? longest : 1.0;
  std::vector<std::vector<Eigen::VectorXd>> knots(n_robots);
  std::vector<std::vector<double>> times(n_robots);
  for (int r = 0; r < n_robots; ++r) {
    const auto& arm = problem.arms[r];
    if (arm.start.size() != scene.robots()[r].dof() || arm.goal.size() != scene.robots()[r].dof()) {
      throw Error(scene.source() + ": problem '" + problem.name + "' does not fit robot '" + scene.robots()[r].name +
                  "'");
    }
    knots[r] = arm.knots();
    const int segments = static_cast<int>(knots[r].size()) - 1;
    times[r].push_back(0.0);
    for (int s = 0; s < segments; ++s) {
      times[r].push_back(times[r].back() + (arm.durations ? (*arm.durations)[s] : horizon / segments));
    }
  }
  std::vector<Eigen::VectorXd> out;
  out.reserve(request.samples);
  for (int k = 0; k < request.samples; ++k) {
    const double t = horizon * k / (request.samples - 1);
    Eigen::VectorXd q(scene.totalDof());
    for (int r = 0; r < n_robots; ++r) {
      const auto& tr = times[r];
      const auto& kr = knots[r];
      // Segment containing t (the last one when t is past this robot's end: it waits at its goal).
      size_t seg = tr.size() - 2;
      for (size_t s = 0; s + 1 < tr.size(); ++s) {
        if (t <= tr[s + 1]) {
          seg = s;
          break;
        }
      }
      const double u = std::clamp((t - tr[seg]) / (tr[seg + 1] - tr[seg]), 0.0, 1.0);
      q.segment(scene.robots()[r].offset, scene.robots()[r].dof()) = (1.0 - u) * kr[seg] + u * kr[seg + 1];
    }
    out.push_back(std::move(q));
  }
  return out;
}

MotionCheckResult checkMotion(CollisionWorld& world, const std::vector<Eigen::VectorXd>& samples,
                              const MotionCheckRequest& request) {
  const scene::Scene& scene = world.scene();
  MotionCheckResult result;
  result.tip_paths.assign(scene.robotCount(), {});
  for (auto& p : result.tip_paths) p.reserve(samples.size());
  CollisionRequest robots_only;
  robots_only.robot_robot = true;
  robots_only.obstacles = false;
  robots_only.self_collision = false;
  robots_only.enforce_safety_distance = request.enforce_safety_distance;
  CollisionRequest others;
  others.robot_robot = false;
  others.enforce_safety_distance = false;
  for (int k = 0; k < static_cast<int>(samples.size()); ++k) {
    if (!result.robots_collide) {
      const CollisionResult c = world.collide(samples[k], robots_only);
      if (!c.valid()) {
        result.robots_collide = true;
        result.sample = k;
        result.link_a = c.first_a;
        result.link_b = c.first_b;
        result.robot_a = std::min(c.first_a.robot, c.first_b.robot);
        result.robot_b = std::max(c.first_a.robot, c.first_b.robot);
        if (c.first_a.robot > c.first_b.robot) std::swap(result.link_a, result.link_b);
      }
    } else {
      world.setConfiguration(samples[k]);
    }
    if (!result.other_collision) {
      const CollisionResult c = world.collide(samples[k], others);
      if (c.in_collision) {
        result.other_collision = true;
        result.other_sample = k;
        result.other_a = c.first_a;
        result.other_b = c.first_b;
      }
    }
    for (int r = 0; r < scene.robotCount(); ++r) result.tip_paths[r].push_back(world.tipPose(r).translation());
  }
  if (result.robots_collide && samples.size() >= 2) {
    result.type = classifyCollision(result.tip_paths[result.robot_a], result.tip_paths[result.robot_b], result.sample,
                                    request.classify);
  }
  return result;
}

}  // namespace multiarm::collision
