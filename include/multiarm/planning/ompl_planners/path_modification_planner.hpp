#pragma once
/// @file
/// Path modification (path_modification.hpp) as an ompl::base::Planner, named
/// "PathModification" in OMPL logs, so OMPL's Benchmark runs it beside the stock planners on
/// the composite space (space_information.hpp).
///
/// The planner's fixed path: when the problem definition's start and goal are the first and
/// last states of the synchronous path given at construction, that path (the robots'
/// profiled paths, conflict_window.hpp); otherwise the straight composite segment from start
/// to goal, sampled. Its solution is the geometric composite path (local repairs spliced
/// in, or the start-to-goal fallback); time parameterization is plan()'s business.

#include <ompl/base/Planner.h>
#include <ompl/geometric/PathGeometric.h>

#include <cstdint>
#include <optional>
#include <string>

#include "multiarm/planning/repair/conflict_window.hpp"
#include "multiarm/planning/repair/path_repair.hpp"

namespace multiarm::planning::ompl_planners {

/// OMPL planner wrapping modifyPath(). Parameters (OMPL's ParamSet, e.g. for Benchmark
/// configurations): `planner` (inner planner name), `path_samples`, `max_widenings`,
/// `widen_step`, `attempt_time`, `simplify` (0/1), `seed` (0: leave OMPL's RNG alone).
class PathModificationPlanner : public ::ompl::base::Planner {
 public:
  /// @param si      a set-up composite space information (makeSpaceInformation)
  /// @param fixed   the synchronous execution of the robots' fixed paths, if any
  PathModificationPlanner(const ::ompl::base::SpaceInformationPtr& si,
                          std::optional<repair::SynchronousPath> fixed = std::nullopt,
                          repair::PathModificationOptions options = {}, std::string inner_planner = "RRTConnect");

  /// Runs path modification from the problem definition's start to its goal (a GoalState, or
  /// any GoalSampleableRegion: its first sample). EXACT_SOLUTION with the composite path added
  /// to the problem definition, or TIMEOUT / ABORT when no certified path was found.
  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  /// The states of the last solution as vertices, consecutive ones joined by edges.
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  /// The geometric outcome of the last solve() (windows, repairs, fallback).
  const repair::PathModificationResult& lastResult() const { return last_; }
  const std::string& innerPlanner() const { return inner_planner_; }
  /// @throws multiarm::Error on an unknown planner name.
  void setInnerPlanner(const std::string& name);
  const repair::PathModificationOptions& options() const { return options_; }
  void setOptions(const repair::PathModificationOptions& options) { options_ = options; }
  /// Seed applied (OmplSeedScope) at the start of each solve(); 0 leaves OMPL's RNG alone.
  void setSeed(std::uint32_t seed) { seed_ = seed; }
  std::uint32_t seed() const { return seed_; }

 private:
  std::optional<repair::SynchronousPath> fixed_;
  repair::PathModificationOptions options_;
  std::string inner_planner_;
  std::uint32_t seed_ = 0;
  repair::PathModificationResult last_;
  /// The last solution; getPlannerData() points its vertices at these states.
  std::shared_ptr<::ompl::geometric::PathGeometric> solution_;
};

}  // namespace multiarm::planning::ompl_planners
