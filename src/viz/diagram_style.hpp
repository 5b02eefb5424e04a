#pragma once
// How the kinematic diagram looks and reads: colours, the font, the page's fixed areas, and
// numbers and labels written for people. Internal to src/viz.
#include <array>
#include <string>

namespace pickplace::detail {

inline constexpr std::array<const char*, 3> kAxisColour = {"#d62728", "#2ca02c", "#1f77b4"};
inline constexpr std::array<const char*, 3> kAxisName = {"x", "y", "z"};
inline constexpr const char* kAColour = "#d35400";
inline constexpr const char* kDColour = "#7d3c98";
inline constexpr const char* kLinkColour = "#3d3d3d";
inline constexpr const char* kFont = "DejaVu Sans, Verdana, Arial, sans-serif";
inline constexpr double kTableWidth = 350;   ///< px, the DH table inset
inline constexpr double kTitleHeight = 64;   ///< px
inline constexpr double kLegendHeight = 58;  ///< px

/// "12" -> "₁₂"; a leading minus becomes "₋".
std::string subscript(const std::string& digits);
std::string subscript(int n);
/// A number for people: up to `decimals` decimals, a real minus sign.
std::string human(double value, int decimals = 2);
/// Metres as millimetres, radians as degrees, for people.
std::string mm(double metres);
std::string deg(double rad);
/// theta_i as a function of q_i: "q₂ − 90°".
std::string thetaText(int i, double offset);
/// "{3}", or "TCP" for frame 7.
std::string frameName(int k);

}  // namespace pickplace::detail
