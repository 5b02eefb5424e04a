// The task form: `tasks`, each a pick and a place with its approach distances, via poses and
// motion; a place is a pose, a pallet pattern of poses (task_pallet.cpp) or on another object.
#include <fmt/format.h>

#include "formats/task_reader.hpp"

namespace pickplace::task_reader {
namespace {

/// An object name, a pattern's name (all its objects) or a list of them.
Result<std::vector<std::string>> readPicks(const Draft& draft, const YAML::Node& node,
                                           const std::string& field) {
  std::vector<std::string> picks;
  auto add = [&](const YAML::Node& item, const std::string& item_field) -> Result<void> {
    PICKPLACE_TRY(const std::string name, draft.ctx.string(item, item_field));
    if (const auto it = draft.groups.find(name); it != draft.groups.end()) {
      picks.insert(picks.end(), it->second.begin(), it->second.end());
      return {};
    }
    PICKPLACE_CHECK(requireObject(draft, item, item_field, name));
    picks.push_back(name);
    return {};
  };
  if (node.IsSequence()) {
    if (node.size() == 0) return draft.ctx.error(node, field, "names no object");
    for (size_t i = 0; i < node.size(); ++i) PICKPLACE_CHECK(add(node[i], child(field, i)));
  } else {
    PICKPLACE_CHECK(add(node, field));
  }
  return picks;
}

/// `approach`: one distance for both sides, or {pick, place}.
Result<void> readApproach(const Draft& draft, const YAML::Node& approach, const std::string& field,
                          PickPlaceTask& task) {
  auto distance = [&](const YAML::Node& value, const std::string& vfield) -> Result<double> {
    PICKPLACE_TRY(const double d, draft.ctx.number(value, vfield));
    if (d < 0) return draft.ctx.error(value, vfield, fmt::format("must be >= 0, got {:g}", d));
    return d * draft.scale.length;
  };
  if (!approach.IsMap()) {
    PICKPLACE_TRY(task.approach_pick, distance(approach, field));
    task.approach_place = task.approach_pick;
    return {};
  }
  PICKPLACE_CHECK(draft.ctx.checkKeys(approach, field, {"pick", "place"}));
  if (const YAML::Node pick = approach["pick"]) {
    PICKPLACE_TRY(task.approach_pick, distance(pick, child(field, "pick")));
  }
  if (const YAML::Node place = approach["place"]) {
    PICKPLACE_TRY(task.approach_place, distance(place, child(field, "place")));
  }
  return {};
}

/// `via`: one target or a list of them.
Result<void> readVia(const Draft& draft, const YAML::Node& via, const std::string& field,
                     PickPlaceTask& task) {
  if (via.IsScalar()) {
    PICKPLACE_TRY(const Target target, readTarget(draft, via, field));
    task.via.push_back(target);
    return {};
  }
  PICKPLACE_CHECK(draft.ctx.requireSequence(via, field));
  for (size_t i = 0; i < via.size(); ++i) {
    PICKPLACE_TRY(const Target target, readTarget(draft, via[i], child(field, i)));
    task.via.push_back(target);
  }
  return {};
}

/// A task's `motion`: {joint, linear} over the file's.
Result<void> readTaskMotion(const Draft& draft, const YAML::Node& motion, const std::string& field,
                            PickPlaceTask& task) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(motion, field, {"joint", "linear"}));
  if (const YAML::Node joint = motion["joint"]) {
    PICKPLACE_CHECK(readJointMotion(draft, joint, child(field, "joint"), task.joint));
  }
  if (const YAML::Node linear = motion["linear"]) {
    PICKPLACE_CHECK(readLinearMotion(draft, linear, child(field, "linear"), task.linear));
  }
  return {};
}

/// place: {on: OBJECT, xyz, rpy}: one object on top of another, where that one is when the task
/// runs; xyz and rpy move it on the top face.
Result<PickPlaceTask> readPlaceOn(const Draft& draft, const YAML::Node& node,
                                  const std::string& field, const std::vector<std::string>& picks,
                                  PickPlaceTask task) {
  const yaml::Context& ctx = draft.ctx;
  const YAML::Node place = node["place"];
  const std::string pfield = child(field, "place");
  static constexpr std::string_view kKeys[] = {"on", "xyz", "rpy"};
  PICKPLACE_CHECK(ctx.checkKeys(place, pfield, kKeys));
  if (node["pallet"]) {
    return ctx.error(node["pallet"], child(field, "pallet"),
                     "a pallet pattern and place.on exclude each other");
  }
  const std::string on_field = child(pfield, "on");
  PICKPLACE_TRY(const std::string support, ctx.string(place["on"], on_field));
  PICKPLACE_CHECK(requireObject(draft, place["on"], on_field, support));
  PICKPLACE_TRY(const Pose X_offset,
                yaml::readXyzRpy(ctx, place, pfield, draft.scale, {.keys = kKeys}));
  if (picks.size() != 1) {
    return ctx.error(
        node["pick"], child(field, "pick"),
        fmt::format("names {} objects; stacking on '{}' places one", picks.size(), support));
  }
  if (picks[0] == support) {
    return ctx.error(place["on"], on_field,
                     fmt::format("'{}' cannot be placed on itself", support));
  }
  task.object = picks[0];
  task.on = support;
  // On top: the grasp frame moved up (against its z) by this object's height.
  const ObjectSpec* self = nullptr;
  for (const auto& object : draft.objects) {
    if (object.name == task.object) self = &object;
  }
  task.X_WG_place = X_offset;
  task.X_WG_place.translation() = Vector3(0, 0, -self->size.z()) + X_offset.translation();
  return task;
}

