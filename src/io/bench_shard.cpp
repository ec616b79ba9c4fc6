#include "multiarm/io/bench_shard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "multiarm/core/error.hpp"

namespace multiarm::io {
namespace {

constexpr const char* kFormat = "multiarm-bench-shard";
constexpr int kVersion = 1;

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

double numberOr(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(where + "." + key + ": missing");
  if (it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!it->is_number()) throw Error(where + "." + key + ": expected a number, got " + it->dump());
  return it->get<double>();
}

template <class T>
T field(const nlohmann::json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(where + "." + key + ": missing");
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(where + "." + key + ": wrong type, got " + it->dump());
  }
}

std::string shardText(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

}  // namespace

Shard parseShard(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  const auto bad = [&] { return Error(what + ": expected i/n with 1 <= i <= n (e.g. 2/4), got '" + text + "'"); };
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  const auto digits = [](const std::string& s) {
    return s.size() <= 6 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  if (!digits(a) || !digits(b)) throw bad();
  Shard s{std::stoi(a), std::stoi(b)};
  if (s.count < 1 || s.index < 1 || s.index > s.count) throw bad();
  return s;
}

std::vector<BenchCell> campaignCells(const CampaignShape& shape) {
  std::vector<BenchCell> cells;
  for (std::size_t p = 0; p < shape.problems.size(); ++p) {
    for (std::size_t k = 0; k < shape.ompl_planners.size(); ++k)
      for (int r = 1; r <= shape.runs; ++r) cells.push_back({p, BenchCell::Kind::OmplRun, k, r});
    for (std::size_t k = 0; k < shape.strategies.size(); ++k)
      for (int r = 1; r <= shape.runs; ++r) cells.push_back({p, BenchCell::Kind::PlanRun, k, r});
  }
  return cells;
}

std::vector<BenchCell> shardCells(const CampaignShape& shape, const Shard& shard) {
  const std::vector<BenchCell> all = campaignCells(shape);
  std::vector<BenchCell> mine;
  for (std::size_t c = static_cast<std::size_t>(shard.index - 1); c < all.size();
       c += static_cast<std::size_t>(shard.count))
    mine.push_back(all[c]);
  return mine;
}

std::uint32_t omplRunSeed(std::size_t planner, int run, int runs) {
  return static_cast<std::uint32_t>(planner * static_cast<std::size_t>(runs) + static_cast<std::size_t>(run));
}

nlohmann::json shardManifestToJson(const ShardManifest& m) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["shard"] = shardText(m.shard);
  j["time_limit_s"] = m.time_limit_s;
  j["runs"] = m.shape.runs;
  j["problems"] = m.shape.problems;
  j["ompl_planners"] = m.shape.ompl_planners;
  j["strategies"] = m.shape.strategies;
  j["experiments"] = m.experiments;
  j["plan_runs"] = nlohmann::json::array();
  for (const BenchmarkRun& r : m.runs) {
    j["plan_runs"].push_back({{"problem", r.problem},
                              {"strategy", r.strategy},
                              {"seed", r.seed},
                              {"status", r.status},
                              {"solved", r.solved},
                              {"certified", r.certified},
                              {"planning_time_s", number(r.planning_time_s)},
                              {"makespan_s", number(r.makespan_s)},
                              {"tip_path_length_m", number(r.tip_path_length_m)},
                              {"min_clearance_m", number(r.min_clearance_m)},
                              {"peak_acceleration_ratio", number(r.peak_acceleration_ratio)},
                              {"squared_jerk", number(r.squared_jerk)},
                              {"peak_jerk_ratio", number(r.peak_jerk_ratio)},
                              {"interior_stops", number(r.interior_stops)},
                              {"worst_tilt_deg", number(r.worst_tilt_deg)}});
  }
  return j;
}

ShardManifest shardManifestFromJson(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw Error(file + ": expected a shard manifest object");
  if (field<std::string>(j, "format", file) != kFormat || field<int>(j, "version", file) != kVersion)
    throw Error(file + ": not a multiarm bench shard manifest (format " + kFormat + ", version 1)");
  ShardManifest m;
  m.shard = parseShard(field<std::string>(j, "shard", file), file + ": shard");
  m.time_limit_s = field<double>(j, "time_limit_s", file);
  m.shape.runs = field<int>(j, "runs", file);
  m.shape.problems = field<std::vector<std::string>>(j, "problems", file);
  m.shape.ompl_planners = field<std::vector<std::string>>(j, "ompl_planners", file);
  m.shape.strategies = field<std::vector<std::string>>(j, "strategies", file);
  m.experiments = field<std::vector<std::string>>(j, "experiments", file);
  const auto runs = j.find("plan_runs");
  if (runs == j.end() || !runs->is_array()) throw Error(file + ": plan_runs: expected an array");
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const nlohmann::json& r = (*runs)[i];
    const std::string where = file + ": plan_runs[" + std::to_string(i) + "]";
    BenchmarkRun b;
    b.problem = field<std::string>(r, "problem", where);
    b.strategy = field<std::string>(r, "strategy", where);
    b.seed = field<int>(r, "seed", where);
    b.status = field<std::string>(r, "status", where);
    b.solved = field<bool>(r, "solved", where);
    b.certified = field<bool>(r, "certified", where);
    b.planning_time_s = numberOr(r, "planning_time_s", where);
    b.makespan_s = numberOr(r, "makespan_s", where);
    b.tip_path_length_m = numberOr(r, "tip_path_length_m", where);
    b.min_clearance_m = numberOr(r, "min_clearance_m", where);
    b.peak_acceleration_ratio = numberOr(r, "peak_acceleration_ratio", where);
    b.squared_jerk = numberOr(r, "squared_jerk", where);
    b.peak_jerk_ratio = numberOr(r, "peak_jerk_ratio", where);
    b.interior_stops = numberOr(r, "interior_stops", where);
    b.worst_tilt_deg = numberOr(r, "worst_tilt_deg", where);
    m.runs.push_back(std::move(b));
  }
  return m;
}

