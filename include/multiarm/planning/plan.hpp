#pragma once
/// @file
/// The planning facade: `plan(scene, problem, options)` dispatches on options.strategy to one
/// strategy and returns its PlanResult. Every strategy certifies its trajectories
/// (certification.hpp) before it reports them solved.

#include <string>

#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::planning {

/// Plans @p problem of @p scene with the strategy of @p options.
///
/// Strategy::Auto runs time adjustment and, when it does not solve the problem (NoSolution,
/// e.g. a head-on or San-Diego collision, which timing alone cannot avoid, or Failed), path
/// modification; the report then counts both attempts' time and collision checks.
/// A strategy that is not available returns status Failed with the reason.
/// @throws multiarm::Error on bad input (problem not of this scene, bad options).
types::PlanResult plan(const scene::Scene& scene, const scene::Problem& problem,
                       const types::PlanOptions& options = {});

/// Same, with the problem named. @throws multiarm::Error naming the scene file and the unknown name.
types::PlanResult plan(const scene::Scene& scene, const std::string& problem_name,
                       const types::PlanOptions& options = {});

}  // namespace multiarm::planning
