#pragma once
// What `multiarm bench` runs (a suite file and the options over it), shared by the bench
// command's files: bench_command.cpp (options, suite, problems), bench_cells.cpp (running a
// campaign's cells, whole or one shard), bench_merge.cpp (--merge).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "multiarm/io/bench_shard.hpp"
#include "multiarm/planning/types/plan_options.hpp"
#include "multiarm/scene/problem.hpp"
#include "multiarm/scene/scene.hpp"

namespace multiarm::cli {

/// What to run on one scene.
struct SuiteEntry {
  std::string scene_path;
  std::vector<std::string> problems;  ///< empty: all problems of the scene (none when random_problems > 0)
  int random_problems = 0;            ///< extra seeded random start/goal pairs
  std::uint32_t random_seed = 1;
};

struct Suite {
  std::vector<SuiteEntry> entries;
  std::vector<planning::types::Strategy> strategies{planning::types::Strategy::TimeAdjustment,
                                                    planning::types::Strategy::PathModification,
                                                    planning::types::Strategy::Reactive};
  // Not BITstar: OMPL 1.5's Benchmark polls its progress from another thread, which races.
  std::vector<std::string> planners{"RRTConnect", "PRM", "RRTstar", "KPIECE1"};
  int runs = 5;
  double time_limit_s = 5.0;
  int threads = 0;  ///< `--threads`: plan() runs of one cell group at once (each on one thread); 0: every core
};

/// One problem of the campaign, with its scene (shared by the problems of one entry).
struct BenchJob {
  std::shared_ptr<scene::Scene> scene;
  scene::Problem problem;
  std::string label() const { return scene->name() + "/" + problem.name; }       ///< e.g. sand_pool/crossing
  std::string experiment() const { return scene->name() + "_" + problem.name; }  ///< OMPL experiment and log name
};

/// Runs @p shard of the campaign (@p jobs × @p suite) and writes into @p out_dir its OMPL logs,
/// comparison.csv / .md and runs.csv; with @p write_manifest also shard.json (io/bench_shard.hpp).
/// Prints the comparison on stdout and progress on stderr.
int runBenchCells(const std::vector<BenchJob>& jobs, const Suite& suite, const io::Shard& shard,
                  const std::string& out_dir, bool write_manifest);

/// `multiarm bench --merge DIR... --out DIR`: shards' outputs into the unsharded run's files and
/// one Planner Arena database (ompl_benchmark_statistics).
int runBenchMerge(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace multiarm::cli
