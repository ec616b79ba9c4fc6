#include "multiarm/planning/plan.hpp"

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/certification/distance_series.hpp"
#include "multiarm/planning/fixed_paths/plan_context.hpp"
#include "multiarm/planning/path_modification/path_modification.hpp"
#include "multiarm/planning/reactive/reactive.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

namespace multiarm::planning {

namespace {

// The strategy of @p options on @p context's shared work (not finished).
types::PlanResult runStrategy(fixed_paths::PlanContext& context, types::Strategy strategy) {
  switch (strategy) {
    case types::Strategy::TimeAdjustment:
      return time_adjustment::timeAdjust(context).plan;
    case types::Strategy::PathModification:
      return path_modification::planPathModification(context);
    case types::Strategy::Reactive: {
      reactive::ReactiveOptions reactive;
      reactive.trigger_distance_m = context.options().reactive_trigger_distance_m;
      reactive.deadline = context.deadline();
      types::PlanResult r = reactive::planReactive(context.scene(), context.problem(), context.options(), reactive);
      // The baseline keeps its own report (its own clock and queries); the call's counters.
      context.statistics().addQueries("reactive", r.report.collision_checks);
      return r;
    }
    case types::Strategy::Auto: {
      types::PlanResult r = time_adjustment::timeAdjust(context).plan;
      // Path modification also when time adjustment failed for another reason (e.g. its
      // smoothed schedule did not certify): Auto promises a plan whenever either strategy has
      // one. It reuses the same fixed paths, collision model and classification.
      if (r.solved()) return r;
      double attempt = 0.0;
      for (const types::PhaseTime& p : r.report.phases) attempt += p.seconds;
      types::PlanResult alt = path_modification::planPathModification(context);
      // The time spent on the failed attempt is part of the call.
      alt.report.phases.insert(alt.report.phases.begin(), {"time_adjustment_attempt", attempt});
      alt.coordination = r.coordination;
      if (alt.solved()) return alt;
      r.reason += "; path modification: " + alt.reason;
      return r;
    }
  }
  throw Error("plan: unknown strategy " + std::to_string(static_cast<int>(strategy)));
}

}  // namespace

types::PlanResult plan(const scene::Scene& scene, const scene::Problem& problem, const types::PlanOptions& options) {
  fixed_paths::PlanContext context(scene, problem, options);
  types::PlanResult result = runStrategy(context, options.strategy);
  if (options.distance_series_dt_s > 0.0 && !result.trajectories.empty()) {
    context.clock().skip();
    long queries = 0;
    // The reactive baseline builds its own world; the series then uses the context's. Its cost
    // grows with the makespan over dt: it stops at the call's deadline (left empty, the plan kept).
    result.distance_series = certification::distanceSeries(context.world(), result, options.distance_series_dt_s,
                                                           &queries, context.deadline());
    context.statistics().addQueries("distance_series", queries);
    context.clock().lap(result.report, "distance_series");
  }
  context.finish(result);
  return result;
}

types::PlanResult plan(const scene::Scene& scene, const std::string& problem_name, const types::PlanOptions& options) {
  return plan(scene, scene.problem(problem_name), options);
}

}  // namespace multiarm::planning
