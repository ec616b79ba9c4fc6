#include "multiarm/planning/time_adjustment/adjustability.hpp"

#include <algorithm>

#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

namespace multiarm::planning::time_adjustment {

TimeAdjustability timeAdjustability(const scene::Scene& scene, const scene::Problem& problem,
                                    const types::PlanOptions& options) {
  types::PlanOptions ta_options = options;
  ta_options.strategy = types::Strategy::TimeAdjustment;
  const TimeAdjustmentResult ta = timeAdjust(scene, problem, ta_options);
  TimeAdjustability out;
  out.collision_type = ta.plan.collision_type;
  out.rule_time_adjustable = collision::timeAdjustable(out.collision_type);
  out.solved = ta.plan.status == types::PlanStatus::Solved;
  // The map's verdict: a schedule on every map. A solved plan had one; an unsolved one kept the
  // steps of its first failing order, whose last step says whether a schedule existed.
  const bool fixed_paths_ok = !ta.nominal.empty();
  out.time_adjustable =
      fixed_paths_ok &&
      (out.solved || (!ta.steps.empty() && std::all_of(ta.steps.begin(), ta.steps.end(), [](const CoordinationStep& s) {
         return s.delay.found || s.space_time.found;
       })));
  out.rule_agrees = out.rule_time_adjustable == out.time_adjustable;
  if (out.solved) {
    out.method = ta.plan.report.method;
    out.makespan_s = ta.plan.report.makespan_s;
    for (double d : ta.plan.report.start_delays_s) out.delay_s = std::max(out.delay_s, d);
  } else {
    out.reason = ta.plan.reason;
  }
  return out;
}

}  // namespace multiarm::planning::time_adjustment
