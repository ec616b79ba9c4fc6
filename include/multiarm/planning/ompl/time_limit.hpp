#pragma once
/// @file
/// A wall-clock time limit as an OMPL termination condition, safe for any positive limit.

#include <ompl/base/PlannerTerminationCondition.h>

#include <algorithm>

#include "multiarm/planning/types/deadline.hpp"

namespace multiarm::planning::ompl {

/// The longest time limit handed to OMPL [s], about 31.7 years. OMPL adds the limit to
/// system_clock::now() in int64 nanoseconds, which overflows past about 7e9 s from now: a
/// limit of 1e10 s then ended planning at once with a false "failed". Any longer limit is the
/// same as no limit, so it is clamped here.
inline constexpr double kMaxOmplTimeLimit_s = 1e9;

/// ompl::base::timedPlannerTerminationCondition(seconds), with seconds clamped to
/// kMaxOmplTimeLimit_s. NaN and non-positive limits are the caller's to reject.
inline ::ompl::base::PlannerTerminationCondition timeLimitCondition(double seconds) {
  return ::ompl::base::timedPlannerTerminationCondition(std::min(seconds, kMaxOmplTimeLimit_s));
}

/// @p deadline as a termination condition: true once it passed or was cancelled (asked at each
/// of the planner's checks, so a cancel stops OMPL too).
inline ::ompl::base::PlannerTerminationCondition timeLimitCondition(const types::Deadline& deadline) {
  return ::ompl::base::PlannerTerminationCondition([deadline] { return deadline.passed(); });
}

}  // namespace multiarm::planning::ompl
