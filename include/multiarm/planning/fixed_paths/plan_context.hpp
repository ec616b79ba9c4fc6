#pragma once
/// @file
/// One planning call's shared work (the pipeline of plan()): the options validated once, the
/// fixed paths built once, one collision model of the scene, one classification of the
/// synchronous fixed-path motion, one phase clock and the statistics. plan() makes one and
/// hands it to the strategy; Auto hands the same one to both strategies, so nothing is built
/// twice. Everything is built on first use (the reactive baseline needs no fixed paths).

#include <functional>
#include <memory>
#include <optional>

#include "multiarm/collision/collision_type.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/types/deadline.hpp"
#include "multiarm/planning/types/phase_clock.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::collision {
class CollisionWorld;
}

namespace multiarm::planning::fixed_paths {

/// Samples of the synchronous fixed-path motion classified by sec. 4.1 (collision::checkMotion).
inline constexpr int kClassificationSamples = 101;

/// The shared work of one planning call (see the file comment). Not copyable; the scene,
/// problem and options must outlive it.
class PlanContext {
 public:
  /// Validates @p options for the scene (validatePlanOptions, the planner name) and the
  /// problem's arm count. @throws multiarm::Error naming the option or the counts.
  PlanContext(const scene::Scene& scene, const scene::Problem& problem, const types::PlanOptions& options);
  ~PlanContext();
  PlanContext(const PlanContext&) = delete;
  PlanContext& operator=(const PlanContext&) = delete;

  const scene::Scene& scene() const { return scene_; }
  const scene::Problem& problem() const { return problem_; }
  const types::PlanOptions& options() const { return options_; }

  /// The plan's collision model of the whole scene (built on first use).
  collision::CollisionWorld& world();
  /// The fixed paths (fixedPaths(scene, problem, fixedPathsRequest(options)), built on first use).
  const FixedPathsResult& fixedPaths();
  /// Sec. 4.1 type of the synchronous motion of the fixed paths (kClassificationSamples
  /// samples over [0, longest end]); None when the fixed paths failed or the deadline passed
  /// before (not classified then). Classified once.
  collision::CollisionType classification();

  /// A result with the scene, problem, profile, robot names, @p strategy and the classification
  /// (when it was made) filled in.
  types::PlanResult newResult(types::Strategy strategy) const;
  /// Laps go to the report given; the shared work laps into its own phases, merged by finish().
  types::PhaseClock& clock() { return clock_; }
  types::PlanStatistics& statistics() { return statistics_; }
  /// options().time_limit_s from the context's construction (the start of plan()): every phase
  /// asks it (fixed paths, maps, smoothing, OMPL, certification, the report).
  const types::Deadline& deadline() const { return deadline_; }
  /// certificationFor(options()) with the deadline.
  types::CertificationSettings certification() const;
  /// Completes @p result: the shared work's phases first, the statistics (collision models
  /// built on this thread since the context was made), collision_checks = all queries counted,
  /// planning_time_s since the context was made.
  void finish(types::PlanResult& result);

  /// Asked between steps (an OMPL PlannerTerminationCondition, TimeAdjustPlanner); a strategy
  /// that sees it true gives up (Failed). Empty: never.
  std::function<bool()> stop;
  bool stopRequested() const { return stop && stop(); }

 private:
  const scene::Scene& scene_;
  const scene::Problem& problem_;
  const types::PlanOptions& options_;
  types::PhaseClock clock_;
  types::Deadline deadline_;
  types::PlanReport shared_;  // phases of the shared work
  types::PlanStatistics statistics_;
  long models_at_start_ = 0;
  std::unique_ptr<collision::CollisionWorld> world_;
  std::optional<FixedPathsResult> fixed_;
  std::optional<collision::CollisionType> type_;
};

}  // namespace multiarm::planning::fixed_paths
