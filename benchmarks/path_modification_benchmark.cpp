// Path modification (strategy B), whole strategy: fixed paths, conflict windows, certified
// RRTConnect repairs + PathSimplifier, then either blended corners timed time-optimal and
// jerk-limited (the default, issue #15) or rest at the planner's corners (blend tolerance 0,
// smoothing with shared waypoint times), continuous-time certification. The two timings run
// back to back, so their ratio is a same-run figure. Counters: solved fraction, certified fraction, fraction of
// results that collide on an independent 1 ms re-check (must be 0), phase times, and the
// median of the per-run wall times (median_ms: Google Benchmark's own "_median" row is the
// median of the repetitions' means, not of single runs), mean interior stops and integrated
// squared jerk per plan.
#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include "multiarm/collision/collision_world.hpp"
#include "multiarm/planning/path_modification/path_modification.hpp"
#include "multiarm/planning/repair/path_repair.hpp"
#include "multiarm/scene/scene.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

const ms::Scene& sandPool() {
  static const ms::Scene scene = [] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    return ms::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/sand_pool.yaml");
  }();
  return scene;
}

/// Independent re-check at 1 ms: any collision or safety violation.
bool collidesDense(const ms::Scene& scene, const mp::types::PlanResult& r) {
  multiarm::collision::CollisionWorld world(scene);
  double end = 0.0;
  for (const auto& t : r.trajectories) end = std::max(end, t.endTime());
  for (double t = 0.0; t <= end + 1e-12; t += 1e-3) {
    if (!world.collide(r.positionsAt(t)).valid()) return true;
  }
  return false;
}

void BM_PathModification(benchmark::State& state, const std::string& problem_name, double blend_tolerance) {
  const ms::Scene& scene = sandPool();
  const ms::Problem& problem = scene.problem(problem_name);
  mp::types::PlanOptions options;
  options.strategy = mp::types::Strategy::PathModification;
  options.time_limit_s = 5.0;
  options.blend_tolerance = blend_tolerance;
  std::uint32_t seed = 1;
  int runs = 0, solved = 0, certified = 0, colliding = 0;
  std::map<std::string, double> phases;
  std::vector<mp::types::PlanResult> results;
  std::vector<double> wall_ms;
  for (auto _ : state) {
    options.seed = seed++;
    const auto t0 = std::chrono::steady_clock::now();
    mp::types::PlanResult r = mp::path_modification::planPathModification(scene, problem, options);
    wall_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++runs;
    solved += r.solved() ? 1 : 0;
    certified += r.report.certified ? 1 : 0;
    for (const auto& p : r.report.phases) phases[p.phase] += p.seconds;
    results.push_back(std::move(r));
  }
  // The dense re-check is outside the timed loop.
  double stops = 0.0, squared_jerk = 0.0;
  for (const auto& r : results) {
    colliding += (r.solved() && collidesDense(scene, r)) ? 1 : 0;
    for (int n : r.report.interior_stops) stops += n;
    for (double x : r.report.integrated_squared_jerk) squared_jerk += x;
  }
  state.counters["interior_stops"] = stops / runs;
  state.counters["squared_jerk"] = squared_jerk / runs;
  state.counters["solved"] = static_cast<double>(solved) / runs;
  state.counters["certified"] = static_cast<double>(certified) / runs;
  state.counters["colliding"] = static_cast<double>(colliding) / runs;
  for (const auto& [name, seconds] : phases) state.counters[name + "_ms"] = 1e3 * seconds / runs;
  // Median of the single runs' wall times (the middle one, or the mean of the middle two).
  std::sort(wall_ms.begin(), wall_ms.end());
  const std::size_t n = wall_ms.size();
  state.counters["median_ms"] = n % 2 == 1 ? wall_ms[n / 2] : 0.5 * (wall_ms[n / 2 - 1] + wall_ms[n / 2]);
}

}  // namespace

BENCHMARK_CAPTURE(BM_PathModification, crossing_blended, std::string("crossing"), mp::types::kDefaultBlendTolerance)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_PathModification, crossing_rest_at_corners, std::string("crossing"), 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_PathModification, head_on_blended, std::string("head_on"), mp::types::kDefaultBlendTolerance)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_PathModification, head_on_rest_at_corners, std::string("head_on"), 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_PathModification, san_diego_blended, std::string("san_diego"), mp::types::kDefaultBlendTolerance)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_PathModification, san_diego_rest_at_corners, std::string("san_diego"), 0.0)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
