#pragma once
// Numbers in error messages and docs: six significant digits, as std::ostream prints them
// ("0.05", "1e+06"), so a message names the value the user wrote.
#include <sstream>
#include <string>

namespace ece {

inline std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace ece
