#include "pickplace/core/units.hpp"

namespace pickplace {

std::optional<LengthUnit> parseLengthUnit(std::string_view text) {
  if (text == "mm") return LengthUnit::Millimetre;
  if (text == "m") return LengthUnit::Metre;
  return std::nullopt;
}

std::optional<AngleUnit> parseAngleUnit(std::string_view text) {
  if (text == "deg") return AngleUnit::Degree;
  if (text == "rad") return AngleUnit::Radian;
  return std::nullopt;
}

}  // namespace pickplace
