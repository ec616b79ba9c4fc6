#pragma once
/// @file
/// OMPL benchmark logs (ompl::tools::Benchmark::saveResultsToStream, the text that
/// `ompl_benchmark_statistics` turns into a Planner Arena database), read and merged: the logs
/// of one experiment written by several shards (or by one Benchmark per planner) become one log
/// with every planner and every run, so the database holds one experiment per problem.

#include <string>
#include <vector>

namespace multiarm::io {

/// One planner's block of a log.
struct OmplLogPlanner {
  std::string name;
  std::vector<std::string> common;               ///< "name = value" lines
  std::vector<std::string> properties;           ///< "name TYPE" lines, sorted (as OMPL writes them)
  std::vector<std::vector<std::string>> runs;    ///< per run, one value per property ("" when absent)
  std::vector<std::string> progress_properties;  ///< empty when the planner reported no progress
  std::vector<std::string> progress_runs;        ///< per run, its progress line as written
};

/// A whole log: the header lines up to the planner count, then the planners.
struct OmplLog {
  std::vector<std::string> header;  ///< every line before "N planners", as written
  std::vector<OmplLogPlanner> planners;
};

/// Reads a log. @throws multiarm::Error naming @p file and the line on a malformed log.
OmplLog parseOmplLog(const std::string& text, const std::string& file);

/// The log as OMPL writes it.
std::string formatOmplLog(const OmplLog& log);

/// One log of @p logs (all of one experiment): the first's header with `runs per planner` set
/// to @p runs_per_planner and the seconds spent summed; planners in order of first appearance,
/// a planner in several logs with its runs concatenated (properties united; a value a log did
/// not record is empty, as OMPL writes it). @throws multiarm::Error when @p logs is empty.
OmplLog mergeOmplLogs(const std::vector<OmplLog>& logs, int runs_per_planner);

}  // namespace multiarm::io
