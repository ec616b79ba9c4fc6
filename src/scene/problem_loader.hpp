#pragma once
// A scene file's problems: start, goal, lift-off, set-down, durations and tip paths per robot
// (internal to the scene module; Scene::fromFile is the public way in).

#include <yaml-cpp/yaml.h>

#include <string>

#include "multiarm/scene/problem.hpp"
#include "yaml_reader.hpp"

namespace multiarm::scene {

class Scene;

/// The problem at @p n (key path @p path) of @p scene, whose robots are loaded.
/// @throws multiarm::Error naming the file, the key path, the value and the line.
Problem loadProblem(const YamlReader& y, const Scene& scene, const YAML::Node& n, const std::string& path);

}  // namespace multiarm::scene
