// multiarm bench --merge DIR... --out DIR: the outputs of shards 1..n of one campaign
// (`multiarm bench ... --shard i/n --out DIR_i`) into the unsharded run's comparison.csv /
// comparison.md / runs.csv (the same up to wall times), one OMPL log per experiment with every
// shard's runs, and those logs in one Planner Arena database (ompl_benchmark_statistics).
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "bench_suite.hpp"
#include "multiarm/core/error.hpp"
#include "multiarm/core/read_file.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/io/bench_shard.hpp"
#include "multiarm/io/comparison_table.hpp"
#include "multiarm/io/json_guard.hpp"
#include "multiarm/io/ompl_log.hpp"

extern char** environ;

namespace multiarm::cli {
namespace {

namespace fs = std::filesystem;

/// Debian's script (ompl-demos) that turns benchmark logs into a Planner Arena database.
constexpr const char* kStatistics = "ompl_benchmark_statistics";
/// Largest shard log read (a log of thousands of runs is a few MiB).
constexpr std::size_t kMaxLogBytes = std::size_t{1} << 30;

// Runs ompl_benchmark_statistics LOGS... -d DB (found on PATH); its chatter goes to stderr so
// that stdout keeps the comparison alone.
void buildDatabase(const std::vector<std::string>& logs, const std::string& db) {
  std::error_code ec;
  fs::remove(db, ec);  // the script appends to an existing database
  std::vector<std::string> args{kStatistics};
  args.insert(args.end(), logs.begin(), logs.end());
  args.insert(args.end(), {"-d", db});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, kStatistics, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw Error("--merge: cannot run " + std::string(kStatistics) + " (Debian package ompl-demos; tools/setup.sh)");
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("--merge: " + std::string(kStatistics) + " failed on the merged logs (" + db + ")");
}

// The campaign's planner order (OMPL names a planner "geometric_<name>"), so that the merged log
// lists its planners as the unsharded run's does whichever shard ran which first.
void orderPlanners(io::OmplLog& log, const std::vector<std::string>& labels) {
  const auto rank = [&](const io::OmplLogPlanner& p) {
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const std::string& l = labels[k];
      if (p.name == l || (p.name.size() > l.size() && p.name.compare(p.name.size() - l.size(), l.size(), l) == 0 &&
                          p.name[p.name.size() - l.size() - 1] == '_'))
        return k;
    }
    return labels.size();
  };
  std::stable_sort(log.planners.begin(), log.planners.end(),
                   [&](const io::OmplLogPlanner& a, const io::OmplLogPlanner& b) { return rank(a) < rank(b); });
}

}  // namespace

int runBenchMerge(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::vector<io::ShardManifest> shards;
  std::vector<std::string> files;
  for (const auto& dir : dirs) {
    const std::string file = (fs::path(dir) / "shard.json").string();
    if (!fs::is_regular_file(file))
      throw Error("--merge: " + dir + " holds no shard.json (is it the --out of `multiarm bench --shard i/n`?)");
    shards.push_back(io::shardManifestFromJson(io::readAndParseJson(file), file));
    files.push_back(file);
  }
  const io::MergedCampaign merged = io::mergeShards(shards, files);
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error("--out: cannot create directory '" + out_dir + "': " + ec.message());

  // One log per experiment from the shards that ran some of its OMPL cells.
  std::vector<std::string> logs;
  for (const std::string& experiment : merged.experiments) {
    std::vector<io::OmplLog> parts;
    for (const auto& dir : dirs) {
      const std::string file = (fs::path(dir) / (experiment + ".log")).string();
      if (fs::is_regular_file(file))
        parts.push_back(io::parseOmplLog(readFileCapped(file, kMaxLogBytes, "OMPL benchmark log"), file));
    }
    if (parts.empty()) continue;  // a campaign without OMPL planners
    const std::string log = (fs::path(out_dir) / (experiment + ".log")).string();
    io::OmplLog joined = io::mergeOmplLogs(parts, merged.runs_per_cell);
    orderPlanners(joined, shards.front().shape.ompl_planners);
    io::writeFileAtomically(log, io::formatOmplLog(joined));
    logs.push_back(log);
  }
  const std::string markdown = io::comparisonMarkdown(merged.rows, merged.runs_per_cell, merged.time_limit_s);
  io::writeFileAtomically((fs::path(out_dir) / "comparison.csv").string(), io::comparisonCsv(merged.rows));
  io::writeFileAtomically((fs::path(out_dir) / "comparison.md").string(), markdown);
  io::writeFileAtomically((fs::path(out_dir) / "runs.csv").string(), io::runsCsv(merged.runs));
  if (!logs.empty()) buildDatabase(logs, (fs::path(out_dir) / "results.db").string());
  std::cerr << "bench: merged " << dirs.size() << " shard(s), " << merged.runs.size() << " plan() runs, " << logs.size()
            << " OMPL log(s) into " << out_dir << "\n";
  std::cout << markdown;
  return 0;
}

}  // namespace multiarm::cli
