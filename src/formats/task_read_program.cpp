// The explicit program form: `program`, a list of steps, each one action (movej, movel, grip,
// release, wait) with its own options.
#include <fmt/format.h>

#include "formats/task_reader.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/formats/document_limits.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::task_reader {
namespace {

constexpr std::string_view kActions[] = {"movej", "movel", "grip", "release", "wait"};

/// A step's gripper action with the file's gripper time.
void setGripper(const Draft& draft, const std::string& action, Step& step) {
  step.kind = action == "grip" ? StageKind::Grip : StageKind::Release;
  step.duration = action == "grip" ? draft.motion.gripper.close : draft.motion.gripper.open;
}

/// "- grip" or "- release" standing alone.
Result<Step> readBareStep(const Draft& draft, const YAML::Node& node, const std::string& field,
                          size_t index, Step step) {
  const std::string word = node.Scalar();
  if (word != "grip" && word != "release") {
    const std::string near = yaml::suggest(word, {"grip", "release"});
    return draft.ctx.error(
        node, field,
        fmt::format("'{}' is not a step{}; steps are movej, movel, grip, release "
                    "and wait",
                    quoteInput(word),
                    near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
  }
  setGripper(draft, word, step);
  step.name = word;
  step.context = fmt::format("step {} ({})", index + 1, word);
  return step;
}

/// The one action key of a step mapping.
Result<std::string> findAction(const Draft& draft, const YAML::Node& node,
                               const std::string& field) {
  std::vector<std::string> found;
  for (const auto action : kActions) {
    if (node[std::string(action)]) found.emplace_back(action);
  }
  if (found.size() == 1) return found[0];
  if (found.empty()) {
    // Point at a misspelt action if there is one.
    PICKPLACE_CHECK(draft.ctx.checkKeys(node, field,
                                        {"movej", "movel", "grip", "release", "wait", "name",
                                         "speed", "acceleration", "profile", "duration", "zone"}));
    return draft.ctx.error(node, field, "has no action: one of movej, movel, grip, release, wait");
  }
  return draft.ctx.error(
      node, field,
      fmt::format("has {} actions ({}); one step does one thing", found.size(), quoted(found)));
}

/// movej / movel TARGET with the move's own speed, acceleration, profile and blend.
Result<void> readMoveStep(const Draft& draft, const YAML::Node& node, const std::string& field,
                          const std::string& action, Step& step) {
  const yaml::Context& ctx = draft.ctx;
  if (action == "movej") {
    PICKPLACE_CHECK(
        ctx.checkKeys(node, field, {"movej", "name", "speed", "profile", "blend", "zone"}));
  } else {
    PICKPLACE_CHECK(
        ctx.checkKeys(node, field, {"movel", "name", "speed", "acceleration", "profile", "zone"}));
  }
  if (const YAML::Node zone = node["zone"]) {
    PICKPLACE_TRY(step.zone, readZone(draft, zone, child(field, "zone")));
  }
  const YAML::Node value = node[action];
  PICKPLACE_TRY(const Target target, readTarget(draft, value, child(field, action)));
  step.kind = action == "movej" ? StageKind::Ptp : StageKind::Lin;
  step.target = target;
  if (step.kind == StageKind::Lin && target.kind == Target::Kind::Joints) {
    // A line ends where the joint pose puts the TCP.
    step.target = Target::pose(forwardKinematics(*draft.robot, target.q), target.description);
  }
  step.name = fmt::format("{} {}", action,
                          value.IsScalar() ? "'" + value.Scalar() + "'" : target.description);
  // Per-move overrides, read like the motion section's.
  YAML::Node overrides(YAML::NodeType::Map);
  for (const char* key : {"speed", "acceleration", "profile", "blend"}) {
    if (node[key]) overrides[key] = node[key];
  }
  if (step.kind == StageKind::Ptp) return readJointMotion(draft, overrides, field, step.joint);
  return readLinearMotion(draft, overrides, field, step.linear);
}

/// grip / release [OBJECT] with an optional duration.
Result<void> readGripperStep(const Draft& draft, const YAML::Node& node, const std::string& field,
                             const std::string& action, Step& step) {
  const yaml::Context& ctx = draft.ctx;
  PICKPLACE_CHECK(ctx.checkKeys(node, field, {action, "name", "duration"}));
  setGripper(draft, action, step);
  const YAML::Node value = node[action];
  if (!value.IsNull()) {
    const std::string afield = child(field, action);
    PICKPLACE_TRY(step.object, ctx.string(value, afield));
    PICKPLACE_CHECK(requireObject(draft, value, afield, step.object));
  }
  step.name = step.object.empty() ? action : fmt::format("{} {}", action, step.object);
  if (const YAML::Node duration = node["duration"]) {
    const std::string dfield = child(field, "duration");
    PICKPLACE_TRY(const double t, ctx.number(duration, dfield));
    if (t < 0) return ctx.error(duration, dfield, fmt::format("must be >= 0 s, got {:g}", t));
    if (t > kMaxGripperSeconds) {
      return ctx.error(duration, dfield,
                       fmt::format("must be at most {:g} s, got {:g}", kMaxGripperSeconds, t));
    }
    step.duration = t;
  }
  return {};
}

/// wait SECONDS.
Result<void> readWaitStep(const Draft& draft, const YAML::Node& node, const std::string& field,
                          Step& step) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(node, field, {"wait", "name"}));
  const YAML::Node value = node["wait"];
  const std::string afield = child(field, "wait");
  PICKPLACE_TRY(const double t, draft.ctx.number(value, afield));
  if (!(t > 0)) return draft.ctx.error(value, afield, fmt::format("must be > 0 s, got {:g}", t));
  if (t > kMaxWaitSeconds) {
    return draft.ctx.error(value, afield,
                           fmt::format("must be at most {:g} s, got {:g}", kMaxWaitSeconds, t));
  }
  step.kind = StageKind::Wait;
  step.duration = t;
  step.name = fmt::format("wait {:g} s", t);
  return {};
}

Result<Step> readStep(const Draft& draft, const YAML::Node& node, size_t index) {
  const std::string field = child("program", index);
  Step step;
  step.joint = draft.motion.joint;
  step.linear = draft.motion.linear;
  step.zone = draft.motion.zone;
  step.program_step = static_cast<int>(index);
  if (node.IsScalar()) return readBareStep(draft, node, field, index, std::move(step));
  PICKPLACE_CHECK(draft.ctx.requireMap(node, field));
  PICKPLACE_TRY(const std::string action, findAction(draft, node, field));
  step.context = fmt::format("step {} ({})", index + 1, action);
  if (action == "movej" || action == "movel") {
    PICKPLACE_CHECK(readMoveStep(draft, node, field, action, step));
  } else if (action == "grip" || action == "release") {
    PICKPLACE_CHECK(readGripperStep(draft, node, field, action, step));
  } else {
    PICKPLACE_CHECK(readWaitStep(draft, node, field, step));
  }
  if (const YAML::Node name = node["name"]) {
    PICKPLACE_TRY(step.name, draft.ctx.string(name, child(field, "name")));
  }
  return step;
}

}  // namespace

Result<void> readProgram(Draft& draft, const YAML::Node& program) {
  PICKPLACE_CHECK(draft.ctx.requireSequence(program, "program"));
  if (program.size() == 0) return draft.ctx.error(program, "program", "the list is empty");
  for (size_t i = 0; i < program.size(); ++i) {
    PICKPLACE_TRY(Step step, readStep(draft, program[i], i));
    draft.program.push_back(std::move(step));
  }
  return {};
}

}  // namespace pickplace::task_reader
