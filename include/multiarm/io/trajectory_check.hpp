#pragma once
/// @file
/// The verdict of `multiarm check SCENE --trajectory FILE` as JSON (docs/check.md): joint limits,
/// continuity, the problem's start and goal, certified collisions, tool orientation, and a
/// survey's stations when the plan has a `survey` section. The CLI prints it; the Python
/// module's check() returns it as a dict.

#include <nlohmann/json.hpp>
#include <string>

#include "multiarm/scene/scene.hpp"

namespace multiarm::io {

/// `{"scene", "trajectory", "problem", "certified_from", "ok", "duration_s", "checks": {...},
///   "not_checked": [...]}` for the plan document @p root (a trajectory JSON, plan_json.hpp),
/// named @p file in the verdict and in messages. When @p root carries the exact trajectory
/// (robots[i].piecewise_polynomial) the checks are proved on the polynomials (verify_exact.hpp)
/// and the samples must match them; with samples only, at every sample and between them.
/// @throws multiarm::Error on bad input (readPlanJson(), readSurveySection()).
nlohmann::ordered_json trajectoryCheckJson(const scene::Scene& scene, const nlohmann::json& root,
                                           const std::string& file);

}  // namespace multiarm::io
