#pragma once
// Values of the multiarm options that CLI11 hands over as text: comma-separated numeric vectors
// ("0,1,9,10"), rows of them ("x...;y...;z..."), name lists, and `-` for standard output. Bad input
// throws multiarm::Error naming the option and the entry.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace multiarm::cli {

/// Parses one finite number; throws naming `what`.
double parseDouble(const std::string& text, const std::string& what);
/// Parses "v1,v2,..." into numbers; throws naming `what` and the bad entry ("what[2]"). NaN/inf are rejected.
Eigen::VectorXd parseVector(const std::string& text, const std::string& what);
/// "a,b,c;d,e,f;..." -> one row per ';'-separated vector, all of the same length.
Eigen::MatrixXd parseRows(const std::string& text, const std::string& what);
/// "a,b,,c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> splitList(const std::string& text);

/// Help text of `--threads` (plan, survey, bench).
inline constexpr const char* kThreadsHelp =
    "threads [count]: collision-map cells, certification and benchmark runs in parallel, each thread on its own "
    "collision-world copy; 0: every core. The plans do not depend on it";
/// `--threads N`: N itself when in 0..planning's kMaxThreads (0: every core); throws naming the option.
int threadsOption(long long threads);

/// The file name that means standard output (`--out -`).
inline const std::string kStandardOutput = "-";
/// Writes @p contents to standard output when @p path is "-", else whole to the file
/// (temporary file, then rename: io::writeFileAtomically).
void writeOutput(const std::string& path, const std::string& contents);

}  // namespace multiarm::cli
