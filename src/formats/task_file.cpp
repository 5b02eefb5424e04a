// The task file reader: YAML (or JSON) to a TaskFile in SI with every reference resolved. The
// sections are read in the order they depend on each other, each by its own reader
// (formats/task_reader.hpp).
#include "pickplace/formats/task_file.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "formats/task_io.hpp"
#include "formats/task_reader.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/embedded_files.hpp"
#include "pickplace/formats/robot_file.hpp"

namespace pickplace {
namespace {

using task_reader::Draft;

Result<TaskFile> readTaskFile(const yaml::Context& ctx, const TaskReadOptions& options,
                              const YAML::Node& root) {
  PICKPLACE_CHECK(yaml::requireDocument(ctx, root, "task"));
  PICKPLACE_CHECK(ctx.checkKeys(
      root, "",
      {"name", "description", "robot", "robot_tip", "units", "tool", "home", "objects", "obstacles",
       "table", "frames", "poses", "tasks", "program", "motion", "checks", "planning", "io"}));
  Draft draft(ctx, options);
  PICKPLACE_TRY(draft.scale, yaml::readUnits(ctx, root));
  PICKPLACE_TRY(draft.robot, task_reader::readRobot(draft, root));
  if (const YAML::Node motion = root["motion"]) {
    PICKPLACE_CHECK(task_reader::readMotion(draft, motion, "motion", draft.motion));
  }
  PICKPLACE_CHECK(task_reader::readChecks(draft, root));
  PICKPLACE_CHECK(task_reader::readPlanning(draft, root));
  PICKPLACE_CHECK(task_reader::readFrames(draft, root));
  PICKPLACE_CHECK(task_reader::readNamedPoses(draft, root));
  PICKPLACE_CHECK(task_reader::readHome(draft, root));
  PICKPLACE_CHECK(task_reader::readObjects(draft, root));
  PICKPLACE_CHECK(task_reader::readTable(draft, root));
  PICKPLACE_CHECK(task_reader::readObstacles(draft, root));
  if (const YAML::Node tool = root["tool"]; tool && tool.IsMap() && tool["geometry"]) {
    PICKPLACE_TRY(draft.tool_geometry,
                  task_reader::readToolGeometry(draft, tool["geometry"], "tool.geometry"));
  }
  const YAML::Node tasks = root["tasks"];
  const YAML::Node program = root["program"];
  if (tasks && program) {
    return ctx.error(program, "program",
                     "a file holds either tasks or an explicit program, not both");
  }
  if (!tasks && !program) {
    return ctx.error(root, "tasks", "missing: the file needs tasks or an explicit program");
  }
  if (tasks) PICKPLACE_CHECK(task_reader::readTasks(draft, tasks));
  if (program) PICKPLACE_CHECK(task_reader::readProgram(draft, program));

  PICKPLACE_TRY(const IoSettings io, readIoSection(root["io"], ctx));  // formats/task_io.cpp
  return TaskFile{.source = ctx.source(),
                  .robot_name = root["robot"] ? root["robot"].Scalar() : kDefaultRobot,
                  .robot = std::move(*draft.robot),
                  .home = draft.home,
                  .objects = std::move(draft.objects),
                  .table_z = draft.table_z,
                  .frames = std::move(draft.frames),
                  .poses = std::move(draft.poses),
                  .motion = draft.motion,
                  .checks = draft.checks,
                  .planning = draft.planning,
                  .tasks = std::move(draft.tasks),
                  .program = std::move(draft.program),
                  .explicit_program = static_cast<bool>(program),
                  .io = io,
                  .obstacles = std::move(draft.obstacles),
                  .tool_geometry = std::move(draft.tool_geometry)};
}

constexpr const char* kDefaultSource = "<default program>";

}  // namespace

Result<TaskFile> parseTaskYaml(std::string_view text, const std::string& source,
                               const TaskReadOptions& options) {
  const yaml::Context ctx(source);
  PICKPLACE_TRY(const YAML::Node root, yaml::parse(text, ctx));
  try {
    return readTaskFile(ctx, options, root);
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws on a few malformed shapes (e.g. indexing a scalar); keep the position.
    return ctx.error(e.mark, "", e.msg);
  }
}

Result<TaskFile> loadTaskFile(const std::string& path, std::vector<std::string>* warnings) {
  PICKPLACE_TRY(const std::string text, readTextFile(path));
  TaskReadOptions options;
  options.warnings = warnings;
  options.base_dir = std::filesystem::path(path).parent_path().string();
  return parseTaskYaml(text, path, options);
}

std::string_view defaultTaskYaml() {
  // examples/pick_place.yaml, compiled in (CMakeLists.txt: embedded_examples).
  static const std::string_view text = *embedded::find(embedded::exampleFiles(), "pick_place.yaml");
  return text;
}

Result<TaskFile> defaultTask() {
  return parseTaskYaml(defaultTaskYaml(), kDefaultSource);
}

Result<Plan> planTaskText(std::string_view text, const std::string& source,
                          const PlanOptions& options) {
  const bool blank = text.find_first_not_of(" \t\r\n") == std::string_view::npos;
  PICKPLACE_TRY(const TaskFile task, blank ? defaultTask() : parseTaskYaml(text, source));
  return planProgram(task, options);
}

}  // namespace pickplace
