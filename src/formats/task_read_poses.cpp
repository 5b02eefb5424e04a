// Poses in a task file: work-object frames, named poses, home and move targets, all read by
// one pose reader ({xyz, rpy, frame, branch}).
#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <set>

#include "formats/task_reader.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::task_reader {
namespace {

bool allows(const yaml::PoseForm& form, std::string_view key) {
  return std::find(form.keys.begin(), form.keys.end(), key) != form.keys.end();
}

Result<Pose> frameByName(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const std::string name, draft.ctx.string(node, field));
  if (name == "world") return Pose::Identity();
  const auto it = draft.frames.find(name);
  if (it == draft.frames.end()) {
    std::vector<std::string> names = keysOf(draft.frames);
    names.push_back("world");
    return draft.ctx.error(
        node, field,
        fmt::format("no frame '{}'{}", quoteInput(name), yaml::didYouMean(name, names)));
  }
  return it->second;
}

Result<Branch> readBranch(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const std::string label, draft.ctx.string(node, field));
  auto branch = parseBranch(label);
  if (!branch) {
    return draft.ctx.error(node, field,
                           fmt::format("'{}' is not a branch such as front/up/noflip "
                                       "(shoulder front|back, elbow up|down, wrist noflip|flip)",
                                       quoteInput(label)));
  }
  return *branch;
}

Result<Target> namedPose(const Draft& draft, const YAML::Node& node, const std::string& field) {
  PICKPLACE_TRY(const std::string name, draft.ctx.string(node, field));
  const auto it = draft.poses.find(name);
  if (it == draft.poses.end()) {
    return draft.ctx.error(node, field,
                           fmt::format("no named pose '{}'{}", quoteInput(name),
                                       yaml::didYouMean(name, keysOf(draft.poses))));
  }
  return it->second;
}

/// Six joint values in the file's angle unit, within the robot's limits.
Result<JointVector> readJoints(const Draft& draft, const YAML::Node& node,
                               const std::string& field) {
  PICKPLACE_TRY(const auto values, draft.ctx.numbers(node, field, kDof));
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = values[static_cast<size_t>(i)] * draft.scale.angle;
  for (int i = 0; i < kDof; ++i) {
    const std::string outside = yaml::outsideLimits(i, draft.robot->joint(i), q[i], draft.scale);
    if (!outside.empty()) {
      const auto index = static_cast<size_t>(i);
      return draft.ctx.error(node[index], child(field, index), outside);
    }
  }
  return q;
}

constexpr std::string_view kPoseKeys[] = {"xyz", "rpy", "frame"};
constexpr std::string_view kPoseBranchKeys[] = {"xyz", "rpy", "frame", "branch"};

}  // namespace

Result<ReadPose> readPose(const Draft& draft, const YAML::Node& node, const std::string& field,
                          const yaml::PoseForm& form) {
  PICKPLACE_TRY(const Pose X_FP, yaml::readXyzRpy(draft.ctx, node, field, draft.scale, form));
  ReadPose out;
  if (const YAML::Node frame = node["frame"]; frame && allows(form, "frame")) {
    PICKPLACE_TRY(out.X_WF, frameByName(draft, frame, child(field, "frame")));
  }
  out.X_W = out.X_WF * X_FP;
  if (const YAML::Node branch = node["branch"]; branch && allows(form, "branch")) {
    PICKPLACE_TRY(out.branch, readBranch(draft, branch, child(field, "branch")));
  }
  return out;
}

Result<ReadPose> readCartesian(const Draft& draft, const YAML::Node& node, const std::string& field,
                               bool allow_branch) {
  if (node && node.IsScalar()) {
    PICKPLACE_TRY(const Target target, namedPose(draft, node, field));
    ReadPose out;
    if (target.kind == Target::Kind::Joints) {
      out.X_W = forwardKinematics(*draft.robot, target.q);
    } else {
      out.X_W = target.X_WT;
      out.X_WF = draft.pose_frames.at(node.Scalar());
      out.branch = target.branch;
    }
    return out;
  }
  if (!node) return draft.ctx.error(node, field, "missing");
  return readPose(draft, node, field,
                  {.keys = allow_branch ? std::span<const std::string_view>(kPoseBranchKeys)
                                        : std::span<const std::string_view>(kPoseKeys),
                   .xyz_required = true,
                   .default_rpy = kToolDown});
}

