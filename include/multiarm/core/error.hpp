#pragma once
/// @file
/// The one exception type of multiarm: invalid input (a file, a field, a value).

#include <stdexcept>
#include <string>

namespace multiarm {

/// Thrown on invalid input. The message names the file (or argument), the field
/// or key path and the offending value, so that one line tells the user what to fix.
/// Expected outcomes (no solution, infeasible timing) are never exceptions: they
/// are a status in a result struct.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Formats a value for an error message (NaN and inf readable, doubles with enough digits).
std::string formatValue(double value);

}  // namespace multiarm
