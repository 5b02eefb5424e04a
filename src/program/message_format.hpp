#pragma once
// How the planner's and the simulator's sentences write quantities.
#include <fmt/format.h>

#include <string>

namespace pickplace {

/// A length for people: "12.3 mm" (metres in).
inline std::string mm(double metres) {
  return fmt::format("{:.1f} mm", metres * 1e3);
}

}  // namespace pickplace
