#pragma once
// The task file's `io:` section (docs/task-file.md): the controller outputs of the gripper.
// Private to src/formats; task_file.cpp calls it.
#include <yaml-cpp/yaml.h>

#include "formats/yaml_util.hpp"
#include "pickplace/program/io_settings.hpp"

namespace pickplace {

/// Largest output number accepted (KRL's $OUT[4096]; each exporter checks its own range).
inline constexpr int kMaxOutputNumber = 4096;

/// Reads `io: {gripper_close: N, gripper_open: M}`; an absent section gives the defaults.
/// Refused: unknown keys, values that are not whole numbers in [0, 4096], one output for both.
Result<IoSettings> readIoSection(const YAML::Node& node, const yaml::Context& ctx);

}  // namespace pickplace
