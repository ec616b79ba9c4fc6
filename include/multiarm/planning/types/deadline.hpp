#pragma once
/// @file
/// The wall-clock end of a planning call's budget (PlanOptions::time_limit_s from the start of
/// the call): every phase of plan() — fixed paths, collision maps, schedules, smoothing, OMPL,
/// certification, the report — asks it and gives up (Failed) once it has passed. A cancel flag
/// (PlanOptions::cancel) makes it pass early: the same checks then stop a call that a user
/// interrupts (the Python module's KeyboardInterrupt) without a second mechanism.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <utility>

#include "multiarm/core/error.hpp"

namespace multiarm::planning::types {

/// A point on the steady clock after which the work is to stop. Default: never.
class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  /// The longest budget [s] (about 31.7 years): longer is the same as none, and the steady
  /// clock's int64 nanoseconds stay far from overflow (issue #19, defect 7).
  static constexpr double kMaxBudget_s = 1e9;

  Deadline() = default;
  /// @p seconds from now (clamped to [0, kMaxBudget_s]; NaN is treated as 0). The caller
  /// validates the limit (validatePlanOptions).
  /// @p cancel (may be null): once it holds true, the deadline has passed whatever the time.
  static Deadline after(double seconds, std::shared_ptr<const std::atomic<bool>> cancel = nullptr) {
    const double s = seconds > 0.0 ? std::min(seconds, kMaxBudget_s) : 0.0;
    Deadline d;
    d.at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
    d.budget_s_ = s;
    d.cancel_ = std::move(cancel);
    return d;
  }

  /// True when the call was cancelled (the flag given to after() is set).
  bool cancelled() const { return cancel_ && cancel_->load(std::memory_order_relaxed); }
  /// True when the call was cancelled, or the deadline is set and has passed.
  bool passed() const { return cancelled() || (at_ != Clock::time_point::max() && Clock::now() >= at_); }
  /// Seconds left (0 once passed or cancelled; kMaxBudget_s when never).
  double remaining_s() const {
    if (cancelled()) return 0.0;
    if (at_ == Clock::time_point::max()) return kMaxBudget_s;
    return std::max(0.0, std::chrono::duration<double>(at_ - Clock::now()).count());
  }
  /// The time point (Clock::time_point::max() when never).
  Clock::time_point time() const { return at_; }
  /// The budget it was made with [s] (0 when never), for messages.
  double budget_s() const { return budget_s_; }
  bool never() const { return at_ == Clock::time_point::max(); }

 private:
  Clock::time_point at_ = Clock::time_point::max();
  double budget_s_ = 0.0;
  std::shared_ptr<const std::atomic<bool>> cancel_;
};

/// The reason of a plan that ran out of time: "time limit of 0.1 s reached during @p phase"
/// ("cancelled during @p phase" when it was cancelled).
inline std::string timeLimitReason(const Deadline& deadline, const std::string& phase) {
  if (deadline.cancelled()) return "cancelled during " + phase;
  return "time limit of " + formatValue(deadline.budget_s()) + " s reached during " + phase;
}

}  // namespace multiarm::planning::types
