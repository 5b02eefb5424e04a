#pragma once
// URDF robots (read with urdfdom) and robots written out as URDF or DH YAML. Schema, defaults and
// what is refused: docs/robot-file.md, "URDF".
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct UrdfOptions {
  /// The tip link the chain ends at; empty: the last link of the only chain.
  std::string tip;
  /// More folders to find meshes in (package://PKG/... as DIR/PKG/... and DIR/..., relative
  /// paths as DIR/...), after the URDF's own folder and its parents.
  std::vector<std::string> mesh_paths;
  /// The text of the limits side file (acceleration and jerk per joint) and its name for
  /// messages; empty: loadUrdfFile reads FILE.limits.yaml beside FILE.urdf when it is there.
  std::string limits_yaml, limits_source;
};

/// A robot read from a URDF and what the reader chose or left out, one sentence each
/// ("arm.urdf: joints have no acceleration limits: ... the default ..."): the CLI prints them.
struct UrdfRobot {
  RobotModel model;
  std::vector<std::string> warnings;
};

/// Whether a robot argument names a URDF (ends in .urdf).
bool namesUrdfFile(std::string_view path);

/// Parses URDF text; `source` is the file's path (messages, and the folder meshes and
/// package:// paths are resolved against).
Result<UrdfRobot> parseUrdf(std::string_view text, const std::string& source,
                            const UrdfOptions& options = {});

/// Reads a URDF file, and its limits side file (FILE.limits.yaml) when there is one.
Result<UrdfRobot> loadUrdfFile(const std::string& path, UrdfOptions options = {});

/// The side file's path for a URDF path: arm.urdf -> arm.limits.yaml.
std::string urdfLimitsPath(const std::string& urdf_path);

/// The robot as URDF: its chain (DH or general) as links and joints, the base and tool frames
/// as fixed joints (world -> root, flange -> tcp), visuals as the model's meshes where it has
/// them and otherwise cylinders along the links.
std::string robotToUrdf(const RobotModel& model);

/// The limits side file for robotToUrdf's output: every joint's acceleration and jerk (SI).
std::string robotLimitsYaml(const RobotModel& model);

/// The robot as a DH robot file (YAML, mm and deg), or the reason its chain has no DH rows
/// (a prismatic joint, a joint axis that DH cannot place, ...).
Result<std::string> robotToDhYaml(const RobotModel& model);

}  // namespace pickplace
