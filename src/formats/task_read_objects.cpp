// The objects of a task file (boxes with a grasp frame; a pattern makes a numbered grid of
// them) and the table top under them.
#include <fmt/format.h>
#include <algorithm>
#include <cctype>

#include <cmath>

#include "formats/task_reader.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/formats/document_limits.hpp"

namespace pickplace::task_reader {
namespace {

Result<int> readCount(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const double value, draft.ctx.number(node, field));
  if (value < 1 || value > 1000 || std::floor(value) != value) {
    return draft.ctx.error(node, field,
                           fmt::format("expected a whole number from 1 to 1000, got {:g}", value));
  }
  return static_cast<int>(value);
}

/// Object names: each once, never "home" (the named pose) or empty.
class ObjectNames {
 public:
  explicit ObjectNames(const yaml::Context& ctx) : ctx_(ctx) {}

  Result<void> add(const std::string& name, const YAML::Node& node, const std::string& field) {
    if (name == "home" || name.empty()) {
      return ctx_.error(node, field, fmt::format("'{}' cannot name an object", quoteInput(name)));
    }
    if (const auto it = seen_.find(name); it != seen_.end()) {
      return ctx_.error(node, field,
                        fmt::format("a second object named '{}' (the first is at line {})", name,
                                    it->second.Mark().line + 1));
    }
    seen_[name] = node;
    return {};
  }

 private:
  const yaml::Context& ctx_;
  std::map<std::string, YAML::Node> seen_;
};

/// The members of a pattern, numbered in the order they are picked: the top layer first.
Result<void> addPatternMembers(Draft& draft, ObjectNames& names, const ObjectSpec& object,
                               const ReadPose& at, const Pattern& pattern,
                               const YAML::Node& name_node, const std::string& name_field) {
  if (draft.objects.size() + static_cast<std::size_t>(pattern.count()) > kMaxTaskObjects) {
    return draft.ctx.error(name_node, name_field,
                           fmt::format("{} more objects make more than the {} a task file may "
                                       "have",
                                       pattern.count(), kMaxTaskObjects));
  }
  const Pose X_FG = at.X_WF.inverse() * at.X_W;
  std::vector<std::string> members;
  for (int layer = pattern.layers - 1; layer >= 0; --layer) {
    for (int row = 0; row < pattern.rows; ++row) {
      for (int column = 0; column < pattern.columns; ++column) {
        ObjectSpec member = object;
        member.name = fmt::format("{}{}", object.name, members.size() + 1);
        member.group = object.name;
        PICKPLACE_CHECK(names.add(member.name, name_node, name_field));
        Pose X_slot = Pose::Identity();
        X_slot.translation() = pattern.offset(row, column, layer);
        member.X_WG = at.X_WF * X_slot * X_FG;
        members.push_back(member.name);
        draft.objects.push_back(member);
      }
    }
  }
  draft.groups[object.name] = members;
  return {};
}

}  // namespace

Result<Pattern> readPattern(const Draft& draft, const YAML::Node& node, const std::string& field) {
  const yaml::Context& ctx = draft.ctx;
  PICKPLACE_CHECK(ctx.checkKeys(node, field, {"rows", "columns", "layers", "pitch"}));
  Pattern pattern;
  int* counts[] = {&pattern.rows, &pattern.columns, &pattern.layers};
  const char* keys[] = {"rows", "columns", "layers"};
  for (size_t i = 0; i < 3; ++i) {
    if (const YAML::Node count = node[keys[i]]) {
      PICKPLACE_TRY(*counts[i], readCount(draft, count, child(field, keys[i])));
    }
  }
  // Each count is at most 1000; their product is capped too (1000 x 1000 x 1000 would be a
  // billion objects).
  if (static_cast<std::size_t>(pattern.count()) > kMaxTaskObjects) {
    return ctx.error(
        node, field,
        fmt::format("{} x {} x {} = {} places, more than the {} a pattern may have", pattern.rows,
                    pattern.columns, pattern.layers, pattern.count(), kMaxTaskObjects));
  }
  const YAML::Node pitch = node["pitch"];
  const std::string pfield = child(field, "pitch");
  if (!pitch) {
    if (pattern.count() > 1) return ctx.error(node, pfield, "missing");
    return pattern;
  }
  PICKPLACE_TRY(const auto values, ctx.numbers(pitch, pfield, -1));
  if (values.size() != 2 && values.size() != 3) {
    return ctx.error(pitch, pfield,
                     fmt::format("expected [x, y] or [x, y, z], got {} numbers", values.size()));
  }
  if (values.size() == 2 && pattern.layers > 1) {
    return ctx.error(pitch, pfield,
                     "several layers need a third pitch, the layer height: [x, y, z]");
  }
  pattern.pitch =
      Vector3(values[0], values[1], values.size() == 3 ? values[2] : 0.0) * draft.scale.length;
  const double pitches[] = {pattern.pitch.x(), pattern.pitch.y(), pattern.pitch.z()};
  for (size_t i = 0; i < 3; ++i) {
    if (*counts[i] > 1 && pitches[i] == 0) {
      return ctx.error(pitch, pfield,
                       fmt::format("{} {} need a pitch other than 0", *counts[i], keys[i]));
    }
  }
  return pattern;
}

