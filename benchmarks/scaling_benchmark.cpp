// Scaling with the number of gantries: rows of N = 2, 3, 4, 6, 8, 10 gantries on one pair of
// rails (scene/gantry_row.hpp, the scene `multiarm generate gantry-row --count N` writes), first
// problem (`shift_east`: every gantry moves, the fast ones must wait for the slow ones ahead),
// planned by time adjustment, path modification and the default strategy (auto). Each run of a
// benchmark is one plan() call; path modification takes seed k in its k-th run, so its
// `solved` counter is the success rate over seeds 1..iterations. The second argument is the
// thread count (PlanOptions::threads).
//
//   ./build/benchmarks/scaling_benchmark --benchmark_out=build/scaling.json --benchmark_out_format=json
//   /usr/bin/python3 tools/plot_scaling.py build/scaling.json docs/scaling.png   # table + plot
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include <unistd.h>

#include <ompl/util/Console.h>

#include "multiarm/planning/plan.hpp"
#include "multiarm/scene/gantry_row.hpp"
#include "multiarm/scene/scene.hpp"

namespace mp = multiarm::planning;
namespace ms = multiarm::scene;

namespace {

// Row scenes generated once per process (default seed and bed: 3 m per gantry).
const ms::Scene& row(int n) {
  static std::map<int, std::unique_ptr<ms::Scene>> rows;
  auto& slot = rows[n];
  if (!slot) {
    ::ompl::msg::setLogLevel(::ompl::msg::LOG_NONE);
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("multiarm_scaling_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir / "robots");
    ms::GantryRowRequest request;
    request.count = n;
    request.name = "gantry_row_" + std::to_string(n);
    request.urdf_path = "robots/" + request.name + ".urdf";
    const ms::GantryRow generated = ms::generateGantryRow(request);
    std::ofstream(dir / request.urdf_path) << generated.urdf;
    const std::filesystem::path yaml = dir / (request.name + ".yaml");
    std::ofstream(yaml) << generated.scene_yaml;
    slot = std::make_unique<ms::Scene>(ms::Scene::fromFile(yaml.string()));
  }
  return *slot;
}

void runRow(benchmark::State& state, mp::types::Strategy strategy) {
  const int n = static_cast<int>(state.range(0));
  const ms::Scene& scene = row(n);
  const ms::Problem& problem = scene.problems().front();
  mp::types::PlanOptions options;
  options.strategy = strategy;
  options.threads = static_cast<int>(state.range(1));
  options.time_limit_s = 30.0;
  long solved = 0, certified = 0, runs = 0;
  double makespan = 0.0, checks = 0.0;
  std::string method;
  for (auto _ : state) {
    options.seed = static_cast<std::uint32_t>(++runs);
    const mp::types::PlanResult r = mp::plan(scene, problem, options);
    solved += r.solved();
    certified += r.solved() && r.report.certified;
    if (r.solved()) makespan += r.report.makespan_s;
    checks += static_cast<double>(r.report.collision_checks);
    method = r.solved() ? r.report.method : r.reason;
  }
  state.counters["gantries"] = n;
  state.counters["dof"] = scene.totalDof();
  state.counters["solved"] = static_cast<double>(solved) / static_cast<double>(runs);
  state.counters["certified"] = static_cast<double>(certified) / static_cast<double>(runs);
  state.counters["makespan_s"] = solved ? makespan / static_cast<double>(solved) : 0.0;
  state.counters["collision_checks"] = checks / static_cast<double>(runs);
  state.SetLabel(method.substr(0, 60));
}

void BM_Row_TimeAdjust(benchmark::State& state) { runRow(state, mp::types::Strategy::TimeAdjustment); }
void BM_Row_PathModify(benchmark::State& state) { runRow(state, mp::types::Strategy::PathModification); }
void BM_Row_Auto(benchmark::State& state) { runRow(state, mp::types::Strategy::Auto); }

void rows(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int n : {2, 3, 4, 6, 8, 10}) b->Args({n, threads});
  b->ArgNames({"gantries", "threads"});
  b->Unit(benchmark::kMillisecond);
  // Wall time decides and is reported: the CPU column is the calling thread's alone, which
  // leaves out the helpers' work on more than one thread.
  b->UseRealTime();
}

}  // namespace

BENCHMARK(BM_Row_TimeAdjust)->Apply(rows)->Iterations(5);
BENCHMARK(BM_Row_Auto)->Apply(rows)->Iterations(5);
// Path modification's success rate over seeds 1..20.
BENCHMARK(BM_Row_PathModify)->Apply(rows)->Iterations(20);

BENCHMARK_MAIN();
