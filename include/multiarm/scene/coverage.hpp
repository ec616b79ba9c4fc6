#pragma once
/// @file
/// What a collision certificate of a scene covers: per robot, the links drawn but left out of
/// the collision model (`visual_only`) and the body pairs that are never checked (allowed pairs).
/// `multiarm check` and every plan report list them.

#include <string>
#include <vector>

#include "multiarm/scene/scene.hpp"

namespace multiarm::scene {

/// A pair of bodies ("robot/link" or an obstacle name) that is never checked, and why:
/// "adjacent" (consecutive collision links of one arm) or "scene" (`allowed_collisions`).
struct UncheckedPair {
  std::string a, b;
  std::string reason;
};

/// What certificates leave out for one robot.
struct RobotCoverage {
  std::string robot;
  std::vector<VisualOnlyLink> visual_only;   ///< links with no collision geometry, with the scene's reason
  std::vector<UncheckedPair> allowed_pairs;  ///< allowed pairs whose first robot body is this robot's
};

/// One entry per robot, in scene order.
std::vector<RobotCoverage> certificateCoverage(const Scene& scene);

}  // namespace multiarm::scene
