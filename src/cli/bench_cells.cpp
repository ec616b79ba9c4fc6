// Running the cells of a `multiarm bench` campaign (io/bench_shard.hpp): all of them, or the
// 1/n of one shard (--shard i/n), with the seeds of the unsharded run, so that merging the shards
// (bench_merge.cpp) gives the unsharded run's comparison.
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include "bench_progress.hpp"
#include "bench_suite.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/parallel.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/comparison_table.hpp"
#include "multiarm/io/ompl_log.hpp"
#include "multiarm/planning/fixed_paths/fixed_paths.hpp"
#include "multiarm/planning/fixed_paths/profiled_paths.hpp"
#include "multiarm/planning/ompl/composite_space.hpp"
#include "multiarm/planning/ompl/planner_factory.hpp"
#include "multiarm/planning/ompl/space_information.hpp"
#include "multiarm/planning/ompl_planners/path_modification_planner.hpp"
#include "multiarm/planning/ompl_planners/time_adjust_planner.hpp"
#include "multiarm/planning/plan.hpp"
#include "multiarm/planning/repair/conflict_window.hpp"

namespace multiarm::cli {
namespace {

namespace fs = std::filesystem;

/// A planner of the OMPL logs: a strategy as an OMPL planner, or a stock planner by name.
struct OmplEntry {
  std::optional<planning::types::Strategy> strategy;
  std::string stock;
  std::string label;
};

// The logs' planners in order: the strategies that have an OMPL planner, then the stock ones.
std::vector<OmplEntry> omplEntries(const Suite& suite) {
  std::vector<OmplEntry> entries;
  for (auto s : suite.strategies) {
    if (s == planning::types::Strategy::TimeAdjustment) entries.push_back({s, "", "TimeAdjustment"});
    if (s == planning::types::Strategy::PathModification) entries.push_back({s, "", "PathModification"});
  }
  for (const auto& name : suite.planners) entries.push_back({std::nullopt, name, name});
  return entries;
}

::ompl::base::PlannerPtr makeOmplPlanner(const ::ompl::base::SpaceInformationPtr& si, const BenchJob& job,
                                         const Suite& suite, const OmplEntry& entry) {
  const scene::Scene& scene = *job.scene;
  if (!entry.strategy) return planning::ompl::makePlanner(si, entry.stock);
  planning::types::PlanOptions options;
  options.profile = trajectory::ProfileType::CubicSpline;
  if (*entry.strategy == planning::types::Strategy::TimeAdjustment)
    return std::make_shared<planning::ompl_planners::TimeAdjustPlanner>(si, scene, options);
  // The fixed paths every strategy starts from (single-arm detours where a profiled path hits
  // the static scene); the profiled paths when those cannot be made (the planner's own repairs
  // then face the obstacles too).
  options.time_limit_s = suite.time_limit_s;
  const planning::fixed_paths::FixedPathsResult fixed = planning::fixed_paths::fixedPaths(
      scene, job.problem, planning::fixed_paths::fixedPathsRequest(options, scene.robotCount()));
  const auto paths = fixed.ok() ? fixed.trajectories()
                                : planning::fixed_paths::profiledTrajectories(scene, job.problem,
                                                                              trajectory::ProfileType::CubicSpline);
  planning::repair::PathModificationOptions pm;
  pm.hold_joints = planning::repair::revoluteJointIndices(scene);  // as planPathModification holds the wrists
  return std::make_shared<planning::ompl_planners::PathModificationPlanner>(
      si, planning::repair::sampleSynchronous(scene, paths, pm.path_samples), pm);
}

// The OMPL log of one problem's OMPL cells: one ompl::tools::Benchmark per planner that has
// cells here (run r of planner p seeded io::omplRunSeed(p, r)), their logs merged into one.
std::string runOmplCells(const BenchJob& job, const Suite& suite, const std::vector<io::BenchCell>& cells,
                         BenchProgress& progress) {
  auto si = planning::ompl::makeSpaceInformation(*job.scene);
  const auto& space = planning::ompl::compositeSpace(*si);
  ::ompl::geometric::SimpleSetup ss(si);
  ::ompl::base::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
  space.fromVector(job.problem.start, start.get());
  space.fromVector(job.problem.goal, goal.get());
  ss.setStartAndGoalStates(start, goal);

  const std::vector<OmplEntry> entries = omplEntries(suite);
  std::map<std::size_t, std::vector<int>> runs_of;  // planner index -> its runs here, in order
  for (const io::BenchCell& c : cells) runs_of[c.item].push_back(c.run);
  std::vector<io::OmplLog> logs;
  for (const auto& [planner, runs] : runs_of) {
    progress.begin(job.label() + ": OMPL " + entries[planner].label + " x" + std::to_string(runs.size()));
    ::ompl::tools::Benchmark bench(ss, job.experiment());
    bench.addPlanner(makeOmplPlanner(si, job, suite, entries[planner]));
    std::size_t next = 0;
    const std::size_t p = planner;
    bench.setPreRunEvent([&, p](const ::ompl::base::PlannerPtr&) {
      ::ompl::RNG::setSeed(io::omplRunSeed(p, runs[next++], suite.runs));
    });
    bench.setPostRunEvent(
        [&progress](const ::ompl::base::PlannerPtr&, ::ompl::tools::Benchmark::RunProperties&) { progress.tick(); });
    ::ompl::tools::Benchmark::Request request;
    request.maxTime = suite.time_limit_s;
    request.maxMem = 4096.0;
    request.runCount = static_cast<unsigned>(runs.size());
    request.displayProgress = false;
    request.saveConsoleOutput = false;  // OMPL's console capture garbles the log (TOOLCHAIN.md)
    request.simplify = true;
    bench.benchmark(request);
    std::ostringstream text;
    bench.saveResultsToStream(text);
    logs.push_back(io::parseOmplLog(text.str(), job.experiment() + ".log"));
  }
  return io::formatOmplLog(io::mergeOmplLogs(logs, suite.runs));
}

io::BenchmarkRun planCell(const BenchJob& job, const Suite& suite, const io::BenchCell& cell) {
  const planning::types::Strategy strategy = suite.strategies[cell.item];
  planning::types::PlanOptions options;
  options.strategy = strategy;
  options.profile = trajectory::ProfileType::CubicSpline;
  options.time_limit_s = suite.time_limit_s;
  options.seed = static_cast<std::uint32_t>(cell.run);
  options.threads = 1;
  return io::benchmarkRun(job.label(), planning::types::strategyName(strategy), cell.run,
                          planning::plan(*job.scene, job.problem, options));
}

}  // namespace

int runBenchCells(const std::vector<BenchJob>& jobs, const Suite& suite, const io::Shard& shard,
                  const std::string& out_dir, bool write_manifest) {
  io::ShardManifest manifest;
  manifest.shard = shard;
  manifest.time_limit_s = suite.time_limit_s;
  manifest.shape.runs = suite.runs;
  for (const auto& job : jobs) {
    manifest.shape.problems.push_back(job.label());
    manifest.experiments.push_back(job.experiment());
  }
  for (const auto& e : omplEntries(suite)) manifest.shape.ompl_planners.push_back(e.label);
  for (auto s : suite.strategies) manifest.shape.strategies.push_back(planning::types::strategyName(s));
  const std::vector<io::BenchCell> cells = io::shardCells(manifest.shape, shard);

  BenchProgress progress(cells.size(), std::cerr, BenchProgress::stderrIsTerminal());
  std::vector<io::ComparisonRow> rows;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const BenchJob& job = jobs[j];
    std::vector<io::BenchCell> ompl_cells;
    std::map<std::size_t, std::vector<io::BenchCell>> plan_cells;  // strategy index -> its cells
    for (const io::BenchCell& c : cells) {
      if (c.problem != j) continue;
      if (c.kind == io::BenchCell::Kind::OmplRun) ompl_cells.push_back(c);
      if (c.kind == io::BenchCell::Kind::PlanRun) plan_cells[c.item].push_back(c);
    }
    if (!ompl_cells.empty()) {
      io::writeFileAtomically((fs::path(out_dir) / (job.experiment() + ".log")).string(),
                              runOmplCells(job, suite, ompl_cells, progress));
    }
    for (const auto& [strategy, group] : plan_cells) {
      progress.begin(job.label() + ": " + planning::types::strategyName(suite.strategies[strategy]) + " x" +
                     std::to_string(group.size()));
      // The runs are independent plan() calls (each its own collision model): they run side by
      // side, one thread each, every run in its own slot. Every strategy: OMPL's random numbers are
      // drawn only inside each call's OmplSeedScope (planner_factory.hpp), which re-seeds them from
      // the run's seed and holds them for the call's OMPL work, so a run's outcome does not depend
      // on the runs beside it.
      std::vector<io::BenchmarkRun> runs(group.size());
      std::mutex progress_mutex;
      parallelFor(static_cast<int>(group.size()), resolveThreads(suite.threads), [&](int index, int) {
        runs[static_cast<std::size_t>(index)] = planCell(job, suite, group[static_cast<std::size_t>(index)]);
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress.tick();
      });
      manifest.runs.insert(manifest.runs.end(), runs.begin(), runs.end());
      rows.push_back(io::summarizeRuns(runs));
    }
  }
  progress.finish();
  const std::string markdown = io::comparisonMarkdown(rows, suite.runs, suite.time_limit_s);
  io::writeFileAtomically((fs::path(out_dir) / "comparison.csv").string(), io::comparisonCsv(rows));
  io::writeFileAtomically((fs::path(out_dir) / "comparison.md").string(), markdown);
  io::writeFileAtomically((fs::path(out_dir) / "runs.csv").string(), io::runsCsv(manifest.runs));
  if (write_manifest) {
    io::writeFileAtomically((fs::path(out_dir) / "shard.json").string(),
                            io::shardManifestToJson(manifest).dump(1) + "\n");
  }
  std::cout << markdown;
  return 0;
}

}  // namespace multiarm::cli