Result<Target> readTarget(const Draft& draft, const YAML::Node& node, const std::string& field) {
  if (!node) return draft.ctx.error(node, field, "missing");
  if (node.IsScalar()) return namedPose(draft, node, field);
  if (node.IsSequence()) {
    PICKPLACE_TRY(const JointVector q, readJoints(draft, node, field));
    return Target::joints(q, "joints");
  }
  if (node.IsMap() && node["joints"]) {
    PICKPLACE_CHECK(draft.ctx.checkKeys(node, field, {"joints"}));
    PICKPLACE_TRY(const JointVector q, readJoints(draft, node["joints"], child(field, "joints")));
    return Target::joints(q, "joints");
  }
  if (!node.IsMap()) {
    return draft.ctx.error(node, field, "expected a named pose, joints or {xyz, rpy, frame}");
  }
  PICKPLACE_TRY(const ReadPose pose, readCartesian(draft, node, field, true));
  const Vector3 p = pose.X_W.translation() / draft.scale.length;
  Target target =
      Target::pose(pose.X_W, fmt::format("the pose at ({:g}, {:g}, {:g}) {}", p.x(), p.y(), p.z(),
                                         draft.scale.length == 1.0 ? "m" : "mm"));
  target.branch = pose.branch;
  return target;
}

Result<void> readFrames(Draft& draft, const YAML::Node& root) {
  const yaml::Context& ctx = draft.ctx;
  const YAML::Node frames = root["frames"];
  if (!frames) return {};
  PICKPLACE_CHECK(ctx.requireMap(frames, "frames"));
  std::map<std::string, YAML::Node> nodes;
  for (const auto& item : frames) {
    const std::string name = item.first.Scalar();
    if (name == "world") {
      return ctx.error(item.first, child("frames", name), "'world' is the world frame itself");
    }
    nodes[name] = item.second;
  }
  // Parents first, in any order of definition; a cycle is an error.
  std::set<std::string> visiting;
  std::function<Result<void>(const std::string&)> resolve =
      [&](const std::string& name) -> Result<void> {
    if (draft.frames.count(name)) return {};
    const YAML::Node& node = nodes.at(name);
    const std::string field = child("frames", name);
    PICKPLACE_CHECK(ctx.requireMap(node, field));
    if (const YAML::Node parent = node["frame"]) {
      const std::string pfield = child(field, "frame");
      PICKPLACE_TRY(const std::string parent_name, ctx.string(parent, pfield));
      if (parent_name != "world") {
        if (!nodes.count(parent_name)) {
          std::vector<std::string> names = keysOf(nodes);
          names.push_back("world");
          return ctx.error(parent, pfield,
                           fmt::format("no frame '{}'{}", quoteInput(parent_name),
                                       yaml::didYouMean(parent_name, names)));
        }
        if (visiting.count(parent_name)) {
          return ctx.error(parent, pfield,
                           fmt::format("frame '{}' is defined relative to itself through '{}'",
                                       name, parent_name));
        }
        visiting.insert(name);
        PICKPLACE_CHECK(resolve(parent_name));
        visiting.erase(name);
      }
    }
    // The parent is resolved now: the pose reader finds it by name.
    static constexpr std::string_view kKeys[] = {"xyz", "rpy", "frame"};
    PICKPLACE_TRY(const ReadPose pose, readPose(draft, node, field, {.keys = kKeys}));
    draft.frames[name] = pose.X_W;
    return {};
  };
  for (const auto& [name, node] : nodes) PICKPLACE_CHECK(resolve(name));
  return {};
}

Result<void> readNamedPoses(Draft& draft, const YAML::Node& root) {
  for (const auto& [name, q] : draft.robot->namedPoses()) {
    draft.poses[name] = Target::joints(q, fmt::format("the robot's pose '{}'", name));
  }
  const YAML::Node poses = root["poses"];
  if (!poses) return {};
  PICKPLACE_CHECK(draft.ctx.requireMap(poses, "poses"));
  for (const auto& item : poses) {
    const std::string name = item.first.Scalar();
    const std::string field = child("poses", name);
    const YAML::Node& value = item.second;
    if (value.IsScalar()) {
      return draft.ctx.error(value, field,
                             "expected joints [6 numbers], {joints: [...]} or {xyz, rpy, frame}");
    }
    if (value.IsMap() && !value["joints"]) {
      PICKPLACE_TRY(const ReadPose pose, readCartesian(draft, value, field, true));
      Target target = Target::pose(pose.X_W, fmt::format("named pose '{}'", name));
      target.branch = pose.branch;
      draft.poses[name] = target;
      draft.pose_frames[name] = pose.X_WF;
      continue;
    }
    PICKPLACE_TRY(Target target, readTarget(draft, value, field));
    target.description = fmt::format("named pose '{}'", name);
    draft.poses[name] = target;
  }
  return {};
}

Result<void> readHome(Draft& draft, const YAML::Node& root) {
  draft.home = draft.robot->home();
  if (const YAML::Node home = root["home"]) {
    PICKPLACE_TRY(const Target target, readTarget(draft, home, "home"));
    if (target.kind != Target::Kind::Joints) {
      return draft.ctx.error(home, "home",
                             "the home pose must be joint values (a list of 6 numbers or a "
                             "named joint pose), not a Cartesian pose");
    }
    draft.home = target.q;
  }
  draft.poses["home"] = Target::joints(draft.home, "the home pose");
  return {};
}

}  // namespace pickplace::task_reader
