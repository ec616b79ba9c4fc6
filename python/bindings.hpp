#pragma once
// Shared pieces of the Python module `multiarm` (pybind11): the scene handle every result keeps
// alive, JSON to Python conversion, and the interruptible call that releases the GIL.
#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "multiarm/planning/types/plan_result.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::python {

namespace py = pybind11;

/// A loaded scene, shared by the Python objects made from it (robots, problems, plans).
struct SceneHandle {
  std::shared_ptr<const scene::Scene> scene;
};

/// A plan with the scene it was made for (sample() names the joints from it).
struct PlanHandle {
  planning::types::PlanResult result;
  std::shared_ptr<const scene::Scene> scene;
};

/// A JSON value as Python objects (dict, list, str, int, float, bool, None); numbers keep
/// their double value (inf/NaN included), so the dict equals the written JSON's numbers.
py::object toPython(const nlohmann::json& j);
py::object toPython(const nlohmann::ordered_json& j);

/// Runs @p work (which must not touch Python) on a worker thread with the GIL released,
/// polling the interpreter's signal handlers every few milliseconds on the calling thread.
/// When a handler raises (Ctrl-C: KeyboardInterrupt), @p cancel is set, so a planning call
/// whose PlanOptions::cancel is @p cancel stops at its next deadline check; once the worker
/// has returned, the Python exception is re-raised. Exceptions of @p work propagate (translated
/// by the module's translators).
void runInterruptible(const std::function<void()>& work, const std::shared_ptr<std::atomic<bool>>& cancel);

void bindScene(py::module_& m);
void bindPlan(py::module_& m);
void bindSurvey(py::module_& m);
void bindKinematics(py::module_& m);

}  // namespace multiarm::python
