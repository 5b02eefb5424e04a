// The limits side file of a URDF (arm.limits.yaml beside arm.urdf): what a URDF cannot say,
// the acceleration and jerk limits, per joint or for every joint, and velocity overrides.
// Schema: docs/robot-file.md, "URDF".
#include <fmt/format.h>

#include <algorithm>

#include "formats/urdf_reader.hpp"
#include "formats/yaml_values.hpp"

namespace pickplace::urdf_reader {
namespace {

using yaml::child;

/// One {max_velocity, max_acceleration, max_jerk} mapping, in SI (per joint kind).
Result<SideLimits::Joint> readJointLimits(const yaml::Context& ctx, const YAML::Node& node,
                                          const std::string& field, double unit) {
  PICKPLACE_CHECK(ctx.requireMap(node, field));
  PICKPLACE_CHECK(ctx.checkKeys(node, field, {"max_velocity", "max_acceleration", "max_jerk"}));
  SideLimits::Joint limits;
  const std::pair<const char*, double*> keys[] = {{"max_velocity", &limits.max_velocity},
                                                  {"max_acceleration", &limits.max_acceleration},
                                                  {"max_jerk", &limits.max_jerk}};
  for (const auto& [key, target] : keys) {
    const YAML::Node value = node[key];
    if (!value) continue;
    PICKPLACE_TRY(const double number, ctx.number(value, child(field, key)));
    if (!(number > 0)) return ctx.error(value, child(field, key), "must be > 0");
    *target = number * unit;
  }
  return limits;
}

}  // namespace

Result<SideLimits> parseSideLimits(const std::string& text, const std::string& source,
                                   const std::vector<std::string>& chain_joints,
                                   const std::vector<bool>& prismatic) {
  const yaml::Context ctx(source);
  PICKPLACE_TRY(const YAML::Node root, yaml::parse(text, ctx));
  SideLimits side;
  if (!root || root.IsNull()) return side;
  PICKPLACE_CHECK(ctx.requireMap(root, ""));
  PICKPLACE_CHECK(ctx.checkKeys(root, "", {"units", "defaults", "joints"}));
  PICKPLACE_TRY(const yaml::UnitScale scale, yaml::readUnits(ctx, root));
  if (const YAML::Node defaults = root["defaults"]) {
    // Revolute joints in the angle unit; a file with prismatic joints gives them by name.
    PICKPLACE_TRY(side.defaults, readJointLimits(ctx, defaults, "defaults", scale.angle));
    if (side.defaults.max_velocity > 0) {
      return ctx.error(defaults["max_velocity"], "defaults.max_velocity",
                       "velocity comes from the URDF; override it per joint under joints");
    }
  }
  if (const YAML::Node joints = root["joints"]) {
    PICKPLACE_CHECK(ctx.requireMap(joints, "joints"));
    for (const auto& item : joints) {
      const std::string name = item.first.Scalar();
      const std::string field = child("joints", name);
      const auto it = std::find(chain_joints.begin(), chain_joints.end(), name);
      if (it == chain_joints.end()) {
        return ctx.error(
            item.first, field,
            fmt::format("no joint '{}' in the chain (joints: {}){}", name,
                        fmt::join(chain_joints, ", "), yaml::didYouMean(name, chain_joints)));
      }
      const bool slides = prismatic[static_cast<size_t>(it - chain_joints.begin())];
      PICKPLACE_TRY(side.joints[name],
                    readJointLimits(ctx, item.second, field, slides ? scale.length : scale.angle));
    }
  }
  return side;
}

}  // namespace pickplace::urdf_reader
