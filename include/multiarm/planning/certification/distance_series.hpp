#pragma once
/// @file
/// The robot–robot minimum distance along a plan at its sample times (the JSON's
/// `report.min_distance_series`), measured by planning with the plan's collision model.

#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::certification {

/// The robot–robot minimum distance and its closest bodies at planSampleTimes(@p result, @p dt)
/// (robot masks, self and obstacles off); empty when there are no trajectories or fewer than
/// two robots. @p queries, when given, is incremented by the distance queries made.
/// @throws multiarm::Error when dt is not positive and finite.
types::DistanceSeries distanceSeries(collision::CollisionWorld& world, const types::PlanResult& result, double dt,
                                     long* queries = nullptr);

}  // namespace multiarm::planning::certification
