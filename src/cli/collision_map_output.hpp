#pragma once
// `multiarm plan --collision-map FILE`: the time-adjustment collision map of the problem, as its
// data (.json, io/collision_map_json.hpp), a labelled picture (.png: tools/plot_collision_map.py
// with Debian's /usr/bin/python3 and matplotlib draws it from that data) or the bare image
// (.ppm/.pgm, io/png_collision_map.hpp).

#include <string>

#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

/// Recomputes time adjustment for @p problem with @p options (deterministic) and writes its first
/// map. @throws multiarm::Error naming --collision-map on a bad extension, a problem without a map
/// or a failed plot.
void writeCollisionMap(const scene::Scene& scene, const scene::Problem& problem, const planning::PlanOptions& options,
                       const std::string& path);

}  // namespace multiarm::cli
