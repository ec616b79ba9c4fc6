#include "multiarm/io/ompl_log.hpp"

#include <algorithm>
#include <map>
#include <regex>
#include <sstream>

#include "multiarm/core/error.hpp"

namespace multiarm::io {
namespace {

/// Lines of @p text, with a cursor and errors naming the file and line.
class Lines {
 public:
  Lines(const std::string& text, const std::string& file) : file_(file) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }
  bool done() const { return at_ >= lines_.size(); }
  const std::string& next() {
    if (done()) fail("unexpected end of the log");
    return lines_[at_++];
  }
  const std::string& peek() const { return lines_[at_]; }
  /// "N word..." → N, the line's first number, checking the words that follow.
  std::size_t count(const std::string& words) {
    const std::string& line = next();
    std::istringstream in(line);
    long long n = -1;
    std::string rest;
    in >> n;
    std::getline(in, rest);
    if (n < 0 || rest != " " + words) fail("expected 'N " + words + "', got '" + line + "'");
    return static_cast<std::size_t>(n);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(file_ + ": line " + std::to_string(at_) + ": " + what + " (not an OMPL benchmark log?)");
  }

 private:
  std::string file_;
  std::vector<std::string> lines_;
  std::size_t at_ = 0;
};

std::vector<std::string> splitRun(const std::string& line, std::size_t n) {
  // OMPL writes every value followed by "; " (an absent value as nothing).
  std::vector<std::string> values;
  std::size_t from = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t semi = line.find(';', from);
    if (semi == std::string::npos) {
      values.emplace_back();
      continue;
    }
    values.push_back(line.substr(from, semi - from));
    from = semi + 1;
    if (from < line.size() && line[from] == ' ') ++from;
  }
  return values;
}

const std::regex kPlannerCount(R"(^\d+ planners$)");
const std::regex kRunsPerPlanner(R"(^-?\d+ runs per planner$)");
const std::regex kSecondsSpent(R"(^(\S+) seconds spent to collect the data$)");

}  // namespace

OmplLog parseOmplLog(const std::string& text, const std::string& file) {
  Lines in(text, file);
  OmplLog log;
  bool in_block = false;  // <<<| ... |>>> (setup and CPU information) may hold any text
  while (true) {
    if (in.done()) in.fail("no 'N planners' line");
    const std::string& line = in.peek();
    if (!in_block && std::regex_match(line, kPlannerCount)) break;
    if (line.rfind("<<<|", 0) == 0) in_block = true;
    if (line.find("|>>>") != std::string::npos) in_block = false;
    log.header.push_back(in.next());
  }
  const std::size_t planners = in.count("planners");
  for (std::size_t p = 0; p < planners; ++p) {
    OmplLogPlanner pl;
    pl.name = in.next();
    const std::size_t common = in.count("common properties");
    for (std::size_t k = 0; k < common; ++k) pl.common.push_back(in.next());
    const std::size_t props = in.count("properties for each run");
    for (std::size_t k = 0; k < props; ++k) pl.properties.push_back(in.next());
    const std::size_t runs = in.count("runs");
    for (std::size_t k = 0; k < runs; ++k) pl.runs.push_back(splitRun(in.next(), props));
    if (!in.done() && in.peek() != ".") {
      const std::size_t progress = in.count("progress properties for each run");
      for (std::size_t k = 0; k < progress; ++k) pl.progress_properties.push_back(in.next());
      const std::size_t progress_runs = in.count("runs");
      for (std::size_t k = 0; k < progress_runs; ++k) pl.progress_runs.push_back(in.next());
    }
    if (in.next() != ".") in.fail("expected '.' after planner " + pl.name);
    log.planners.push_back(std::move(pl));
  }
  return log;
}

std::string formatOmplLog(const OmplLog& log) {
  std::ostringstream out;
  for (const auto& line : log.header) out << line << "\n";
  out << log.planners.size() << " planners\n";
  for (const OmplLogPlanner& p : log.planners) {
    out << p.name << "\n" << p.common.size() << " common properties\n";
    for (const auto& c : p.common) out << c << "\n";
    out << p.properties.size() << " properties for each run\n";
    for (const auto& c : p.properties) out << c << "\n";
    out << p.runs.size() << " runs\n";
    for (const auto& run : p.runs) {
      for (const auto& v : run) out << v << "; ";
      out << "\n";
    }
    if (!p.progress_runs.empty()) {
      out << p.progress_properties.size() << " progress properties for each run\n";
      for (const auto& c : p.progress_properties) out << c << "\n";
      out << p.progress_runs.size() << " runs\n";
      for (const auto& r : p.progress_runs) out << r << "\n";
    }
    out << ".\n";
  }
  return out.str();
}

OmplLog mergeOmplLogs(const std::vector<OmplLog>& logs, int runs_per_planner) {
  if (logs.empty()) throw Error("mergeOmplLogs: no log to merge");
  OmplLog out;
  out.header = logs.front().header;
  double seconds = 0.0;
  for (const OmplLog& log : logs) {
    for (const auto& line : log.header) {
      std::smatch m;
      if (std::regex_match(line, m, kSecondsSpent)) seconds += std::stod(m[1].str());
    }
  }
  for (auto& line : out.header) {
    if (std::regex_match(line, kRunsPerPlanner)) line = std::to_string(runs_per_planner) + " runs per planner";
    if (std::regex_match(line, kSecondsSpent)) {
      std::ostringstream s;
      s << seconds << " seconds spent to collect the data";
      line = s.str();
    }
  }
  for (const OmplLog& log : logs) {
    for (const OmplLogPlanner& p : log.planners) {
      auto it = std::find_if(out.planners.begin(), out.planners.end(),
                             [&](const OmplLogPlanner& q) { return q.name == p.name; });
      if (it == out.planners.end()) {
        out.planners.push_back(p);
        continue;
      }
      OmplLogPlanner& q = *it;
      // The union of both property lists, sorted as OMPL sorts them; values moved by name.
      std::vector<std::string> props = q.properties;
      for (const auto& name : p.properties)
        if (std::find(props.begin(), props.end(), name) == props.end()) props.push_back(name);
      std::sort(props.begin(), props.end());
      const auto remap = [&](const OmplLogPlanner& from) {
        std::vector<std::vector<std::string>> runs;
        for (const auto& run : from.runs) {
          std::vector<std::string> values(props.size());
          for (std::size_t k = 0; k < from.properties.size() && k < run.size(); ++k) {
            const auto at = std::find(props.begin(), props.end(), from.properties[k]) - props.begin();
            values[static_cast<std::size_t>(at)] = run[k];
          }
          runs.push_back(std::move(values));
        }
        return runs;
      };
      std::vector<std::vector<std::string>> runs = remap(q);
      for (auto& run : remap(p)) runs.push_back(std::move(run));
      q.properties = std::move(props);
      q.runs = std::move(runs);
      // Progress lines are positional: kept only while every log recorded the same properties.
      if (q.progress_properties == p.progress_properties) {
        q.progress_runs.insert(q.progress_runs.end(), p.progress_runs.begin(), p.progress_runs.end());
      } else {
        q.progress_properties.clear();
        q.progress_runs.clear();
      }
    }
  }
  return out;
}

}  // namespace multiarm::io
