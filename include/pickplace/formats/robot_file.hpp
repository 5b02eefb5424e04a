#pragma once
// Robot files (YAML) and the built-in robots. Schema: docs/robot-file.md.
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Parses robot YAML text; `source` names it in messages ("file:line:col: field: reason").
Result<RobotModel> parseRobotYaml(std::string_view text, const std::string& source);

/// Reads a robot file from disk.
Result<RobotModel> loadRobotFile(const std::string& path);

/// A built-in robot by name ("seed6r", "puma560", "ur5", ...), or a robot file when the
/// argument names a file (namesRobotFile).
Result<RobotModel> loadRobot(const std::string& name_or_file);

/// Whether a robot argument names a file (contains '/' or ends in .yaml/.yml) rather than a
/// built-in robot.
bool namesRobotFile(std::string_view name_or_file);

/// The default robot everywhere: seed6r.
inline constexpr const char* kDefaultRobot = "seed6r";

std::vector<std::string> builtinRobotNames();

/// The text of a built-in robot file (for `robot show --yaml` and docs).
Result<std::string> builtinRobotYaml(const std::string& name);

}  // namespace pickplace
