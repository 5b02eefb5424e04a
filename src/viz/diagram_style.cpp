// Numbers and labels of the kinematic diagram (diagram_style.hpp).
#include "viz/diagram_style.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/types.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/viz/svg_writer.hpp"

namespace pickplace::detail {

std::string subscript(const std::string& digits) {
  static constexpr std::array<const char*, 10> kSub = {"₀", "₁", "₂", "₃", "₄",
                                                       "₅", "₆", "₇", "₈", "₉"};
  std::string out;
  for (const char c : digits) {
    if (c >= '0' && c <= '9') {
      out += kSub[static_cast<size_t>(c - '0')];
    } else if (c == '-') {
      out += "₋";
    } else {
      out += c;
    }
  }
  return out;
}
std::string subscript(int n) {
  return subscript(std::to_string(n));
}

std::string human(double value, int decimals) {
  std::string s = svgNumber(value, decimals);
  if (!s.empty() && s[0] == '-') s = "−" + s.substr(1);
  return s;
}
std::string mm(double metres) {
  return human(metres * 1e3);
}
std::string deg(double rad) {
  return human(rad * kRadToDeg);
}

std::string thetaText(int i, double offset) {
  // Built by append: GCC 12 at -O3 reports a false -Wrestrict for "literal" + std::string.
  std::string s("q");
  s.append(subscript(i));
  if (std::abs(offset) < 1e-12) return s;
  s.append(offset > 0 ? " + " : " − ");
  s.append(human(std::abs(offset) * kRadToDeg));
  s.append("°");
  return s;
}

std::string frameName(int k) {
  return k == kDof + 1 ? "TCP" : fmt::format("{{{}}}", k);
}

}  // namespace pickplace::detail
