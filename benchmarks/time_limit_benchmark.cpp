// How far plan() runs past --time-limit (issue #19, defect 6) on the sand pool with 3,000
// far-away obstacles (tests/support/far_obstacles.hpp), problem crossing, for every strategy
// (RRTConnect) and every planner the README lists (path modification), at limits 0.05, 0.1 and
// 0.5 s. Each iteration is one plan() with the next seed. Counters:
//   overrun_median_ms / overrun_max_ms: PlanReport::planning_time_s - limit (negative: within);
//   wall_overrun_max_ms: the same from the caller's clock (the whole plan() call);
//   within_goal: fraction of runs with planning time <= 1.1 limit + 0.15 s (the goal);
//   solved, timed_out: fractions of runs solved / failed naming the time limit.
#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "multiarm/planning/plan.hpp"
#include "multiarm/scene/scene.hpp"
#include "support/far_obstacles.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

const ms::Scene& farScene() {
  static const ms::Scene scene = [] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    return multiarm::test::sandPoolWithFarObstacles(3000);
  }();
  return scene;
}

void BM_TimeLimitOverrun(benchmark::State& state, mp::types::Strategy strategy, const std::string& planner) {
  const ms::Scene& scene = farScene();
  mp::types::PlanOptions options;
  options.strategy = strategy;
  options.planner = planner;
  options.time_limit_s = static_cast<double>(state.range(0)) / 1000.0;
  std::uint32_t seed = 1;
  std::vector<double> overrun_ms, wall_overrun_ms;
  int solved = 0, timed_out = 0, within = 0;
  for (auto _ : state) {
    options.seed = seed++;
    const auto t0 = std::chrono::steady_clock::now();
    const mp::types::PlanResult r = mp::plan(scene, "crossing", options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(r.status);
    overrun_ms.push_back(1e3 * (r.report.planning_time_s - options.time_limit_s));
    wall_overrun_ms.push_back(1e3 * (wall - options.time_limit_s));
    solved += r.solved();
    timed_out += r.reason.find("time limit of") != std::string::npos;
    within += r.report.planning_time_s <= 1.1 * options.time_limit_s + 0.15;
  }
  const double n = static_cast<double>(overrun_ms.size());
  std::vector<double> sorted = overrun_ms;
  std::sort(sorted.begin(), sorted.end());
  state.counters["overrun_median_ms"] = sorted[sorted.size() / 2];
  state.counters["overrun_max_ms"] = sorted.back();
  state.counters["wall_overrun_max_ms"] = *std::max_element(wall_overrun_ms.begin(), wall_overrun_ms.end());
  state.counters["within_goal"] = within / n;
  state.counters["solved"] = solved / n;
  state.counters["timed_out"] = timed_out / n;
}

void limits(benchmark::internal::Benchmark* b) {
  for (const int ms : {50, 100, 500}) b->Arg(ms);
  b->Unit(benchmark::kMillisecond)->Iterations(5);
}

BENCHMARK_CAPTURE(BM_TimeLimitOverrun, time_adjustment, mp::types::Strategy::TimeAdjustment, "RRTConnect")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, reactive, mp::types::Strategy::Reactive, "RRTConnect")->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, auto_RRTConnect, mp::types::Strategy::Auto, "RRTConnect")->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_RRTConnect, mp::types::Strategy::PathModification,
                  "RRTConnect")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_PRM, mp::types::Strategy::PathModification, "PRM")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_LazyPRM, mp::types::Strategy::PathModification, "LazyPRM")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_RRTstar, mp::types::Strategy::PathModification, "RRTstar")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_BITstar, mp::types::Strategy::PathModification, "BITstar")
    ->Apply(limits);
BENCHMARK_CAPTURE(BM_TimeLimitOverrun, path_modification_KPIECE1, mp::types::Strategy::PathModification, "KPIECE1")
    ->Apply(limits);

}  // namespace

BENCHMARK_MAIN();
