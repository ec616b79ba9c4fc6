#pragma once
// `multiarm plan --collision-map FILE`: the time-adjustment collision map of the problem, as its
// data (.json, io/collision_map_json.hpp), a labelled picture (.png: tools/plot_collision_map.py
// with Debian's /usr/bin/python3 and matplotlib draws it from that data) or the bare image
// (.ppm/.pgm, io/png_collision_map.hpp).

#include <string>

#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

/// Checks the file name's extension. @throws multiarm::Error naming --collision-map otherwise.
void checkCollisionMapPath(const std::string& path);

/// Writes the map of @p step (with its chosen schedule) to @p path in the format its extension
/// names. @throws multiarm::Error naming --collision-map on a bad extension, a step without a map
/// or a failed plot.
/// The bytes of the collision-map file @p path (.json data, .png labelled picture, .ppm/.pgm image).
std::string collisionMapBytes(const scene::Scene& scene, const planning::time_adjustment::CoordinationStep& step,
                              const std::string& path);

}  // namespace multiarm::cli
