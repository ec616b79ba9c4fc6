#include "multiarm/planning/types/limit_scaling.hpp"

#include <cmath>
#include <string>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::types {

void validateLimitScaling(const LimitScaling& scaling, const char* field) {
  const std::pair<const char*, double> factors[] = {
      {"velocity", scaling.velocity}, {"acceleration", scaling.acceleration}, {"jerk", scaling.jerk}};
  for (const auto& [name, value] : factors) {
    if (!(value > 0.0 && value <= 1.0)) {
      throw Error(std::string(field) + "." + name + ": " + formatValue(value) +
                  " (must be a fraction of the limit in (0, 1])");
    }
  }
}

}  // namespace multiarm::planning::types
