#include "multiarm/io/collision_map_json.hpp"

#include "multiarm/core/error.hpp"

namespace multiarm::io {

namespace {

using nlohmann::ordered_json;

ordered_json axisJson(const std::vector<int>& robots, const planning::time_adjustment::AxisTiming& axis,
                      const scene::Scene& scene) {
  ordered_json names = ordered_json::array();
  for (int r : robots) names.push_back(scene.robots()[static_cast<std::size_t>(r)].name);
  return {{"robots", names}, {"duration_s", axis.duration_s}, {"adjustable", axis.adjustable}};
}

}  // namespace

ordered_json collisionMapToJson(const planning::time_adjustment::CoordinationStep& step, const scene::Scene& scene) {
  if (!step.map) throw Error("collision map data: the coordination step has no map");
  const planning::time_adjustment::CollisionMap& map = *step.map;
  ordered_json j;
  j["axis1"] = axisJson(step.fixed, step.axis1, scene);
  j["axis2"] = axisJson({step.robot}, step.axis2, scene);
  j["depth"] = map.depth();
  j["resolution"] = map.resolution();
  j["obstacle_fraction"] = map.obstacleFraction();
  j["evaluations"] = map.evaluations();
  ordered_json obstacle = ordered_json::array(), uncertain = ordered_json::array();
  for (const planning::time_adjustment::MapCell& c : map.leaves()) {
    if (c.free) continue;
    // A finest blocked cell beside a free one: the construction stopped at max_depth, so whether
    // it really collides is not known at this resolution.
    const bool boundary = c.size == 1 && (!map.blocked(c.i - 1, c.j) || !map.blocked(c.i + 1, c.j) ||
                                          !map.blocked(c.i, c.j - 1) || !map.blocked(c.i, c.j + 1));
    if (boundary)
      uncertain.push_back({c.i, c.j});
    else
      obstacle.push_back({c.i, c.j, c.size});
  }
  j["obstacle"] = obstacle;
  j["uncertain"] = uncertain;
  const planning::time_adjustment::Schedule& s = step.chosen;
  ordered_json schedule{{"found", s.found},
                        {"method", s.method},
                        {"makespan_s", s.makespan_s},
                        {"delay_s", s.delay_s},
                        {"delayed_axis", s.delayed_axis},
                        {"reason", s.reason}};
  if (s.found) {
    const planning::time_adjustment::MapCurve curve = s.curve(step.axis1, step.axis2);
    schedule["t"] = s.t;
    schedule["s1"] = curve.s1;
    schedule["s2"] = curve.s2;
  }
  j["schedule"] = schedule;
  j["delay"] = {{"found", step.delay.found}, {"makespan_s", step.delay.makespan_s}, {"delay_s", step.delay.delay_s}};
  j["space_time"] = {{"found", step.space_time.found}, {"makespan_s", step.space_time.makespan_s}};
  return j;
}

}  // namespace multiarm::io