/// `color:` is how the studio draws the object (the planner does not read it): "#rgb",
/// "#rrggbb" or a CSS colour name (letters only).
Result<void> checkColor(const yaml::Context& ctx, const YAML::Node& node,
                        const std::string& field) {
  if (!node) return {};
  PICKPLACE_TRY(const std::string text, ctx.string(node, field));
  const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
  const auto letter = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  const bool is_hex = (text.size() == 4 || text.size() == 7) && text[0] == '#' &&
                      std::all_of(text.begin() + 1, text.end(), hex);
  const bool is_name =
      !text.empty() && text.size() <= 24 && std::all_of(text.begin(), text.end(), letter);
  if (is_hex || is_name) return {};
  return ctx.error(
      node, field,
      fmt::format("'{}' is not a colour: \"#rrggbb\", \"#rgb\" or a name (red)", text));
}

Result<void> readObjects(Draft& draft, const YAML::Node& root) {
  const yaml::Context& ctx = draft.ctx;
  const YAML::Node objects = root["objects"];
  if (!objects) return {};
  PICKPLACE_CHECK(ctx.requireSequence(objects, "objects"));
  ObjectNames names(ctx);
  for (size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node& node = objects[i];
    const std::string field = child("objects", i);
    PICKPLACE_CHECK(ctx.checkKeys(node, field, {"name", "size", "at", "pattern", "color"}));
    PICKPLACE_CHECK(checkColor(ctx, node["color"], child(field, "color")));
    const std::string name_field = child(field, "name");
    PICKPLACE_TRY(const YAML::Node name_node, ctx.require(node, "name", name_field));
    PICKPLACE_TRY(const std::string name, ctx.string(name_node, name_field));
    PICKPLACE_CHECK(names.add(name, name_node, name_field));
    const std::string size_field = child(field, "size");
    PICKPLACE_TRY(const YAML::Node size_node, ctx.require(node, "size", size_field));
    PICKPLACE_TRY(const auto size, ctx.numbers(size_node, size_field, 3));
    for (size_t k = 0; k < 3; ++k) {
      if (!(size[k] > 0)) {
        return ctx.error(size_node[k], child(size_field, k),
                         fmt::format("must be > 0, got {:g}", size[k]));
      }
    }
    const std::string at_field = child(field, "at");
    PICKPLACE_TRY(const YAML::Node at_node, ctx.require(node, "at", at_field));
    PICKPLACE_TRY(const ReadPose at, readCartesian(draft, at_node, at_field, false));
    ObjectSpec object;
    object.name = name;
    object.size = Vector3(size[0], size[1], size[2]) * draft.scale.length;
    const YAML::Node pattern_node = node["pattern"];
    if (!pattern_node) {
      object.X_WG = at.X_W;
      draft.objects.push_back(object);
      continue;
    }
    PICKPLACE_TRY(const Pattern pattern, readPattern(draft, pattern_node, child(field, "pattern")));
    PICKPLACE_CHECK(addPatternMembers(draft, names, object, at, pattern, name_node, name_field));
  }
  return {};
}

Result<void> readTable(Draft& draft, const YAML::Node& root) {
  if (const YAML::Node table = root["table"]) {
    PICKPLACE_CHECK(draft.ctx.checkKeys(table, "table", {"z"}));
    PICKPLACE_TRY(const YAML::Node z_node, draft.ctx.require(table, "z", "table.z"));
    PICKPLACE_TRY(const double z, draft.ctx.number(z_node, "table.z"));
    draft.table_z = z * draft.scale.length;
    return {};
  }
  // By default the table lies at the bottom of the lowest object.
  for (const auto& object : draft.objects) {
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3 p_G((corner & 1 ? 0.5 : -0.5) * object.size.x(),
                        (corner & 2 ? 0.5 : -0.5) * object.size.y(),
                        corner & 4 ? object.size.z() : 0.0);
      const double z = (object.X_WG * p_G).z();
      if (!draft.table_z || z < *draft.table_z) draft.table_z = z;
    }
  }
  return {};
}

Result<void> requireObject(const Draft& draft, const YAML::Node& node, const std::string& field,
                           const std::string& name) {
  for (const auto& object : draft.objects) {
    if (object.name == name) return {};
  }
  std::vector<std::string> names;
  for (const auto& object : draft.objects) names.push_back(object.name);
  for (const auto& [group, members] : draft.groups) names.push_back(group);
  if (names.empty()) {
    return draft.ctx.error(
        node, field, fmt::format("no object '{}': the file defines no objects", quoteInput(name)));
  }
  return draft.ctx.error(
      node, field,
      fmt::format("no object '{}'{}", quoteInput(name), yaml::didYouMean(name, names)));
}

}  // namespace pickplace::task_reader
