#pragma once
// Robot files (YAML, or URDF: formats/urdf_file.hpp) and the built-in robots. Schema:
// docs/robot-file.md.
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Parses robot YAML text; `source` names it in messages ("file:line:col: field: reason").
Result<RobotModel> parseRobotYaml(std::string_view text, const std::string& source);

/// How a robot file is read: for a URDF, the tip link and more mesh folders
/// (formats/urdf_file.hpp); where its warnings go (nowhere when null).
struct RobotLoadOptions {
  std::string tip;
  std::vector<std::string> mesh_paths;
  std::vector<std::string>* warnings = nullptr;
};

/// Reads a robot file from disk: a URDF when it ends in .urdf, robot YAML otherwise.
Result<RobotModel> loadRobotFile(const std::string& path, const RobotLoadOptions& options = {});

/// A built-in robot by name ("seed6r", "puma560", "ur5", ...), or a robot file when the
/// argument names a file (namesRobotFile). `options` apply to URDFs.
Result<RobotModel> loadRobot(const std::string& name_or_file,  // as namesRobotFile tells
                             const RobotLoadOptions& options = {});

/// Whether a robot argument names a file (contains '/' or ends in .yaml/.yml/.urdf) rather than
/// a built-in robot.
bool namesRobotFile(std::string_view name_or_file);

/// The default robot everywhere: seed6r.
inline constexpr const char* kDefaultRobot = "seed6r";

std::vector<std::string> builtinRobotNames();

/// The text of a built-in robot file (for `robot show --yaml` and docs).
Result<std::string> builtinRobotYaml(const std::string& name);

}  // namespace pickplace
