#pragma once
// Library-internal: the strict loader of a scene's `surveys:` block (scene/survey.hpp), called by
// the scene loader once robots, obstacles and problems are loaded.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "multiarm/scene/survey.hpp"

namespace multiarm::scene {

class Scene;

/// The surveys of @p node (a YAML list) for @p scene; @p source names the file in messages.
/// @throws multiarm::Error "<file>: surveys[i](name).key: what (value: v) [line N]" on the first problem.
std::vector<Survey> loadSurveys(const Scene& scene, const YAML::Node& node, const std::string& source);

}  // namespace multiarm::scene
