#pragma once
/// @file
/// Counters of one planning call (PlanReport::statistics): what was built and how many distance
/// queries each phase made, so that tests and readers can see that a plan computes its inputs
/// once (fixed paths, collision model) and which phase spends the queries.

#include <string>
#include <vector>

namespace multiarm::planning::types {

/// Distance queries of one phase of a planning call.
struct PhaseQueries {
  std::string phase;  ///< "fixed_paths", "classification", "collision_map", "certification", ...
  long queries = 0;   ///< collision::CollisionWorld distance/collision calls
};

/// Counters of one planning call.
struct PlanStatistics {
  int fixed_path_builds = 0;  ///< fixedPaths() runs (1 per call, Auto included)
  /// Collision models (collision::CollisionWorld built from a scene) built during the call, on
  /// the calling thread (collision::collisionModelsBuilt()): the plan's one world (the fixed
  /// paths' static check included), plus a one-robot world per robot whose fixed path needs a
  /// static detour (the detour's OMPL space is a one-robot scene).
  long collision_models_built = 0;
  int time_adjustment_runs = 0;                ///< time-adjustment strategy runs
  std::vector<PhaseQueries> distance_queries;  ///< by phase, in first-use order

  /// Adds @p queries to @p phase (appended when new).
  void addQueries(const std::string& phase, long queries);
  /// Sum over the phases.
  long totalQueries() const;
};

}  // namespace multiarm::planning::types
