#include "multiarm/core/error.hpp"

#include <cmath>
#include <sstream>

namespace multiarm {

std::string formatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

}  // namespace multiarm
