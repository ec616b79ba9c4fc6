#pragma once
/// @file
/// Strategy B — path modification (thesis ch. 4, "trajectory modification methods which
/// modify the given geometric path"; needed for the San-Diego and head-on types of sec. 4.1,
/// which no timing can avoid). Starting from the synchronous execution of the same fixed
/// per-robot paths as time adjustment, only the conflict windows (conflict_window.hpp) are
/// replanned: for each, an OMPL geometric planner in the composite space (RRTConnect by
/// default, any planner_factory.hpp name) connects the last free composite state before the
/// window to the first free one after it under the space information's motion validator (the
/// certified one), and the detour, shortened by OMPL's PathSimplifier under the same
/// validator, is spliced in. A failed local repair widens its window; when every widening
/// fails, the whole motion is planned start to goal in the composite space. The composite
/// waypoints are then smoothed with shared waypoint times and certified
/// (composite_smoothing.hpp, certification.hpp).

#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::scene {
class Scene;
struct Problem;
}  // namespace multiarm::scene

namespace multiarm::planning::fixed_paths {
class PlanContext;
}  // namespace multiarm::planning::fixed_paths

namespace multiarm::planning::path_modification {

/// The strategy on @p context's fixed paths, collision model and classification (what plan()
/// calls; context.finish() completes the report).
types::PlanResult planPathModification(fixed_paths::PlanContext& context, const repair::PathModificationOptions& pm);

/// The strategy's options from a planning call's (blend tolerance, limit scaling); the rest at
/// their defaults.
repair::PathModificationOptions pathModificationOptions(const types::PlanOptions& options);

/// planPathModification(context, pathModificationOptions(context.options())).
types::PlanResult planPathModification(fixed_paths::PlanContext& context);

/// The whole strategy for plan(): fixed paths (fixedPaths with options.profile: profiled, or a
/// single-arm detour where a profiled path hits the static scene; a knot in collision with it
/// is NoSolution),
/// conflict windows, local repairs / fallback with options.planner under the certified
/// validator, smoothing with options.profile (four-knot shape) or a cubic spline, time scaling,
/// certification (certifyTrajectories with options.certification). Seeded by options.seed
/// (same seed, same trajectories, when the planner succeeds within the time limit).
/// When the fixed paths already certify, they are returned unchanged.
/// @throws multiarm::Error on bad input (problem not of this scene, unknown planner name).
types::PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem,
                                       const types::PlanOptions& options, const repair::PathModificationOptions& pm);

/// planPathModification(scene, problem, options, pathModificationOptions(options)).
types::PlanResult planPathModification(const scene::Scene& scene, const scene::Problem& problem,
                                       const types::PlanOptions& options);

}  // namespace multiarm::planning::path_modification
