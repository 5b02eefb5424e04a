#include "pickplace/formats/robot_file.hpp"

#include <fmt/format.h>

#include "formats/controller_conventions.hpp"
#include "formats/yaml_util.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/embedded_files.hpp"

namespace pickplace {
namespace {

using yaml::child;

struct UnitScale {
  double length = 1e-3;
  double angle = kDegToRad;
};

Result<UnitScale> readUnits(const YAML::Node& root, const yaml::Context& ctx) {
  UnitScale scale;
  const YAML::Node units = root["units"];
  if (!units) return scale;
  if (auto ok = ctx.checkKeys(units, "units", {"length", "angle"}); !ok)
    return tl::unexpected(ok.error());
  if (units["length"]) {
    auto text = ctx.string(units["length"], "units.length");
    if (!text) return tl::unexpected(text.error());
    auto unit = parseLengthUnit(*text);
    if (!unit)
      return ctx.error(units["length"], "units.length", fmt::format("'{}' is not mm or m", *text));
    scale.length = toSi(*unit);
  }
  if (units["angle"]) {
    auto text = ctx.string(units["angle"], "units.angle");
    if (!text) return tl::unexpected(text.error());
    auto unit = parseAngleUnit(*text);
    if (!unit)
      return ctx.error(units["angle"], "units.angle", fmt::format("'{}' is not deg or rad", *text));
    scale.angle = toSi(*unit);
  }
  return scale;
}

Result<Pose> readFrame(const YAML::Node& node, std::string_view field, const yaml::Context& ctx,
                       const UnitScale& scale) {
  if (auto ok = ctx.checkKeys(node, field, {"xyz", "rpy"}); !ok) return tl::unexpected(ok.error());
  Vector3 xyz = Vector3::Zero();
  Rpy rpy;
  if (node["xyz"]) {
    auto v = ctx.numbers(node["xyz"], child(field, "xyz"), 3);
    if (!v) return tl::unexpected(v.error());
    xyz = Vector3((*v)[0], (*v)[1], (*v)[2]) * scale.length;
  }
  if (node["rpy"]) {
    auto v = ctx.numbers(node["rpy"], child(field, "rpy"), 3);
    if (!v) return tl::unexpected(v.error());
    rpy = {(*v)[0] * scale.angle, (*v)[1] * scale.angle, (*v)[2] * scale.angle};
  }
  return poseFromXyzRpy(xyz, rpy);
}

Result<JointSpec> readJoint(const YAML::Node& node, size_t index, const yaml::Context& ctx,
                            const UnitScale& scale) {
  const std::string field = child("joints", index);
  if (auto ok = ctx.checkKeys(node, field,
                              {"name", "alpha", "a", "d", "offset", "min", "max", "max_velocity",
                               "max_acceleration", "max_jerk", "link_radius"});
      !ok) {
    return tl::unexpected(ok.error());
  }
  JointSpec joint;
  joint.name = fmt::format("j{}", index + 1);
  if (node["name"]) {
    auto name = ctx.string(node["name"], child(field, "name"));
    if (!name) return tl::unexpected(name.error());
    joint.name = *name;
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
    auto number = ctx.number(value, child(field, f.key));
    if (!number) return tl::unexpected(number.error());
    *f.target = *number * f.factor;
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

}  // namespace

Result<RobotModel> parseRobotYaml(std::string_view text, const std::string& source) {
  const yaml::Context ctx(source);
  auto parsed = yaml::parse(text, ctx);
  if (!parsed) return tl::unexpected(parsed.error());
  const YAML::Node root = *parsed;
  if (auto ok = ctx.checkKeys(root, "",
                              {"name", "units", "convention", "joints", "base", "tool", "poses",
                               "description", "controllers"});
      !ok) {
    return tl::unexpected(ok.error());
  }
  auto scale = readUnits(root, ctx);
  if (!scale) return tl::unexpected(scale.error());

  RobotSpec spec;
  auto name = ctx.string(root["name"], "name");
  if (!name) return tl::unexpected(name.error());
  spec.name = *name;

  auto convention = ctx.string(root["convention"], "convention");
  if (!convention) return tl::unexpected(convention.error());
  if (*convention == "modified" || *convention == "craig") {
    spec.convention = DhConvention::Modified;
  } else if (*convention == "standard") {
    spec.convention = DhConvention::Standard;
  } else {
    return ctx.error(root["convention"], "convention",
                     fmt::format("'{}' is not 'modified' or 'standard'", *convention));
  }

  const YAML::Node joints = root["joints"];
  if (!joints) return ctx.error(root, "joints", "missing");
  if (auto ok = ctx.requireSequence(joints, "joints"); !ok) return tl::unexpected(ok.error());
  for (size_t i = 0; i < joints.size(); ++i) {
    auto joint = readJoint(joints[i], i, ctx, *scale);
    if (!joint) return tl::unexpected(joint.error());
    spec.joints.push_back(*joint);
  }
  if (joints.size() != static_cast<size_t>(kDof)) {
    return ctx.error(joints, "joints",
                     fmt::format("expected {} joints, got {}", kDof, joints.size()));
  }
  if (root["base"]) {
    auto X = readFrame(root["base"], "base", ctx, *scale);
    if (!X) return tl::unexpected(X.error());
    spec.X_WB = *X;
  }
  if (root["tool"]) {
    auto X = readFrame(root["tool"], "tool", ctx, *scale);
    if (!X) return tl::unexpected(X.error());
    spec.X_FT = *X;
  }
  if (const YAML::Node poses = root["poses"]) {
    if (auto ok = ctx.requireMap(poses, "poses"); !ok) return tl::unexpected(ok.error());
    for (const auto& item : poses) {
      const std::string pose_name = item.first.Scalar();
      auto values = ctx.numbers(item.second, child("poses", pose_name), kDof);
      if (!values) return tl::unexpected(values.error());
      JointVector q;
      for (int i = 0; i < kDof; ++i) q[i] = (*values)[static_cast<size_t>(i)] * scale->angle;
      spec.named_poses[pose_name] = q;
    }
  }
  if (const YAML::Node controllers = root["controllers"]) {  // formats/controller_conventions.cpp
    PICKPLACE_TRY(spec.controllers,
                  readControllerConventions(controllers, ctx, scale->angle,
                                            [&](const YAML::Node& node, std::string_view field) {
                                              return readFrame(node, field, ctx, *scale);
                                            }));
  }
  auto model = RobotModel::create(std::move(spec));
  if (!model) return fail(fmt::format("{}: {}", source, model.error().message));
  return model;
}

Result<RobotModel> loadRobotFile(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return tl::unexpected(text.error());
  return parseRobotYaml(*text, path);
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

Result<RobotModel> loadRobot(const std::string& name_or_file) {
  const bool is_file = name_or_file.find('/') != std::string::npos ||
                       name_or_file.ends_with(".yaml") || name_or_file.ends_with(".yml");
  if (is_file) return loadRobotFile(name_or_file);
  auto text = builtinRobotYaml(name_or_file);
  if (!text) return tl::unexpected(text.error());
  return parseRobotYaml(*text, "robots/" + name_or_file + ".yaml");
}

}  // namespace pickplace
