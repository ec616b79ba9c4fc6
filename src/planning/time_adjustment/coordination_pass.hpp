#pragma once
/// @file
/// One prioritized pass of time adjustment (time_adjustment.hpp): the robots of an order
/// scheduled one by one, each against the scheduled robots it can meet, on their collision map.
/// Private to the strategy (timeAdjust runs the passes of its orders, one thread or several).

#include <string>
#include <vector>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/schedule.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/outcome.hpp"
#include "multiarm/planning/types/phase_clock.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"
#include "multiarm/trajectory/joint_trajectory.hpp"

namespace multiarm::planning::time_adjustment {

struct Candidate {
  Schedule schedule;
  trajectory::RobotTrajectories trajs;  // all robots, scene order
  double makespan = 0.0;
  double scale = 1.0;
};

// One full prioritized pass with a given order. Returns the candidates of the last step
// sorted by makespan (the earlier steps keep their shortest candidate), or a reason.
struct Pass {
  // Done: finals holds the candidates. Impossible: a step's map admits no schedule for this order
  // (reason). GaveUp: the deadline passed, the pass proves nothing (reason says where).
  types::Outcome outcome = types::Outcome::Impossible;
  std::string reason;
  std::vector<CoordinationStep> steps;
  std::vector<Candidate> finals;  // candidates for the whole set, best first
  long queries = 0;               // collision maps
  long refine_queries = 0;        // delay refinement
};

// What a pass shares: the workers' collision worlds (worker 0 is the plan's own; a pass builds its maps on all of them)
// and which robot pairs can interact at all (swept_bounds.hpp); `interacts` empty: every pair may.
struct PassResources {
  std::vector<collision::CollisionWorld*> worlds;
  std::vector<std::vector<bool>> interacts;
  bool mayInteract(int a, int b) const { return interacts.empty() || interacts[a][b]; }
};

/// A(s), s = t / T: displacement bound of the robots in @p group following @p trajs over [0, T].
DisplacementBound groupBound(const scene::Scene& scene, const std::vector<int>& group,
                             const trajectory::RobotTrajectories& trajs, double T);

/// The latest end time of the robots in @p group [s].
double endTime(const std::vector<int>& group, const trajectory::RobotTrajectories& trajs);

/// One full pass with @p order (see Pass). Laps @p clock into @p report's phases.
Pass runOrder(const scene::Scene& scene, const PassResources& resources, const std::vector<int>& order,
              const trajectory::RobotTrajectories& nominal, const std::vector<DisplacementBound>& nominal_bounds,
              const types::PlanOptions& options, const types::Deadline& deadline, types::PhaseClock& clock,
              types::PlanReport& report);

}  // namespace multiarm::planning::time_adjustment
