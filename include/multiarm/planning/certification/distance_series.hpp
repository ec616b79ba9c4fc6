#pragma once
/// @file
/// The robot–robot minimum distance along a plan at its sample times (the JSON's
/// `report.min_distance_series`), measured by planning with the plan's collision model.

#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::certification {

/// The robot–robot minimum distance and its closest bodies at planSampleTimes(@p result, @p dt)
/// (robot masks, self and obstacles off); empty when there are no trajectories or fewer than
/// two robots. @p queries, when given, is incremented by the distance queries made. Its cost is
/// one query per sample (a one-hour plan at dt 0.01 s: 360 000), so it honours the planning
/// call's @p deadline: past it the series is left empty with DistanceSeries::timed_out set.
/// @throws multiarm::Error when dt is not positive and finite.
types::DistanceSeries distanceSeries(collision::CollisionWorld& world, const types::PlanResult& result, double dt,
                                     long* queries = nullptr, const types::Deadline& deadline = {});

}  // namespace multiarm::planning::certification
