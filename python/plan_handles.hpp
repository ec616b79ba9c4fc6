#pragma once
// Helpers shared by the plan and survey bindings.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.hpp"

namespace multiarm::python {

/// @p seed as the library's 32-bit seed. @throws multiarm::Error outside [0, 2^32 - 1].
std::uint32_t checkedSeed(long long seed);

/// The trajectory JSON of @p object when it is a SurveyResult (io::surveyPlanToJson), else none.
std::optional<nlohmann::json> surveyDocument(const py::object& object, const scene::Scene& scene, double dt);

}  // namespace multiarm::python
