#include "multiarm/planning/ompl_planners/time_adjust_planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/goals/GoalState.h>

#include <algorithm>

#include "multiarm/core/error.hpp"
#include "multiarm/planning/fixed_paths/plan_context.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/space_information.hpp"

namespace multiarm::planning::ompl_planners {

namespace ob = ::ompl::base;

TimeAdjustPlanner::TimeAdjustPlanner(const ob::SpaceInformationPtr& si, const scene::Scene& scene,
                                     types::PlanOptions options)
    : ob::Planner(si, "TimeAdjustment"), scene_(&scene), options_(std::move(options)) {
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  ompl::compositeSpace(*si);  // throws when the space is not a multiarm composite space
  params().declareParam<int>(
      "map_depth", [this](int d) { options_.time_adjustment.map_depth = d; },
      [this] { return options_.time_adjustment.map_depth; });
  params()["map_depth"].setRangeSuggestion("2:10");
  params().declareParam<int>(
      "schedule",
      [this](int s) { options_.time_adjustment.schedule = static_cast<types::ScheduleMethod>(std::clamp(s, 0, 2)); },
      [this] { return static_cast<int>(options_.time_adjustment.schedule); });
  params()["schedule"].setRangeSuggestion("0:2");
  params().declareParam<int>(
      "samples", [this](int s) { setPathSamples(s); }, [this] { return samples_; });
  params()["samples"].setRangeSuggestion("2:100000");
}

void TimeAdjustPlanner::setPathSamples(int samples) {
  if (samples < 2) throw Error("TimeAdjustPlanner: samples must be >= 2, got " + std::to_string(samples));
  samples_ = samples;
}

void TimeAdjustPlanner::clear() {
  Planner::clear();
  last_ = time_adjustment::TimeAdjustmentResult{};
  solution_.reset();
}

ob::PlannerStatus TimeAdjustPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ompl::CompositeSpace& space = ompl::compositeSpace(*si_);
  const ob::State* start = pdef_->getStartStateCount() > 0 ? pdef_->getStartState(0) : nullptr;
  if (start == nullptr) return ob::PlannerStatus::INVALID_START;
  ob::State* goal_state = si_->allocState();
  bool have_goal = false;
  if (pdef_->getGoal()->hasType(ob::GOAL_STATE)) {
    si_->copyState(goal_state, pdef_->getGoal()->as<ob::GoalState>()->getState());
    have_goal = true;
  } else if (pdef_->getGoal()->hasType(ob::GOAL_SAMPLEABLE_REGION)) {
    auto gs = pdef_->getGoal()->as<ob::GoalSampleableRegion>();
    if (gs->maxSampleCount() > 0) {
      gs->sampleGoal(goal_state);
      have_goal = true;
    }
  }
  if (!have_goal) {
    si_->freeState(goal_state);
    return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  }
  const Eigen::VectorXd qs = space.toVector(start), qg = space.toVector(goal_state);
  si_->freeState(goal_state);

  // The scene's problem with this start and goal, if any; else straight lines.
  const scene::Problem* problem = nullptr;
  for (const scene::Problem& p : scene_->problems())
    if (p.start.size() == qs.size() && (p.start - qs).norm() < 1e-9 && (p.goal - qg).norm() < 1e-9) problem = &p;
  scene::Problem line;
  if (problem == nullptr) {
    line.name = "ompl_problem";
    line.start = qs;
    line.goal = qg;
    for (int r = 0; r < scene_->robotCount(); ++r) {
      scene::ArmTask task;
      task.start = scene_->slice(qs, r);
      task.goal = scene_->slice(qg, r);
      line.arms.push_back(task);
    }
    problem = &line;
  }
  if (ptc()) return ob::PlannerStatus::TIMEOUT;
  // The strategy asks the termination condition between its priority orders.
  fixed_paths::PlanContext context(*scene_, *problem, options_);
  context.stop = [&ptc] { return ptc(); };
  last_ = time_adjustment::timeAdjust(context);
  context.finish(last_.plan);
  if (!last_.plan.solved()) {
    const bool stopped = last_.plan.status == types::PlanStatus::Failed && ptc();
    return stopped ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
  }

  solution_ = std::make_shared<::ompl::geometric::PathGeometric>(si_);
  ob::State* s = si_->allocState();
  const double T = last_.plan.report.makespan_s;
  for (int k = 0; k < samples_; ++k) {
    space.fromVector(last_.plan.positionsAt(T * k / (samples_ - 1)), s);
    solution_->append(s);
  }
  si_->freeState(s);
  pdef_->addSolutionPath(solution_, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void TimeAdjustPlanner::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  if (!solution_) return;
  const auto& states = solution_->getStates();
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k == 0)
      data.addStartVertex(ob::PlannerDataVertex(states[k]));
    else if (k + 1 == states.size())
      data.addGoalVertex(ob::PlannerDataVertex(states[k]));
    else
      data.addVertex(ob::PlannerDataVertex(states[k]));
    if (k > 0) data.addEdge(ob::PlannerDataVertex(states[k - 1]), ob::PlannerDataVertex(states[k]));
  }
}

}  // namespace multiarm::planning::ompl_planners
