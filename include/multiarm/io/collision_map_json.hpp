#pragma once
/// @file
/// The data of a time-adjustment collision map (planning/time_adjustment/collision_map.hpp) as
/// JSON, for tools/plot_collision_map.py and for readers who want the numbers behind the picture.
///
/// Format (every length in finest cells, h = 1 / resolution of each path parameter):
/// {"axis1": {"robots": [...], "duration_s", "adjustable"}, "axis2": {...},
///  "depth", "resolution", "obstacle_fraction", "evaluations",
///  "obstacle": [[i, j, size], ...]   blocked leaves covering [i h, (i+size) h] × [j h, (j+size) h],
///  "uncertain": [[i, j], ...]        finest blocked cells next to a proved-free cell: at the map's
///                                    resolution neither proved free nor known to collide,
///  "schedule": {"found", "method", "makespan_s", "delay_s", "delayed_axis", "reason", "t", "s1", "s2"},
///  "delay": {"found", "makespan_s", "delay_s"}, "space_time": {"found", "makespan_s"}}
/// s1 and s2 are the schedule's polyline in map coordinates (s_i = τ_i / T_i), t its real time [s].

#include <string>

#include <nlohmann/json.hpp>

#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::io {

/// The JSON above for one coordination step of @p scene. @throws multiarm::Error when the step has no map.
nlohmann::ordered_json collisionMapToJson(const planning::time_adjustment::CoordinationStep& step,
                                          const scene::Scene& scene);

}  // namespace multiarm::io
