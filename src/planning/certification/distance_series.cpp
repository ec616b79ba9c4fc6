#include "multiarm/planning/certification/distance_series.hpp"

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::certification {

types::DistanceSeries distanceSeries(collision::CollisionWorld& world, const types::PlanResult& result, double dt,
                                     long* queries, const types::Deadline& deadline) {
  types::DistanceSeries series;
  const std::vector<double> times = types::planSampleTimes(result, dt);
  if (times.empty() || world.scene().robotCount() < 2) return series;
  collision::DistanceRequest request;
  request.self = false;
  request.obstacles = false;
  series.t.reserve(times.size());
  for (double t : times) {
    // The clock every 256 queries (a query is a few microseconds).
    if ((series.t.size() & 255u) == 0 && deadline.passed()) {
      if (queries != nullptr) *queries += static_cast<long>(series.t.size());
      types::DistanceSeries cut;
      cut.timed_out = true;
      return cut;
    }
    const collision::DistanceResult d = world.distance(result.positionsAt(t), request);
    series.t.push_back(t);
    series.distance_m.push_back(d.robot_robot.distance);
    series.pairs.emplace_back(world.bodyName(d.robot_robot.a), world.bodyName(d.robot_robot.b));
  }
  if (queries != nullptr) *queries += static_cast<long>(times.size());
  return series;
}

}  // namespace multiarm::planning::certification
