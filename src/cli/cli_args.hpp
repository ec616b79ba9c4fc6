#pragma once
// Argument parsing shared by the multiarm sub-commands: `--name value` options,
// positional arguments, comma-separated numeric vectors. Bad input throws
// multiarm::Error naming the option and the value; main() prints it on one line
// and exits with code 2.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace multiarm::cli {

class Args {
 public:
  /// Parses argv[first..argc). `flags` are options without a value; every other
  /// `--name` takes the next argument as its value. Unknown options are an error.
  Args(int argc, char** argv, int first, const std::set<std::string>& options_with_value,
       const std::set<std::string>& flags = {});

  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const;
  std::optional<std::string> get(const std::string& name) const;
  std::string getOr(const std::string& name, const std::string& fallback) const;
  /// A required option; throws naming it when absent.
  std::string require(const std::string& name) const;
  double getDouble(const std::string& name, double fallback) const;
  long getInt(const std::string& name, long fallback) const;

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_set_;
};

/// Parses "v1,v2,..." into numbers; throws naming `what` and the bad entry. NaN/inf are rejected.
Eigen::VectorXd parseVector(const std::string& text, const std::string& what);
/// Parses one finite number; throws naming `what`.
double parseDouble(const std::string& text, const std::string& what);

}  // namespace multiarm::cli
