#include "formats/yaml_values.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/text.hpp"
#include "pickplace/kinematics/ik.hpp"

namespace pickplace::yaml {

Result<void> requireDocument(const Context& ctx, const YAML::Node& root, std::string_view kind) {
  if (root && !root.IsNull()) return {};
  const YAML::Mark first_line;  // line 0, column 0
  return ctx.error(root && !root.Mark().is_null() ? root.Mark() : first_line, "",
                   fmt::format("the {} file is empty", kind));
}

Result<UnitScale> readUnits(const Context& ctx, const YAML::Node& root) {
  UnitScale scale;
  const YAML::Node units = root["units"];
  if (!units) return scale;
  PICKPLACE_CHECK(ctx.checkKeys(units, "units", {"length", "angle"}));
  if (const YAML::Node length = units["length"]) {
    PICKPLACE_TRY(const std::string text, ctx.string(length, "units.length"));
    const auto unit = parseLengthUnit(text);
    if (!unit)
      return ctx.error(length, "units.length",
                       fmt::format("'{}' is not mm or m", quoteInput(text)));
    scale.length = toSi(*unit);
  }
  if (const YAML::Node angle = units["angle"]) {
    PICKPLACE_TRY(const std::string text, ctx.string(angle, "units.angle"));
    const auto unit = parseAngleUnit(text);
    if (!unit)
      return ctx.error(angle, "units.angle",
                       fmt::format("'{}' is not deg or rad", quoteInput(text)));
    scale.angle = toSi(*unit);
  }
  return scale;
}

Result<Pose> readXyzRpy(const Context& ctx, const YAML::Node& node, const std::string& field,
                        const UnitScale& scale, const PoseForm& form) {
  PICKPLACE_CHECK(ctx.checkKeys(node, field, form.keys));
  Vector3 xyz = Vector3::Zero();
  if (form.xyz_required && !node["xyz"]) return ctx.error(node, child(field, "xyz"), "missing");
  if (const YAML::Node value = node["xyz"]) {
    PICKPLACE_TRY(const auto v, ctx.numbers(value, child(field, "xyz"), 3));
    xyz = Vector3(v[0], v[1], v[2]) * scale.length;
    // A place, a frame or a tool beyond the IK's reach of valid poses is a slip, said here at
    // its line rather than as an unsolvable pose later.
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::abs(v[i] * scale.length) > kMaxPoseDistance) {
        return ctx.error(value, child(field, "xyz"),
                         fmt::format("{:g} {} is more than {:g} m from the origin", v[i],
                                     scale.length == 1.0 ? "m" : "mm", kMaxPoseDistance));
      }
    }
  }
  Rpy rpy = form.default_rpy;
  if (const YAML::Node value = node["rpy"]) {
    PICKPLACE_TRY(const auto v, ctx.numbers(value, child(field, "rpy"), 3));
    rpy = {v[0] * scale.angle, v[1] * scale.angle, v[2] * scale.angle};
  }
  return poseFromXyzRpy(xyz, rpy);
}

std::string outsideLimits(int index, const JointSpec& joint, double q, const UnitScale& scale) {
  const JointLimits& limits = joint.limits;
  if (!(q < limits.min - 1e-12 || q > limits.max + 1e-12)) return "";
  const double unit = scale.angle;
  const char* name = scale.angleName();
  return fmt::format("joint {} ({}) at {:g} {} is outside its limits [{:g}, {:g}] {}", index + 1,
                     joint.name, q / unit, name, limits.min / unit, limits.max / unit, name);
}

}  // namespace pickplace::yaml