Result<void> readTask(Draft& draft, const YAML::Node& node, size_t index) {
  const yaml::Context& ctx = draft.ctx;
  const std::string field = child("tasks", index);
  PICKPLACE_CHECK(ctx.checkKeys(
      node, field, {"name", "pick", "place", "approach", "pallet", "via", "motion", "zone"}));
  PickPlaceTask task;
  task.line = node.Mark().is_null() ? 0 : node.Mark().line + 1;
  task.joint = draft.motion.joint;
  task.linear = draft.motion.linear;
  task.zone = draft.motion.zone;
  if (const YAML::Node zone = node["zone"]) {
    PICKPLACE_TRY(task.zone, readZone(draft, zone, child(field, "zone")));
  }
  std::string name;
  if (const YAML::Node value = node["name"]) {
    PICKPLACE_TRY(name, ctx.string(value, child(field, "name")));
  }
  const std::string pick_field = child(field, "pick");
  PICKPLACE_TRY(const YAML::Node pick, ctx.require(node, "pick", pick_field));
  PICKPLACE_TRY(const auto picks, readPicks(draft, pick, pick_field));
  const std::string place_field = child(field, "place");
  PICKPLACE_TRY(const YAML::Node place, ctx.require(node, "place", place_field));
  if (const YAML::Node approach = node["approach"]) {
    PICKPLACE_CHECK(readApproach(draft, approach, child(field, "approach"), task));
  }
  if (const YAML::Node via = node["via"]) {
    PICKPLACE_CHECK(readVia(draft, via, child(field, "via"), task));
  }
  if (const YAML::Node motion = node["motion"]) {
    PICKPLACE_CHECK(readTaskMotion(draft, motion, child(field, "motion"), task));
  }
  auto label = [&](const std::string& object) {
    return name.empty() ? fmt::format("pick {}", object) : name;
  };

  if (place.IsMap() && place["on"]) {
    PICKPLACE_TRY(task, readPlaceOn(draft, node, field, picks, std::move(task)));
    task.name = label(task.object);
    draft.tasks.push_back(task);
    return {};
  }
  PICKPLACE_TRY(const ReadPose place_pose, readCartesian(draft, place, place_field, false));
  const YAML::Node pallet = node["pallet"];
  if (!pallet) {
    if (picks.size() != 1) {
      return ctx.error(pick, pick_field,
                       fmt::format("names {} objects ({}) but there is one place pose; add a "
                                   "pallet pattern or one task per object",
                                   picks.size(), quoted(picks)));
    }
    task.object = picks[0];
    task.X_WG_place = place_pose.X_W;
    task.name = label(task.object);
    draft.tasks.push_back(task);
    return {};
  }
  PICKPLACE_TRY(const Pattern pattern, readPattern(draft, pallet, child(field, "pallet")));
  if (static_cast<int>(picks.size()) != pattern.count()) {
    return ctx.error(
        pick, pick_field,
        fmt::format("names {} object{} but the pallet has {} slot{} ({} x {} x {})", picks.size(),
                    picks.size() == 1 ? "" : "s", pattern.count(), pattern.count() == 1 ? "" : "s",
                    pattern.rows, pattern.columns, pattern.layers));
  }
  for (PickPlaceTask& slot : expandPallet(task, picks, place_pose, pattern, name)) {
    draft.tasks.push_back(std::move(slot));
  }
  return {};
}

}  // namespace

Result<void> readTasks(Draft& draft, const YAML::Node& tasks) {
  PICKPLACE_CHECK(draft.ctx.requireSequence(tasks, "tasks"));
  if (tasks.size() == 0) return draft.ctx.error(tasks, "tasks", "the list is empty");
  for (size_t i = 0; i < tasks.size(); ++i) PICKPLACE_CHECK(readTask(draft, tasks[i], i));
  return {};
}

std::string quoted(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

}  // namespace pickplace::task_reader
