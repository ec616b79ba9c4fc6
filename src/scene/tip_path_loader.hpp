#pragma once
// The scene key `tip_path` of a problem (internal to the scene module).

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "multiarm/scene/tip_path.hpp"
#include "yaml_reader.hpp"

namespace multiarm::scene {

class Scene;

/// `tip_path: {ROBOT: {waypoints: [{xyz: [x, y, z], rpy: [r, p, y]}, ...], speed: S, blend: B,
/// angular_speed: W}}` at @p n (key path @p path) of problem @p problem: per robot of @p scene
/// (scene order), its followed tool path or nothing. Waypoints are tool poses in the world frame.
/// @throws multiarm::Error naming the file, the key path (down to the waypoint), the problem,
/// the robot, the waypoint index and its value: a wrong field, an unreachable waypoint, a
/// singular pose on the way, a joint limit the path would break.
std::vector<std::optional<TipPath>> loadTipPaths(const YamlReader& y, const Scene& scene, const YAML::Node& n,
                                                 const std::string& path, const std::string& problem);

}  // namespace multiarm::scene
