#pragma once
/// @file
/// The strategy comparison of `multiarm bench`: one row per plan() run, their summary per
/// problem and strategy, and both as CSV and Markdown tables.

#include <string>
#include <vector>

#include "multiarm/planning/types/plan_result.hpp"

namespace multiarm::io {

/// One plan() run. Figures of an unsolved run are NaN.
struct BenchmarkRun {
  std::string problem;   ///< label, e.g. "sand_pool/crossing"
  std::string strategy;  ///< planning::strategyName()
  int seed = 0;
  std::string status;  ///< planning::types::toString(status)
  bool solved = false;
  bool certified = false;
  double planning_time_s = 0.0;          ///< [s]
  double makespan_s = 0.0;               ///< [s]
  double tip_path_length_m = 0.0;        ///< summed over the robots [m]
  double min_clearance_m = 0.0;          ///< beyond the safety distance [m]
  double peak_acceleration_ratio = 0.0;  ///< largest peak |q̈| / limit over all joints
  double squared_jerk = 0.0;             ///< ∫jerk² summed over the robots
  double peak_jerk_ratio = 0.0;          ///< max over robots of the peak jerk / limit
  double interior_stops = 0.0;           ///< summed over the robots
  double worst_tilt_deg = 0.0;           ///< max over robots of the worst tool tilt [deg]
};

/// The run's figures from a plan result (NaN figures when it is not solved).
BenchmarkRun benchmarkRun(const std::string& problem, const std::string& strategy, int seed,
                          const planning::types::PlanResult& result);

/// One problem and strategy over its runs: rates over all runs, medians over the solved ones.
struct ComparisonRow {
  std::string problem, strategy;
  double success_rate = 0, certified_rate = 0;  ///< fractions of the runs, in [0, 1]
  double median_time_s = 0, p90_time_s = 0;     ///< planning time over all runs [s]
  double median_makespan_s = 0;                 ///< [s], NaN without a solved run (as the rest below)
  double tip_path_length_m = 0;                 ///< median [m]
  double min_clearance_m = 0;                   ///< smallest [m]
  double peak_acc_ratio = 0;                    ///< median
  double squared_jerk = 0;                      ///< median
  double peak_jerk_ratio = 0;                   ///< median
  double interior_stops = 0;                    ///< median
  double worst_tilt_deg = 0;                    ///< max over the solved runs [deg]
};

/// Summarises the runs of one problem and strategy (all runs must share both).
/// @throws multiarm::Error when @p runs is empty.
ComparisonRow summarizeRuns(const std::vector<BenchmarkRun>& runs);

/// Linear-interpolated quantile q ∈ [0, 1] of @p values; NaN when empty.
double quantile(std::vector<double> values, double q);

/// `problem,strategy,success_rate,...,squared_jerk` then a row each; unmeasured figures empty.
std::string comparisonCsv(const std::vector<ComparisonRow>& rows);

/// The Markdown table (times in ms, rates in %), headed by what the runs were: @p runs per
/// problem and strategy with seeds 1..runs, @p time_limit_s [s], spline smoothing.
std::string comparisonMarkdown(const std::vector<ComparisonRow>& rows, int runs, double time_limit_s);

/// `problem,strategy,seed,status,planning_time_s,makespan_s` then one row per run.
std::string runsCsv(const std::vector<BenchmarkRun>& runs);

}  // namespace multiarm::io
