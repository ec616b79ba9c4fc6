#pragma once
/// @file
/// Fractions of the joints' limits that time-optimal timing may use (MoveIt's
/// max_velocity_scaling_factor / max_acceleration_scaling_factor, plus jerk): the motion is
/// time-optimal under the scaled limits, so a fraction below 1 trades makespan for smoothness.

namespace multiarm::planning::types {

/// Each factor in (0, 1]; 1 uses the full limit.
struct LimitScaling {
  double velocity = 1.0;
  double acceleration = 1.0;
  double jerk = 1.0;
};

/// @throws multiarm::Error naming @p field (e.g. "option limit_scaling") and the first factor
/// outside (0, 1].
void validateLimitScaling(const LimitScaling& scaling, const char* field);

}  // namespace multiarm::planning::types
