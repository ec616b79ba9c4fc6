#pragma once
/// @file
/// Time adjustment (time_adjustment.hpp) as an ompl::base::Planner, named "TimeAdjustment" in
/// OMPL logs, so that OMPL's Benchmark runs it side by side with RRTConnect, PRM, BIT* and the
/// others on the composite space (space_information.hpp).
///
/// The fixed paths: when the problem definition's start and goal are those of one of the
/// scene's problems, that problem's knots (lift-off, set-down) joined by the profile; otherwise
/// each robot's straight joint-space line from its start to its goal. The solution added to the
/// problem definition is the coordinated motion sampled in time (robots that wait repeat their
/// joint values), so its states follow the certified timed trajectories; the trajectories
/// themselves are in lastResult().

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <memory>

#include "multiarm/planning/time_adjustment/time_adjustment.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::ompl_planners {

/// OMPL planner wrapping timeAdjust(). Parameters (OMPL ParamSet): `map_depth`, `schedule`
/// (0 best, 1 delay, 2 space-time), `samples` (states of the returned path).
class TimeAdjustPlanner : public ::ompl::base::Planner {
 public:
  /// @param si     a set-up space information of @p scene (makeSpaceInformation)
  /// @param scene  the scene (must outlive the planner)
  /// @param options strategy options (its strategy field is ignored)
  TimeAdjustPlanner(const ::ompl::base::SpaceInformationPtr& si, const scene::Scene& scene,
                    types::PlanOptions options = {});

  /// Plans from the problem definition's start to its goal (a GoalState, or a
  /// GoalSampleableRegion: its first sample). EXACT_SOLUTION when a certified coordination was
  /// found; ABORT when time adjustment has no solution (lastResult().plan.reason says why);
  /// INVALID_START / INVALID_GOAL / UNRECOGNIZED_GOAL_TYPE for a bad problem definition.
  /// Runs time adjustment; @p ptc is asked before it starts and between its priority orders
  /// and certifications (TIMEOUT when it ended the run without a plan).
  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  using ::ompl::base::Planner::solve;  // solve(double seconds) and friends
  void clear() override;
  /// The states of the last solution as vertices, consecutive ones joined by edges.
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  /// Everything the last solve() computed (plan, maps, schedules).
  const time_adjustment::TimeAdjustmentResult& lastResult() const { return last_; }
  const types::PlanOptions& options() const { return options_; }
  void setOptions(const types::PlanOptions& options) { options_ = options; }
  /// Number of states of the returned path (>= 2).
  int pathSamples() const { return samples_; }
  void setPathSamples(int samples);

 private:
  const scene::Scene* scene_;
  types::PlanOptions options_;
  int samples_ = 201;
  time_adjustment::TimeAdjustmentResult last_;
  std::shared_ptr<::ompl::geometric::PathGeometric> solution_;
};

}  // namespace multiarm::planning::ompl_planners
