#include "multiarm/planning/certification/distance_series.hpp"

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::certification {

types::DistanceSeries distanceSeries(collision::CollisionWorld& world, const types::PlanResult& result, double dt,
                                     long* queries) {
  types::DistanceSeries series;
  const std::vector<double> times = types::planSampleTimes(result, dt);
  if (times.empty() || world.scene().robotCount() < 2) return series;
  collision::DistanceRequest request;
  request.self = false;
  request.obstacles = false;
  series.t.reserve(times.size());
  for (double t : times) {
    const collision::DistanceResult d = world.distance(result.positionsAt(t), request);
    series.t.push_back(t);
    series.distance_m.push_back(d.robot_robot.distance);
    series.pairs.emplace_back(world.bodyName(d.robot_robot.a), world.bodyName(d.robot_robot.b));
  }
  if (queries != nullptr) *queries += static_cast<long>(times.size());
  return series;
}

}  // namespace multiarm::planning::certification
