// The robot of a task file: `robot` (a built-in robot or a robot file, relative to the task
// file's folder; `robot_tip` for a URDF's tip link) and `tool`, the TCP on its flange.
#include <fmt/format.h>

#include <filesystem>

#include "formats/task_reader.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/formats/urdf_file.hpp"

namespace pickplace::task_reader {

Result<RobotModel> readRobot(const Draft& draft, const YAML::Node& root) {
  const yaml::Context& ctx = draft.ctx;
  std::string name = kDefaultRobot;
  const YAML::Node node = root["robot"];
  if (node) {
    PICKPLACE_TRY(name, ctx.string(node, "robot"));
  }
  RobotLoadOptions load;  // robot_tip: the tip link of a URDF robot (docs/urdf.md)
  load.warnings = draft.options.warnings;
  if (const YAML::Node tip = root["robot_tip"]) {
    PICKPLACE_TRY(load.tip, ctx.string(tip, "robot_tip"));
    if (!namesUrdfFile(name)) {
      return ctx.error(tip, "robot_tip", "applies to a URDF robot only (robot: FILE.urdf)");
    }
  }
  std::string path = name;
  if (namesRobotFile(name) && !draft.options.base_dir.empty() &&
      std::filesystem::path(name).is_relative()) {
    path = (std::filesystem::path(draft.options.base_dir) / name).string();
  }
  if (!draft.options.robot_lookup && draft.options.opens_no_files && namesRobotFile(name)) {
    return ctx.error(node, "robot",
                     "names a robot file, and this reader opens no files (the studio): use a "
                     "built-in robot");
  }
  // A lookup (the studio's) is asked by the very value read here, and opens no file.
  auto model =
      draft.options.robot_lookup ? draft.options.robot_lookup(name) : loadRobot(path, load);
  if (!model && draft.options.robot_lookup) {
    return ctx.error(node, "robot", model.error().message);
  }
  if (!model) {
    std::string reason = model.error().message;
    if (!namesRobotFile(name)) reason += yaml::didYouMean(name, builtinRobotNames());
    auto error = ctx.error(node, "robot", reason);
    error.value().kind = model.error().kind;  // a robot file that cannot be read stays io
    return error;
  }
  Pose X_FT = model->toolFrame();
  if (const YAML::Node tool = root["tool"]) {
    static constexpr std::string_view kKeys[] = {"xyz", "rpy", "geometry"};  // task_read_obstacles
    PICKPLACE_TRY(X_FT, yaml::readXyzRpy(ctx, tool, "tool", draft.scale, {.keys = kKeys}));
  }
  auto with_tool = model->withFrames(model->baseFrame(), X_FT);
  if (!with_tool) return ctx.error(root["tool"], "tool", with_tool.error().message);
  return with_tool;
}

}  // namespace pickplace::task_reader
