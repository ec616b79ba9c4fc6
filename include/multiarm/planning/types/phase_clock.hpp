#pragma once
/// @file
/// The wall clock of one planning call: laps accumulate per phase name into a PlanReport.

#include <chrono>
#include <string>
#include <vector>

#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::planning::types {

/// Splits the wall-clock time of a planning call into phases (PlanReport::phases).
class PhaseClock {
 public:
  using Clock = std::chrono::steady_clock;
  PhaseClock() : start_(Clock::now()), last_(start_) {}

  /// Adds the time since the previous lap (or the start) to @p phase of @p report [s].
  void lap(PlanReport& report, const std::string& phase);
  /// Splits the time since the previous lap among the phases of @p parts in their proportions
  /// (work done side by side on other clocks, e.g. passes on several threads) [s].
  void lapShared(PlanReport& report, const std::vector<PhaseTime>& parts);
  /// Restarts the lap (the time since the last lap is not counted to any phase).
  void skip() { last_ = Clock::now(); }
  /// Time since the clock was made [s].
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_, last_;
};

}  // namespace multiarm::planning::types
