#include "values.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "multiarm/core/error.hpp"
#include "multiarm/io/atomic_file.hpp"
#include "multiarm/planning/types/plan_options.hpp"

namespace multiarm::cli {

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
  while (std::getline(in, item, ',')) {
    values.push_back(parseDouble(item, what + "[" + std::to_string(values.size()) + "]"));
  }
  if (!text.empty() && text.back() == ',') throw Error(what + ": trailing comma in '" + text + "'");
  if (values.empty()) throw Error(what + ": empty list");
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

Eigen::MatrixXd parseRows(const std::string& text, const std::string& what) {
  std::vector<Eigen::VectorXd> rows;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) rows.push_back(parseVector(item, what + " row " + std::to_string(rows.size())));
  if (rows.empty()) throw Error(what + ": empty");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), rows.front().size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != rows.front().size()) {
      throw Error(what + ": row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                  " values, row 0 has " + std::to_string(rows.front().size()));
    }
    m.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
  }
  return m;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

void writeOutput(const std::string& path, const std::string& contents) {
  if (path == kStandardOutput) {
    std::cout << contents << std::flush;
  } else {
    io::writeFileAtomically(path, contents);
  }
}

int threadsOption(long long threads) {
  if (threads < 0 || threads > planning::types::kMaxThreads)
    throw Error("--threads: must be 0 (every core) or 1.." + std::to_string(planning::types::kMaxThreads) + ", got " +
                std::to_string(threads));
  return static_cast<int>(threads);
}

}  // namespace multiarm::cli
