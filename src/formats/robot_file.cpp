#include "pickplace/formats/robot_file.hpp"

#include <fmt/format.h>

#include "formats/controller_conventions.hpp"
#include "formats/yaml_values.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/embedded_files.hpp"

namespace pickplace {
namespace {

using yaml::child;
using yaml::UnitScale;

constexpr std::string_view kFrameKeys[] = {"xyz", "rpy"};

Result<JointSpec> readJoint(const YAML::Node& node, size_t index, const yaml::Context& ctx,
                            const UnitScale& scale) {
  const std::string field = child("joints", index);
  PICKPLACE_CHECK(ctx.checkKeys(node, field,
                                {"name", "alpha", "a", "d", "offset", "min", "max", "max_velocity",
                                 "max_acceleration", "max_jerk", "link_radius"}));
  JointSpec joint;
  joint.name = fmt::format("j{}", index + 1);
  if (const YAML::Node name = node["name"]) {
    PICKPLACE_TRY(joint.name, ctx.string(name, child(field, "name")));
  }
  struct Field {
    const char* key;
    double* target;
    double factor;
    bool required;
  };
  const Field fields[] = {
      {"alpha", &joint.dh.alpha, scale.angle, true},
      {"a", &joint.dh.a, scale.length, true},
      {"d", &joint.dh.d, scale.length, true},
      {"offset", &joint.dh.theta_offset, scale.angle, false},
      {"min", &joint.limits.min, scale.angle, true},
      {"max", &joint.limits.max, scale.angle, true},
      {"max_velocity", &joint.limits.max_velocity, scale.angle, true},
      {"max_acceleration", &joint.limits.max_acceleration, scale.angle, true},
      {"max_jerk", &joint.limits.max_jerk, scale.angle, true},
      {"link_radius", &joint.link_radius, scale.length, false},
  };
  for (const Field& f : fields) {
    const YAML::Node value = node[f.key];
    if (!value) {
      if (f.required) return ctx.error(node, child(field, f.key), "missing");
      *f.target = 0;
      continue;
    }
    PICKPLACE_TRY(const double number, ctx.number(value, child(field, f.key)));
    *f.target = number * f.factor;
  }
  // Validate here too, so the message carries the line of the offending joint.
  if (joint.limits.min > joint.limits.max) {
    return ctx.error(node["min"], child(field, "min"), "min is greater than max");
  }
  for (const char* key : {"max_velocity", "max_acceleration", "max_jerk"}) {
    double value = 0;
    for (const Field& f : fields) {
      if (std::string_view(f.key) == key) value = *f.target;
    }
    if (!(value > 0)) return ctx.error(node[key], child(field, key), "must be > 0");
  }
  if (node["link_radius"] && !(joint.link_radius > 0)) {
    return ctx.error(node["link_radius"], child(field, "link_radius"), "must be > 0");
  }
  return joint;
}

/// The named poses, each within the joint limits; a default home (every joint at 0) when the
/// file has none, which must be within them too.
Result<std::map<std::string, JointVector>> readPoses(const YAML::Node& root,
                                                     const yaml::Context& ctx,
                                                     const UnitScale& scale,
                                                     const std::vector<JointSpec>& joints,
                                                     const YAML::Node& joint_nodes) {
  std::map<std::string, JointVector> poses;
  if (const YAML::Node node = root["poses"]) {
    PICKPLACE_CHECK(ctx.requireMap(node, "poses"));
    for (const auto& item : node) {
      const std::string name = item.first.Scalar();
      const std::string field = child("poses", name);
      PICKPLACE_TRY(const auto values, ctx.numbers(item.second, field, kDof));
      JointVector q;
      for (int i = 0; i < kDof; ++i) q[i] = values[static_cast<size_t>(i)] * scale.angle;
      for (int i = 0; i < kDof; ++i) {
        const auto index = static_cast<size_t>(i);
        const std::string outside = yaml::outsideLimits(i, joints[index], q[i], scale);
        if (!outside.empty()) {
          return ctx.error(item.second[index], child(field, index),
                           fmt::format("pose {}: {}", name, outside));
        }
      }
      poses[name] = q;
    }
  }
  if (!poses.contains("home")) {
    // Then the limit that leaves 0 out is to blame.
    for (int i = 0; i < kDof; ++i) {
      const auto index = static_cast<size_t>(i);
      const std::string outside = yaml::outsideLimits(i, joints[index], 0.0, scale);
      if (outside.empty()) continue;
      const char* key = joints[index].limits.min > 0 ? "min" : "max";
      return ctx.error(
          joint_nodes[index][key], child(child("joints", index), key),
          fmt::format("pose home (every joint at 0: poses names no home): {}", outside));
    }
    poses["home"] = JointVector::Zero();
  }
  return poses;
}

/// `collision: {ignore: [[1, 3], ...]}`: pairs of links (0 base .. 6) the self-collision check
/// leaves out.
Result<std::vector<std::array<int, 2>>> readCollisionIgnore(const YAML::Node& node,
                                                            const yaml::Context& ctx) {
  PICKPLACE_CHECK(ctx.checkKeys(node, "collision", {"ignore"}));
  std::vector<std::array<int, 2>> pairs;
  const YAML::Node ignore = node["ignore"];
  if (!ignore) return pairs;
  PICKPLACE_CHECK(ctx.requireSequence(ignore, "collision.ignore"));
  for (size_t i = 0; i < ignore.size(); ++i) {
    const std::string field = child("collision.ignore", i);
    PICKPLACE_TRY(const auto links, ctx.numbers(ignore[i], field, 2));
    std::array<int, 2> pair{};
    for (size_t k = 0; k < 2; ++k) {
      if (links[k] < 0 || links[k] > kDof || links[k] != static_cast<int>(links[k])) {
        return ctx.error(
            ignore[i][k], child(field, k),
            fmt::format("expected a link number from 0 (base) to {}, got {:g}", kDof, links[k]));
      }
      pair[k] = static_cast<int>(links[k]);
    }
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace

Result<RobotModel> parseRobotYaml(std::string_view text, const std::string& source) {
  const yaml::Context ctx(source);
  PICKPLACE_TRY(const YAML::Node root, yaml::parse(text, ctx));
  PICKPLACE_CHECK(yaml::requireDocument(ctx, root, "robot"));
  PICKPLACE_CHECK(ctx.checkKeys(root, "",
                                {"name", "units", "convention", "joints", "base", "tool", "poses",
                                 "description", "controllers", "collision"}));
  PICKPLACE_TRY(const UnitScale scale, yaml::readUnits(ctx, root));

  RobotSpec spec;
  PICKPLACE_TRY(const YAML::Node name, ctx.require(root, "name", "name"));
  PICKPLACE_TRY(spec.name, ctx.string(name, "name"));

  PICKPLACE_TRY(const YAML::Node convention_node, ctx.require(root, "convention", "convention"));
  PICKPLACE_TRY(const std::string convention, ctx.string(convention_node, "convention"));
  if (convention == "modified" || convention == "craig") {
    spec.convention = DhConvention::Modified;
  } else if (convention == "standard") {
    spec.convention = DhConvention::Standard;
  } else {
    return ctx.error(convention_node, "convention",
                     fmt::format("'{}' is not 'modified' or 'standard'", convention));
  }

  PICKPLACE_TRY(const YAML::Node joints, ctx.require(root, "joints", "joints"));
  PICKPLACE_CHECK(ctx.requireSequence(joints, "joints"));
  for (size_t i = 0; i < joints.size(); ++i) {
    PICKPLACE_TRY(JointSpec joint, readJoint(joints[i], i, ctx, scale));
    spec.joints.push_back(std::move(joint));
  }
  if (joints.size() != static_cast<size_t>(kDof)) {
    return ctx.error(joints, "joints",
                     fmt::format("expected {} joints, got {}", kDof, joints.size()));
  }
  if (const YAML::Node base = root["base"]) {
    PICKPLACE_TRY(spec.X_WB, yaml::readXyzRpy(ctx, base, "base", scale, {.keys = kFrameKeys}));
  }
  if (const YAML::Node tool = root["tool"]) {
    PICKPLACE_TRY(spec.X_FT, yaml::readXyzRpy(ctx, tool, "tool", scale, {.keys = kFrameKeys}));
  }
  PICKPLACE_TRY(spec.named_poses, readPoses(root, ctx, scale, spec.joints, joints));
  if (const YAML::Node controllers = root["controllers"]) {  // formats/controller_conventions.cpp
    PICKPLACE_TRY(spec.controllers,
                  readControllerConventions(controllers, ctx, scale.angle,
                                            [&](const YAML::Node& node, std::string_view field) {
                                              return yaml::readXyzRpy(ctx, node, std::string(field),
                                                                      scale, {.keys = kFrameKeys});
                                            }));
  }
  if (const YAML::Node collision = root["collision"]) {
    PICKPLACE_TRY(spec.collision_ignore, readCollisionIgnore(collision, ctx));
  }
  // The reader has checked everything RobotModel checks, each at its line; this is the net.
  auto model = RobotModel::create(std::move(spec));
  if (!model) return ctx.error(root, "", model.error().message);
  return model;
}

Result<RobotModel> loadRobotFile(const std::string& path) {
  PICKPLACE_TRY(const std::string text, readTextFile(path));
  return parseRobotYaml(text, path);
}

std::vector<std::string> builtinRobotNames() {
  std::vector<std::string> names;
  for (const auto& file : embedded::robotFiles()) {
    std::string_view path = file.path;
    if (path.ends_with(".yaml")) names.emplace_back(path.substr(0, path.size() - 5));
  }
  return names;
}

Result<std::string> builtinRobotYaml(const std::string& name) {
  if (auto text = embedded::find(embedded::robotFiles(), name + ".yaml")) return std::string(*text);
  return fail(fmt::format("unknown robot '{}' (built-in robots: {})", name,
                          fmt::join(builtinRobotNames(), ", ")));
}

bool namesRobotFile(std::string_view name_or_file) {
  return name_or_file.find('/') != std::string_view::npos || name_or_file.ends_with(".yaml") ||
         name_or_file.ends_with(".yml");
}

Result<RobotModel> loadRobot(const std::string& name_or_file) {
  if (namesRobotFile(name_or_file)) return loadRobotFile(name_or_file);
  PICKPLACE_TRY(const std::string text, builtinRobotYaml(name_or_file));
  return parseRobotYaml(text, "robots/" + name_or_file + ".yaml");
}

}  // namespace pickplace
