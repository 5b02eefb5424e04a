#pragma once
// The controller's I/O the task file names (`io:`, docs/task-file.md): which digital outputs
// drive the gripper in exported programs (docs/export.md).
#include <optional>

namespace pickplace {

struct IoSettings {
  /// The output that closes the gripper: on to grip, off to release. nullopt: the controller's
  /// first output (URScript and RAPID 0, KRL 1), see docs/export.md.
  std::optional<int> gripper_close;
  /// A second output that opens it (a double-acting valve): on to release, off to grip.
  /// nullopt: none, the gripper opens when gripper_close goes off.
  std::optional<int> gripper_open;
};

}  // namespace pickplace
