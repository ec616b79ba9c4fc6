#include "multiarm/planning/fixed_paths/plan_context.hpp"

#include <algorithm>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/collision/synchronous_motion.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning::fixed_paths {

PlanContext::PlanContext(const scene::Scene& scene, const scene::Problem& problem, const types::PlanOptions& options)
    : scene_(scene), problem_(problem), options_(options), models_at_start_(collision::collisionModelsBuilt()) {
  if (static_cast<int>(problem.arms.size()) != scene.robotCount())
    throw Error("plan: problem " + problem.name + " has " + std::to_string(problem.arms.size()) + " arms, scene " +
                scene.source() + " has " + std::to_string(scene.robotCount()) + " robots");
  types::validatePlanOptions(options, scene.robotCount());
  if (options.strategy != types::Strategy::Reactive) ompl::checkPlannerName(options.planner, "option planner");
  deadline_ = types::Deadline::after(options.time_limit_s, options.cancel);
}

types::CertificationSettings PlanContext::certification() const {
  types::CertificationSettings settings = types::certificationFor(options_);
  settings.deadline = deadline_;
  return settings;
}

PlanContext::~PlanContext() = default;

collision::CollisionWorld& PlanContext::world() {
  if (!world_) world_ = std::make_unique<collision::CollisionWorld>(scene_);
  return *world_;
}

const FixedPathsResult& PlanContext::fixedPaths() {
  if (!fixed_) {
    clock_.skip();
    FixedPathsRequest request = fixedPathsRequest(options_, scene_.robotCount());
    request.deadline = deadline_;
    fixed_ = planning::fixed_paths::fixedPaths(world(), problem_, request);  // the plan's one collision model
    ++statistics_.fixed_path_builds;
    statistics_.addQueries("fixed_paths", fixed_->distance_queries);
    clock_.lap(shared_, "paths");
  }
  return *fixed_;
}

collision::CollisionType PlanContext::classification() {
  if (!type_) {
    const FixedPathsResult& fixed = fixedPaths();
    // Past the deadline no classification queries are made (the strategy that asked gives up on
    // the deadline itself): not classified, None.
    if (fixed.ok() && deadline_.passed()) return collision::CollisionType::None;
    type_ = collision::CollisionType::None;
    if (fixed.ok()) {
      clock_.skip();
      collision::CollisionWorld& w = world();
      double T = 0.0;
      for (const FixedPath& p : fixed.paths) T = std::max(T, p.trajectory.endTime());
      std::vector<Eigen::VectorXd> qs;
      qs.reserve(kClassificationSamples);
      for (int k = 0; k < kClassificationSamples; ++k) {
        Eigen::VectorXd q(scene_.totalDof());
        for (int r = 0; r < scene_.robotCount(); ++r)
          q.segment(scene_.robots()[r].offset, scene_.robots()[r].dof()) =
              fixed.paths[static_cast<std::size_t>(r)]
                  .trajectory.evaluate(T * k / (kClassificationSamples - 1))
                  .positions;
        qs.push_back(std::move(q));
      }
      type_ = collision::checkMotion(w, qs).type.type;
      statistics_.addQueries("classification", kClassificationSamples);
      clock_.lap(shared_, "classification");
    }
  }
  return *type_;
}

types::PlanResult PlanContext::newResult(types::Strategy strategy) const {
  types::PlanResult r;
  r.scene = scene_.name();
  r.problem = problem_.name;
  r.profile = trajectory::profileTypeName(options_.profile);
  for (const scene::Robot& robot : scene_.robots()) r.robot_names.push_back(robot.name);
  r.report.strategy = types::strategyName(strategy);
  if (type_) r.collision_type = *type_;
  return r;
}

void PlanContext::finish(types::PlanResult& result) {
  // The profile of the fixed paths; the reactive baseline (and a failed fixed-path build) did
  // not build them all, so its profiled paths are made here (a small linear solve per robot).
  const bool built = fixed_ && static_cast<int>(fixed_->paths.size()) == scene_.robotCount();
  FixedPathsResult profiled_only;
  if (!built) {
    for (int r = 0; r < scene_.robotCount(); ++r) {
      std::string why;
      FixedPath path(scene_.robots()[static_cast<std::size_t>(r)].name,
                     profiledTrajectory(scene_, problem_, r, options_.profile, &why));
      path.kind = why.empty() ? FixedPathKind::Profiled : FixedPathKind::RestAtKnots;
      if (problem_.arms[static_cast<std::size_t>(r)].tip_path) path.kind = FixedPathKind::TipPath;
      path.fallback_reason = std::move(why);
      profiled_only.paths.push_back(std::move(path));
    }
  }
  const FixedPathsResult& paths = built ? *fixed_ : profiled_only;
  result.report.profile_used = paths.profileUsed(options_.profile);
  result.report.profile_fallback_reason = paths.profileFallbackReason();
  std::vector<types::PhaseTime> phases = shared_.phases;
  for (const types::PhaseTime& p : result.report.phases) {
    auto it = std::find_if(phases.begin(), phases.end(), [&](const types::PhaseTime& q) { return q.phase == p.phase; });
    if (it == phases.end()) {
      phases.push_back(p);
    } else {
      it->seconds += p.seconds;
    }
  }
  result.report.phases = std::move(phases);
  statistics_.collision_models_built = collision::collisionModelsBuilt() - models_at_start_;
  result.report.statistics = statistics_;
  result.report.collision_checks = statistics_.totalQueries();
  result.report.planning_time_s = clock_.elapsed();
}

}  // namespace multiarm::planning::fixed_paths
