#pragma once
// Warnings for values that plan but are implausible for the arm: a unit slip (`speed: 0.1` in a
// mm file is 0.1 mm/s) plans a cycle of hours without a word otherwise. docs/planning.md.
#include <string>
#include <vector>

#include "pickplace/program/task.hpp"

namespace pickplace {

/// The arm's reach without its tool: the sum of its DH links' lengths hypot(a, d) [m].
double armReach(const RobotModel& model);

/// A TCP speed below kSlowestSpeedPerReach or above kFastestSpeedPerReach arm reaches per second
/// is implausible; so is a tool or an object side longer than kLargestPerReach reaches, or an
/// object side below kSmallestPerReach of one.
inline constexpr double kSlowestSpeedPerReach = 1e-3;  ///< 1/s (0.3 mm/s for a 0.3 m arm)
inline constexpr double kFastestSpeedPerReach = 10;    ///< 1/s
inline constexpr double kLargestPerReach = 2;
inline constexpr double kSmallestPerReach = 1e-4;

/// One warning per implausible value (each distinct speed once, with the first stage using it).
std::vector<std::string> plausibilityWarnings(const TaskFile& task, const std::vector<Step>& steps);

}  // namespace pickplace
