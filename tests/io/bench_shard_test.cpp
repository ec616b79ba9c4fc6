// io::parseShard, the campaign's cells and shards, the shard manifest and mergeShards (issue #18).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "multiarm/core/error.hpp"
#include "multiarm/io/bench_shard.hpp"

namespace {

namespace io = multiarm::io;

io::CampaignShape shape() {
  io::CampaignShape s;
  s.problems = {"pool/crossing", "pool/head_on", "pool/random_00"};
  s.ompl_planners = {"TimeAdjustment", "PathModification", "RRTConnect"};
  s.strategies = {"time-adjust", "path-modify"};
  s.runs = 3;
  return s;
}

io::BenchmarkRun run(const std::string& problem, const std::string& strategy, int seed) {
  io::BenchmarkRun r;
  r.problem = problem;
  r.strategy = strategy;
  r.seed = seed;
  r.status = seed % 2 ? "solved" : "failed";
  r.solved = r.certified = seed % 2 == 1;
  r.planning_time_s = 0.001 * seed;
  r.makespan_s = r.solved ? 10.0 + 1.0 / 3.0 * seed : std::nan("");
  r.tip_path_length_m = r.solved ? 3.0 + seed : std::nan("");
  r.min_clearance_m = r.solved ? 0.1 / 7.0 : std::nan("");
  return r;
}

// The manifest of shard i/n with the runs the campaign's plan cells of that shard produce.
io::ShardManifest manifest(int i, int n) {
  io::ShardManifest m;
  m.shard = {i, n};
  m.shape = shape();
  m.time_limit_s = 2.0;
  m.experiments = {"pool_crossing", "pool_head_on", "pool_random_00"};
  for (const io::BenchCell& c : io::shardCells(m.shape, m.shard)) {
    if (c.kind == io::BenchCell::Kind::PlanRun)
      m.runs.push_back(run(m.shape.problems[c.problem], m.shape.strategies[c.item], c.run));
  }
  return m;
}

TEST(Shard, ParsesIOverNAndRejectsTheRestNamingTheText) {
  const io::Shard s = io::parseShard("2/4");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  for (const char* bad : {"", "2", "0/4", "5/4", "2/0", "a/b", "2/4/1", "-1/4", "/4", "2/", " 2/4"}) {
    try {
      io::parseShard(bad, "--shard");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const multiarm::Error& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--shard: expected i/n")), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("'" + std::string(bad) + "'"), std::string::npos) << e.what();
    }
  }
}

TEST(Shard, TheShardsOfACampaignHoldEveryCellExactlyOnce) {
  const io::CampaignShape s = shape();
  const auto all = io::campaignCells(s);
  EXPECT_EQ(all.size(), s.problems.size() * (s.ompl_planners.size() + s.strategies.size()) * s.runs);
  const auto key = [](const io::BenchCell& c) { return std::make_tuple(c.problem, int(c.kind), c.item, c.run); };
  for (int n : {1, 2, 3, 7, 100}) {
    std::multiset<std::tuple<std::size_t, int, std::size_t, int>> seen;
    std::size_t smallest = all.size(), largest = 0;
    for (int i = 1; i <= n; ++i) {
      const auto cells = io::shardCells(s, {i, n});
      smallest = std::min(smallest, cells.size());
      largest = std::max(largest, cells.size());
      for (const auto& c : cells) seen.insert(key(c));
    }
    EXPECT_EQ(seen.size(), all.size()) << n << " shards";
    for (const auto& c : all) EXPECT_EQ(seen.count(key(c)), 1u) << n << " shards";
    EXPECT_LE(largest - smallest, 1u) << "round robin: shards differ by one cell at most";
  }
}

TEST(Shard, OmplSeedsAreThoseOfOneBenchmarkOverAllPlanners) {
  // One Benchmark numbers planner 0's runs 1..N, planner 1's N+1..2N, ...
  std::set<std::uint32_t> seeds;
  for (std::size_t p = 0; p < 4; ++p)
    for (int r = 1; r <= 5; ++r) seeds.insert(io::omplRunSeed(p, r, 5));
  EXPECT_EQ(seeds.size(), 20u);
  EXPECT_EQ(*seeds.begin(), 1u);
  EXPECT_EQ(*seeds.rbegin(), 20u);
}

TEST(Shard, TheManifestReadsBackBitForBitWithNaNsAsNull) {
  const io::ShardManifest m = manifest(2, 3);
  const nlohmann::json j = io::shardManifestToJson(m);
  const io::ShardManifest back = io::shardManifestFromJson(nlohmann::json::parse(j.dump()), "shard.json");
  EXPECT_EQ(back.shard.index, 2);
  EXPECT_EQ(back.shape.problems, m.shape.problems);
  ASSERT_EQ(back.runs.size(), m.runs.size());
  for (std::size_t k = 0; k < m.runs.size(); ++k) {
    EXPECT_EQ(back.runs[k].seed, m.runs[k].seed);
    EXPECT_EQ(back.runs[k].planning_time_s, m.runs[k].planning_time_s);
    if (m.runs[k].solved) {
      EXPECT_EQ(back.runs[k].makespan_s, m.runs[k].makespan_s);
    } else {
      EXPECT_TRUE(std::isnan(back.runs[k].makespan_s));
    }
  }
  nlohmann::json bad = j;
  bad["plan_runs"][0].erase("seed");
  EXPECT_THROW(io::shardManifestFromJson(bad, "shard.json"), multiarm::Error);
  bad = j;
  bad["format"] = "other";
  EXPECT_THROW(io::shardManifestFromJson(bad, "shard.json"), multiarm::Error);
}

TEST(Shard, MergedShardsGiveTheUnshardedTables) {
  const io::ShardManifest whole = manifest(1, 1);
  const io::MergedCampaign one = io::mergeShards({whole}, {"w"});
  // Shards in any order.
  const io::MergedCampaign three = io::mergeShards({manifest(3, 3), manifest(1, 3), manifest(2, 3)}, {"c", "a", "b"});
  EXPECT_EQ(io::comparisonCsv(three.rows), io::comparisonCsv(one.rows));
  EXPECT_EQ(io::runsCsv(three.runs), io::runsCsv(one.runs));
  EXPECT_EQ(io::runsCsv(one.runs), io::runsCsv(whole.runs));  // the campaign's order
  EXPECT_EQ(three.rows.size(), 6u);                           // 3 problems x 2 strategies
}

TEST(Shard, MergeNamesAMissingOrRepeatedShardAndAnotherCampaign) {
  const auto message = [](const std::vector<io::ShardManifest>& shards) {
    try {
      std::vector<std::string> files;
      for (std::size_t k = 0; k < shards.size(); ++k) files.push_back("dir" + std::to_string(k) + "/shard.json");
      io::mergeShards(shards, files);
    } catch (const multiarm::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message({manifest(1, 3), manifest(3, 3)}).find("shard 2/3 is missing"), std::string::npos);
  EXPECT_NE(message({manifest(1, 2), manifest(1, 2)}).find("shard 1/2 is also in dir0/shard.json"), std::string::npos);
  io::ShardManifest other = manifest(2, 2);
  other.shape.runs = 4;
  EXPECT_NE(message({manifest(1, 2), other}).find("runs differs"), std::string::npos);
  EXPECT_NE(message({manifest(1, 2), manifest(2, 3)}).find("the shard count differs"), std::string::npos);
}

}  // namespace
