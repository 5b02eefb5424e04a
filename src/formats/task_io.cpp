#include "formats/task_io.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pickplace {
namespace {

/// A digital output number: a whole number in [0, kMaxOutputNumber]; null: not given.
Result<std::optional<int>> readOutput(const YAML::Node& node, const std::string& field,
                                      const yaml::Context& ctx) {
  if (!node || node.IsNull()) return std::optional<int>{};
  PICKPLACE_TRY(const double value, ctx.number(node, field));
  if (value != std::floor(value) || value < 0 || value > kMaxOutputNumber) {
    return ctx.error(node, field,
                     fmt::format("expected a digital output number from 0 to {}, got {}",
                                 kMaxOutputNumber, node.Scalar()));
  }
  return std::optional<int>{static_cast<int>(value)};
}

}  // namespace

Result<IoSettings> readIoSection(const YAML::Node& node, const yaml::Context& ctx) {
  IoSettings io;
  if (!node || node.IsNull()) return io;
  PICKPLACE_CHECK(ctx.checkKeys(node, "io", {"gripper_close", "gripper_open"}));
  PICKPLACE_TRY(io.gripper_close, readOutput(node["gripper_close"], "io.gripper_close", ctx));
  PICKPLACE_TRY(io.gripper_open, readOutput(node["gripper_open"], "io.gripper_open", ctx));
  if (io.gripper_open && !io.gripper_close) {
    // The default close output differs between controllers: a pair is given as a pair.
    return ctx.error(node["gripper_open"], "io.gripper_open",
                     "needs io.gripper_close as well (the output that closes the gripper)");
  }
  if (io.gripper_open && io.gripper_open == io.gripper_close) {
    return ctx.error(node["gripper_open"], "io.gripper_open",
                     fmt::format("output {} is gripper_close already; a double-acting gripper "
                                 "needs two outputs",
                                 *io.gripper_open));
  }
  return io;
}

}  // namespace pickplace
