#pragma once
/// @file
/// Sharded benchmark campaigns (issue #18): the (problem × planner-or-strategy × run) cells of a
/// `multiarm bench` campaign in one fixed order, the deterministic 1/n of them a shard runs
/// (`--shard i/n`), and the shard manifest (`shard.json`) from which `multiarm bench --merge`
/// rebuilds the unsharded run's comparison: every plan() run with its seed and figures at full
/// precision, the campaign's shape, and which shard it was.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "multiarm/io/comparison_table.hpp"

namespace multiarm::io {

/// Shard i of n (1 ≤ i ≤ n); 1/1 is the whole campaign.
struct Shard {
  int index = 1;
  int count = 1;
};

/// Parses "i/n" (e.g. "2/4"). @throws multiarm::Error naming @p what and the text otherwise.
Shard parseShard(const std::string& text, const std::string& what = "--shard");

/// What a campaign runs: its problems (labels, e.g. "sand_pool/crossing"), the planners of the
/// OMPL benchmark logs (the strategies as OMPL planners, then the stock planners), the
/// strategies of the comparison (plan() runs) and the runs per problem and each of them.
struct CampaignShape {
  std::vector<std::string> problems;
  std::vector<std::string> ompl_planners;
  std::vector<std::string> strategies;
  int runs = 1;
};

/// One cell: run @p run (1-based) of an OMPL planner or of a strategy on a problem.
struct BenchCell {
  enum class Kind { OmplRun, PlanRun };
  std::size_t problem = 0;  ///< index into CampaignShape::problems
  Kind kind = Kind::OmplRun;
  std::size_t item = 0;  ///< index into ompl_planners (OmplRun) or strategies (PlanRun)
  int run = 1;
};

/// Every cell in the campaign's order: per problem, its OMPL cells (planner by planner, runs
/// 1..N), then its plan() cells (strategy by strategy, seeds 1..N) — the unsharded run's order.
std::vector<BenchCell> campaignCells(const CampaignShape& shape);

/// The cells of @p shard: every n-th cell of campaignCells(), from cell i − 1 (round robin, so
/// each shard gets a share of every problem and kind). Shards 1..n together hold every cell once.
std::vector<BenchCell> shardCells(const CampaignShape& shape, const Shard& shard);

/// The seed of an OMPL benchmark run: planner p (0-based) run r (1-based) of N runs gets
/// p·N + r, as one ompl::tools::Benchmark over all planners numbers its runs.
std::uint32_t omplRunSeed(std::size_t planner, int run, int runs);

/// What a shard writes beside its outputs (`shard.json`).
struct ShardManifest {
  Shard shard;
  CampaignShape shape;
  double time_limit_s = 0.0;
  std::vector<std::string> experiments;  ///< OMPL log names (`<experiment>.log`), one per problem
  std::vector<BenchmarkRun> runs;        ///< the shard's plan() runs, campaign order
};

/// `{"format": "multiarm-bench-shard", "version": 1, "shard": "i/n", "time_limit_s", "runs",
///   "problems", "ompl_planners", "strategies", "experiments", "plan_runs": [{...every
///   BenchmarkRun field...}]}`; unmeasured figures are null.
nlohmann::json shardManifestToJson(const ShardManifest& manifest);

/// Inverse of shardManifestToJson(). @throws multiarm::Error naming @p file and the field.
ShardManifest shardManifestFromJson(const nlohmann::json& j, const std::string& file);

/// The merged campaign of shards 1..n (each exactly once, all of one campaign).
struct MergedCampaign {
  std::vector<ComparisonRow> rows;  ///< per problem and strategy, campaign order
  std::vector<BenchmarkRun> runs;   ///< campaign order
  int runs_per_cell = 1;
  double time_limit_s = 0.0;
  std::vector<std::string> experiments;
};

/// Merges shard manifests read from @p files (same order). @throws multiarm::Error naming the
/// file when a shard repeats, one is missing, or the campaigns differ (problems, planners,
/// strategies, runs, time limit, shard count).
MergedCampaign mergeShards(const std::vector<ShardManifest>& shards, const std::vector<std::string>& files);

}  // namespace multiarm::io
