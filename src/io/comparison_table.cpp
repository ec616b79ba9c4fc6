#include "multiarm/io/comparison_table.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "multiarm/core/error.hpp"

namespace multiarm::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double maxOf(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

double sumOf(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

// CSV: empty cell for a figure that could not be measured (e.g. no successful run).
std::string cell(double x, int digits = 6) {
  if (!std::isfinite(x)) return "";
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

// Markdown: fixed digits, "–" for a figure that could not be measured.
std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

}  // namespace

BenchmarkRun benchmarkRun(const std::string& problem, const std::string& strategy, int seed,
                          const planning::types::PlanResult& result) {
  BenchmarkRun run;
  run.problem = problem;
  run.strategy = strategy;
  run.seed = seed;
  run.status = planning::types::toString(result.status);
  run.solved = result.solved();
  const planning::types::PlanReport& r = result.report;
  run.certified = run.solved && r.certified;
  run.planning_time_s = r.planning_time_s;
  run.makespan_s = run.solved ? r.makespan_s : kNaN;
  run.tip_path_length_m = run.solved ? sumOf(r.tip_path_length_m) : kNaN;
  run.min_clearance_m = run.solved ? r.min_clearance_m : kNaN;
  run.peak_acceleration_ratio = run.solved ? maxOf(r.peak_acceleration_fraction) : kNaN;
  run.squared_jerk = run.solved ? sumOf(r.integrated_squared_jerk) : kNaN;
  run.peak_jerk_ratio = run.solved ? maxOf(r.peak_jerk_fraction) : kNaN;
  double stops = 0.0;
  for (const int n : r.interior_stops) stops += n;
  run.interior_stops = run.solved ? stops : kNaN;
  run.worst_tilt_deg = run.solved ? maxOf(r.worst_tilt_deg) : kNaN;
  return run;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ComparisonRow summarizeRuns(const std::vector<BenchmarkRun>& runs) {
  if (runs.empty()) throw Error("summarizeRuns: no runs");
  ComparisonRow row;
  row.problem = runs.front().problem;
  row.strategy = runs.front().strategy;
  std::vector<double> times, makespans, tips, clearances, accs, jerks, peak_jerks, stops, tilts;
  int solved = 0, certified = 0;
  for (const BenchmarkRun& run : runs) {
    times.push_back(run.planning_time_s);
    if (!run.solved) continue;
    ++solved;
    certified += run.certified ? 1 : 0;
    makespans.push_back(run.makespan_s);
    tips.push_back(run.tip_path_length_m);
    clearances.push_back(run.min_clearance_m);
    accs.push_back(run.peak_acceleration_ratio);
    jerks.push_back(run.squared_jerk);
    peak_jerks.push_back(run.peak_jerk_ratio);
    stops.push_back(run.interior_stops);
    tilts.push_back(run.worst_tilt_deg);
  }
  const auto n = static_cast<double>(runs.size());
  row.success_rate = solved / n;
  row.certified_rate = certified / n;
  row.median_time_s = quantile(times, 0.5);
  row.p90_time_s = quantile(times, 0.9);
  row.median_makespan_s = quantile(makespans, 0.5);
  row.tip_path_length_m = quantile(tips, 0.5);
  row.min_clearance_m = clearances.empty() ? kNaN : *std::min_element(clearances.begin(), clearances.end());
  row.peak_acc_ratio = quantile(accs, 0.5);
  row.squared_jerk = quantile(jerks, 0.5);
  row.peak_jerk_ratio = quantile(peak_jerks, 0.5);
  row.interior_stops = quantile(stops, 0.5);
  row.worst_tilt_deg = tilts.empty() ? kNaN : *std::max_element(tilts.begin(), tilts.end());
  return row;
}

std::string comparisonCsv(const std::vector<ComparisonRow>& rows) {
  std::ostringstream out;
  out << "problem,strategy,success_rate,certified_rate,median_time_s,p90_time_s,median_makespan_s,"
         "tip_path_length_m,min_clearance_m,peak_acc_ratio,squared_jerk,peak_jerk_ratio,interior_stops,worst_tilt_deg\n";
  for (const auto& r : rows) {
    out << r.problem << "," << r.strategy << "," << cell(r.success_rate) << "," << cell(r.certified_rate) << ","
        << cell(r.median_time_s) << "," << cell(r.p90_time_s) << "," << cell(r.median_makespan_s) << ","
        << cell(r.tip_path_length_m) << "," << cell(r.min_clearance_m) << "," << cell(r.peak_acc_ratio) << ","
        << cell(r.squared_jerk) << "," << cell(r.peak_jerk_ratio) << "," << cell(r.interior_stops) << ","
        << cell(r.worst_tilt_deg) << "\n";
  }
  return out.str();
}

std::string comparisonMarkdown(const std::vector<ComparisonRow>& rows, int runs, double time_limit_s) {
  std::ostringstream out;
  out << "# multiarm strategy comparison\n\n"
      << runs << " run(s) per problem and strategy (seeds 1.." << runs << "), time limit " << time_limit_s
      << " s, spline smoothing. Success = solved and certified collision-free in "
      << "continuous time; times are wall-clock planning times including smoothing and certification.\n\n"
      << "| problem | strategy | success | certified | median time [ms] | p90 time [ms] | median makespan [s] | "
         "tip path [m] | min clearance [m] | peak acc / limit | squared jerk | peak jerk / limit | interior stops | "
         "worst tilt [deg] |\n"
      << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& r : rows) {
    out << "| " << r.problem << " | " << r.strategy << " | " << fixed(100 * r.success_rate, 0) << "% | "
        << fixed(100 * r.certified_rate, 0) << "% | " << fixed(1e3 * r.median_time_s, 2) << " | "
        << fixed(1e3 * r.p90_time_s, 2) << " | " << fixed(r.median_makespan_s, 2) << " | "
        << fixed(r.tip_path_length_m, 2) << " | " << fixed(r.min_clearance_m, 3) << " | " << fixed(r.peak_acc_ratio, 2)
        << " | " << fixed(r.squared_jerk, 3) << " | " << fixed(r.peak_jerk_ratio, 2) << " | "
        << fixed(r.interior_stops, 1) << " | " << fixed(r.worst_tilt_deg, 2) << " |\n";
  }
  return out.str();
}

std::string runsCsv(const std::vector<BenchmarkRun>& runs) {
  std::ostringstream out;
  out << "problem,strategy,seed,status,planning_time_s,makespan_s\n";
  for (const auto& r : runs) {
    out << r.problem << "," << r.strategy << "," << r.seed << "," << r.status << "," << cell(r.planning_time_s) << ","
        << cell(r.makespan_s) << "\n";
  }
  return out.str();
}

}  // namespace multiarm::io
