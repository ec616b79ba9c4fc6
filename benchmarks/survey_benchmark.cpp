// GPR surveys (issue #16): planSurvey() on the shipped sand pool, stations to certified
// composite trajectory and trace table. Targets on this 2-core machine: the common-offset grid
// (12 lines x 61 stations) planned and certified in <= 1 s, the CMP gather in <= 0.3 s.
// Counters: solved (1 when every run was solved and certified), stations, survey time [s], and
// the worst station error [m] of the last run (0 up to rounding on a gantry).
#include <benchmark/benchmark.h>

#include <ompl/util/Console.h>

#include <string>

#include "multiarm/planning/survey/survey_plan.hpp"
#include "multiarm/scene/scene.hpp"

namespace {

const multiarm::scene::Scene& sandPool() {
  static const multiarm::scene::Scene scene = [] {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    return multiarm::scene::Scene::fromFile(std::string(MULTIARM_SOURCE_DIR) + "/environments/sand_pool.yaml");
  }();
  return scene;
}

void planShippedSurvey(benchmark::State& state, const std::string& name) {
  const auto& scene = sandPool();
  bool all_solved = true;
  multiarm::planning::survey::SurveyResult last;
  for (auto _ : state) {
    last = multiarm::planning::survey::planSurvey(scene, name);
    all_solved = all_solved && last.solved() && last.plan.report.certified;
    benchmark::DoNotOptimize(last.plan.trajectories.data());
  }
  state.counters["solved"] = all_solved ? 1.0 : 0.0;
  state.counters["stations"] = last.figures.stations;
  state.counters["survey_time_s"] = last.figures.survey_time_s;
  state.counters["station_error_m"] = last.figures.accuracy.station_error_m;
}

void BM_SurveyGridCommonOffset(benchmark::State& state) { planShippedSurvey(state, "grid_common_offset"); }
void BM_SurveyCmpCenter(benchmark::State& state) { planShippedSurvey(state, "cmp_center"); }

BENCHMARK(BM_SurveyGridCommonOffset)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurveyCmpCenter)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
