#include "cli_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "multiarm/core/error.hpp"

namespace multiarm::cli {

Args::Args(int argc, char** argv, int first, const std::set<std::string>& options_with_value,
           const std::set<std::string>& flags) {
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) == 0 && a.size() > 2) {
      const std::string name = a.substr(2);
      if (flags.count(name)) {
        flags_set_.insert(name);
      } else if (options_with_value.count(name)) {
        if (i + 1 >= argc) throw Error("option --" + name + " needs a value");
        values_[name] = argv[++i];
      } else {
        throw Error("unknown option --" + name);
      }
    } else {
      positional_.push_back(a);
    }
  }
}

bool Args::has(const std::string& name) const { return values_.count(name) || flags_set_.count(name); }

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::getOr(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

std::string Args::require(const std::string& name) const {
  auto v = get(name);
  if (!v) throw Error("missing required option --" + name);
  return *v;
}

double Args::getDouble(const std::string& name, double fallback) const {
  auto v = get(name);
  return v ? parseDouble(*v, "--" + name) : fallback;
}

long Args::getInt(const std::string& name, long fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  char* end = nullptr;
  errno = 0;
  const long x = std::strtol(v->c_str(), &end, 10);
  if (v->empty() || *end != '\0' || errno == ERANGE) throw Error("--" + name + ": not an integer: '" + *v + "'");
  return x;
}

double parseDouble(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw Error(what + ": not a number: '" + text + "'");
  if (!std::isfinite(x)) throw Error(what + ": value must be finite, got '" + text + "'");
  return x;
}

Eigen::VectorXd parseVector(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  int index = 0;
  while (std::getline(in, item, ',')) {
    values.push_back(parseDouble(item, what + "[" + std::to_string(index) + "]"));
    ++index;
  }
  if (!text.empty() && text.back() == ',') throw Error(what + ": trailing comma in '" + text + "'");
  if (values.empty()) throw Error(what + ": empty list");
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

}  // namespace multiarm::cli
