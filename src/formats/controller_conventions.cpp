#include "formats/controller_conventions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "pickplace/formats/export.hpp"

namespace pickplace {
namespace {

using yaml::child;

Result<ControllerConvention> readConvention(const YAML::Node& node, const std::string& field,
                                            const yaml::Context& ctx, double angle_scale,
                                            const FrameReader& read_frame) {
  PICKPLACE_CHECK(ctx.checkKeys(
      node, field, {"joint_zero", "joint_sign", "base", "flange", "joint_names", "source"}));
  ControllerConvention c;
  if (const YAML::Node zero = node["joint_zero"]) {
    PICKPLACE_TRY(const auto values, ctx.numbers(zero, child(field, "joint_zero"), kDof));
    for (int i = 0; i < kDof; ++i) c.zero[i] = values[static_cast<size_t>(i)] * angle_scale;
  }
  if (const YAML::Node sign = node["joint_sign"]) {
    const std::string sfield = child(field, "joint_sign");
    PICKPLACE_TRY(const auto values, ctx.numbers(sign, sfield, kDof));
    for (size_t i = 0; i < values.size(); ++i) {
      if (values[i] != 1 && values[i] != -1) {
        return ctx.error(sign[i], child(sfield, i),
                         fmt::format("a joint sign is 1 or -1, got {}", sign[i].Scalar()));
      }
      c.sign[i] = static_cast<int>(values[i]);
    }
  }
  if (const YAML::Node base = node["base"]) {
    PICKPLACE_TRY(c.X_BC, read_frame(base, child(field, "base")));
  }
  if (const YAML::Node flange = node["flange"]) {
    PICKPLACE_TRY(c.X_FE, read_frame(flange, child(field, "flange")));
  }
  if (const YAML::Node names = node["joint_names"]) {
    const std::string nfield = child(field, "joint_names");
    PICKPLACE_CHECK(ctx.requireSequence(names, nfield));
    if (names.size() != static_cast<size_t>(kDof)) {
      return ctx.error(names, nfield, fmt::format("expected {} names, got {}", kDof, names.size()));
    }
    std::set<std::string> seen;
    for (size_t i = 0; i < names.size(); ++i) {
      PICKPLACE_TRY(std::string name, ctx.string(names[i], child(nfield, i)));
      if (name.empty()) return ctx.error(names[i], child(nfield, i), "the name is empty");
      if (!seen.insert(name).second) {
        return ctx.error(names[i], child(nfield, i), fmt::format("'{}' is named twice", name));
      }
      c.joint_names.push_back(std::move(name));
    }
  }
  if (const YAML::Node source = node["source"]) {
    PICKPLACE_TRY(c.source, ctx.string(source, child(field, "source")));
  }
  return c;
}

}  // namespace

Result<ControllerConventions> readControllerConventions(const YAML::Node& node,
                                                        const yaml::Context& ctx,
                                                        double angle_scale,
                                                        const FrameReader& read_frame) {
  PICKPLACE_CHECK(ctx.requireMap(node, "controllers"));
  ControllerConventions out;
  for (const auto& item : node) {
    const std::string format = item.first.Scalar();
    const std::string field = child("controllers", format);
    if (!parseExportFormat(format)) {
      const std::string near = yaml::suggest(
          format, std::vector<std::string>(kExportFormatNames.begin(), kExportFormatNames.end()));
      return ctx.error(item.first, field,
                       fmt::format("'{}' is not an export format ({}){}", format,
                                   fmt::join(kExportFormatNames, ", "),
                                   near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    PICKPLACE_TRY(out[format], readConvention(item.second, field, ctx, angle_scale, read_frame));
  }
  return out;
}

}  // namespace pickplace
