#pragma once
/// @file
/// The synchronous execution of a problem: every robot moves at once along its straight
/// joint-space path through its knots (start, [lift-off, set-down,] goal). Used to tell
/// whether a problem needs collision avoidance at all and which sec. 4.1 type it is.

#include <Eigen/Core>
#include <vector>

#include "multiarm/collision/collision_type.hpp"
#include "multiarm/collision/collision_world.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::collision {

struct SynchronousSamplingRequest {
  int samples = 2001;  ///< composite samples including both ends, >= 2
};

/// Composite joint vectors at equal time steps of the synchronous straight-line execution.
/// Each robot goes linearly (in joint space) between consecutive knots; with `durations` a
/// segment takes its duration [s]. A robot without durations spreads its segments evenly over
/// the longest total duration given in the problem (over one unit of time when none is given).
/// All robots start at t = 0; one that finishes earlier waits at its goal.
/// Sample k is at t = k T / (samples - 1), T that longest total.
/// @throws multiarm::Error when samples < 2 or the problem does not belong to the scene.
std::vector<Eigen::VectorXd> synchronousSamples(const scene::Scene& scene, const scene::Problem& problem,
                                                const SynchronousSamplingRequest& request = {});

struct MotionCheckRequest {
  CollisionTypeRequest classify;
  /// Count a safety-distance violation between robots as a collision (default: contact only).
  bool enforce_safety_distance = false;
};

/// The first robot–robot collision along a sampled composite motion, and its type.
struct MotionCheckResult {
  bool robots_collide = false;     ///< some sample has two robots' links in contact
  int sample = -1;                 ///< first such sample, -1 if none
  int robot_a = -1, robot_b = -1;  ///< the colliding robots (lowest index pair at that sample)
  BodyRef link_a, link_b;          ///< the colliding links
  bool other_collision = false;    ///< some sample collides with an obstacle or itself
  int other_sample = -1;           ///< first such sample
  BodyRef other_a, other_b;
  CollisionTypeResult type;                             ///< sec. 4.1 type of the robot–robot collision (None if none)
  std::vector<std::vector<Eigen::Vector3d>> tip_paths;  ///< per robot, world tip position per sample [m]
};

/// Walks the samples in order, records the first robot–robot collision (and the first
/// obstacle/self collision separately) and classifies the former from the two robots' tip
/// paths (classifyCollision). @throws multiarm::Error on a wrong vector size.
MotionCheckResult checkMotion(CollisionWorld& world, const std::vector<Eigen::VectorXd>& samples,
                              const MotionCheckRequest& request = {});

}  // namespace multiarm::collision
