#include "multiarm/planning/plan.hpp"

#include "multiarm/core/error.hpp"
#include "multiarm/planning/reactive/reactive.hpp"
#include "multiarm/planning/path_modification/path_modification.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

namespace multiarm::planning {

namespace {

PlanResult unavailable(const scene::Scene& scene, const scene::Problem& problem, const PlanOptions& options,
                       const std::string& what) {
  PlanResult r;
  r.status = PlanStatus::Failed;
  r.reason = what;
  r.scene = scene.name();
  r.problem = problem.name;
  r.profile = trajectory::profileTypeName(options.profile);
  for (const scene::Robot& robot : scene.robots()) r.robot_names.push_back(robot.name);
  r.report.strategy = strategyName(options.strategy);
  return r;
}

}  // namespace

PlanResult plan(const scene::Scene& scene, const scene::Problem& problem, const PlanOptions& options) {
  if (static_cast<int>(problem.arms.size()) != scene.robotCount())
    throw Error("plan: problem " + problem.name + " has " + std::to_string(problem.arms.size()) +
                " arms, scene " + scene.source() + " has " + std::to_string(scene.robotCount()) + " robots");
  switch (options.strategy) {
    case Strategy::TimeAdjustment:
      return planTimeAdjustment(scene, problem, options);
    case Strategy::PathModification:
      return planPathModification(scene, problem, options);
    case Strategy::Reactive: {
      ReactiveOptions reactive;
      reactive.trigger_distance_m = options.reactive_trigger_distance_m;
      return planReactive(scene, problem, options, reactive);
    }
    case Strategy::Auto: {
      PlanResult r = planTimeAdjustment(scene, problem, options);
      // Path modification also when time adjustment failed for another reason (e.g. its
      // smoothed schedule did not certify): Auto promises a plan whenever either strategy has one.
      if (r.solved()) return r;
      PlanOptions other = options;
      other.strategy = Strategy::PathModification;
      PlanResult alt = plan(scene, problem, other);
      // The time spent on the failed attempt is part of the call.
      alt.report.phases.insert(alt.report.phases.begin(), {"time_adjustment_attempt", r.report.planning_time_s});
      alt.report.planning_time_s += r.report.planning_time_s;
      alt.report.collision_checks += r.report.collision_checks;
      if (alt.solved()) {
        alt.collision_type = r.collision_type;
        return alt;
      }
      r.reason += "; path modification: " + alt.reason;
      return r;
    }
  }
  return unavailable(scene, problem, options, "unknown strategy");
}

PlanResult plan(const scene::Scene& scene, const std::string& problem_name, const PlanOptions& options) {
  return plan(scene, scene.problem(problem_name), options);
}

}  // namespace multiarm::planning