MergedCampaign mergeShards(const std::vector<ShardManifest>& shards, const std::vector<std::string>& files) {
  if (shards.empty()) throw Error("--merge: no shard directory given");
  const ShardManifest& first = shards.front();
  const int n = first.shard.count;
  std::vector<std::string> seen(static_cast<std::size_t>(n));
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const ShardManifest& m = shards[s];
    const auto differs = [&](const std::string& what) {
      return Error(files[s] + ": " + what + " differs from " + files.front() + "'s: not shards of one campaign");
    };
    if (m.shard.count != n) throw differs("the shard count");
    if (m.shape.problems != first.shape.problems) throw differs("problems");
    if (m.shape.ompl_planners != first.shape.ompl_planners) throw differs("ompl_planners");
    if (m.shape.strategies != first.shape.strategies) throw differs("strategies");
    if (m.shape.runs != first.shape.runs) throw differs("runs");
    if (m.time_limit_s != first.time_limit_s) throw differs("time_limit_s");
    std::string& slot = seen[static_cast<std::size_t>(m.shard.index - 1)];
    if (!slot.empty()) throw Error(files[s] + ": shard " + shardText(m.shard) + " is also in " + slot);
    slot = files[s];
  }
  for (int i = 0; i < n; ++i) {
    if (seen[static_cast<std::size_t>(i)].empty())
      throw Error("--merge: shard " + std::to_string(i + 1) + "/" + std::to_string(n) + " is missing");
  }
  // Every run by (problem, strategy, seed): the campaign's order rebuilds the unsharded tables.
  std::map<std::tuple<std::string, std::string, int>, const BenchmarkRun*> by_key;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    for (const BenchmarkRun& r : shards[s].runs) {
      if (!by_key.emplace(std::make_tuple(r.problem, r.strategy, r.seed), &r).second)
        throw Error(files[s] + ": run " + r.problem + " " + r.strategy + " seed " + std::to_string(r.seed) +
                    " appears in two shards");
    }
  }
  MergedCampaign out;
  out.runs_per_cell = first.shape.runs;
  out.time_limit_s = first.time_limit_s;
  out.experiments = first.experiments;
  for (const std::string& problem : first.shape.problems) {
    for (const std::string& strategy : first.shape.strategies) {
      std::vector<BenchmarkRun> group;
      for (int seed = 1; seed <= first.shape.runs; ++seed) {
        const auto it = by_key.find(std::make_tuple(problem, strategy, seed));
        if (it == by_key.end())
          throw Error("--merge: run " + problem + " " + strategy + " seed " + std::to_string(seed) + " is in no shard");
        group.push_back(*it->second);
      }
      out.runs.insert(out.runs.end(), group.begin(), group.end());
      out.rows.push_back(summarizeRuns(group));
    }
  }
  return out;
}

}  // namespace multiarm::io
