#pragma once
// Unit factors between files/screens (mm, deg) and SI inside (m, rad).
#include <numbers>
#include <optional>
#include <string_view>

namespace pickplace {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kMmToM = 1e-3;

enum class LengthUnit { Millimetre, Metre };
enum class AngleUnit { Degree, Radian };

/// Factor that turns a value in the unit into SI (m or rad).
constexpr double toSi(LengthUnit unit) {
  return unit == LengthUnit::Millimetre ? 1e-3 : 1.0;
}
constexpr double toSi(AngleUnit unit) {
  return unit == AngleUnit::Degree ? kDegToRad : 1.0;
}

/// "mm" | "m" and "deg" | "rad"; nullopt for anything else.
std::optional<LengthUnit> parseLengthUnit(std::string_view text);
std::optional<AngleUnit> parseAngleUnit(std::string_view text);

struct Units {
  LengthUnit length = LengthUnit::Millimetre;
  AngleUnit angle = AngleUnit::Degree;
};

}  // namespace pickplace
