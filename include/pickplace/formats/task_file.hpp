#pragma once
// Task files (YAML, or JSON, which YAML reads as well). Schema: docs/task-file.md.
// Messages name the file, line, column and key: "cell.yaml:12:7: tasks[0].pick: no object
// 'cub' (did you mean 'cube'?)".
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/program/planner.hpp"
#include "pickplace/program/task.hpp"

namespace pickplace {

struct TaskReadOptions {
  /// Folder that relative robot file paths are resolved against ("" = the current folder).
  std::string base_dir;
  /// When set, the file's `robot:` value is looked up here instead of loaded (a built-in name or
  /// a robot file): the studio answers requests with it, so that no request makes it open a
  /// file. The error's message is the reason given after "robot: ".
  std::function<Result<RobotModel>(const std::string& name)> robot_lookup;
  /// When set, a mesh obstacle's file (`mesh:` as written) is looked up here instead of read:
  /// the studio serves the meshes its start-up task names, read at start-up.
  std::function<Result<TriangleMesh>(const std::string& file)> mesh_lookup;
  /// The reader opens no file itself (the studio answering a request): a file the lookups above
  /// do not answer for is refused at its field instead of read.
  bool opens_no_files = false;
  /// Where the robot file's reader puts what it chose for the file (a URDF's default
  /// acceleration and jerk, meshes not found): the CLI prints them. Nowhere when null.
  std::vector<std::string>* warnings = nullptr;
};

/// Parses task YAML or JSON text; `source` names it in messages.
Result<TaskFile> parseTaskYaml(std::string_view text, const std::string& source,
                               const TaskReadOptions& options = {});

/// A mesh file as assimp reads it (an STL, ...): its triangles in the file's own numbers
/// (unscaled). Io when it is missing or unreadable, BadInput when it has no triangles.
Result<TriangleMesh> readMeshFile(const std::string& path);

/// Reads a task file from disk (robot files relative to the task file's folder); the robot
/// file's warnings go to `warnings` when given.
Result<TaskFile> loadTaskFile(const std::string& path,
                              std::vector<std::string>* warnings = nullptr);

/// The built-in default program: the report's example. Pick a 20 mm cube at (170, 0, 0) mm and
/// place it at (0, 170, 0) mm, tool pointing down, 50 mm approach, the TCP at the flange.
std::string_view defaultTaskYaml();

/// A commented task file to start from (`pickplace new`).
std::string_view exampleTaskYaml();

/// The default program, parsed.
Result<TaskFile> defaultTask();

/// Parses task YAML/JSON text (empty: the default program) and plans it.
Result<Plan> planTaskText(std::string_view text, const std::string& source,
                          const PlanOptions& options = {});

}  // namespace pickplace
