// The task file reader: YAML (or JSON) to a TaskFile in SI with every reference resolved.
#include "pickplace/formats/task_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>

#include "formats/task_io.hpp"
#include "formats/yaml_util.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

// Returns the error of a Result<void> expression.
#define PP_TRY(expr)                                           \
  do {                                                         \
    if (auto pp_try_result = (expr); !pp_try_result)           \
      return tl::unexpected(std::move(pp_try_result).error()); \
  } while (false)

namespace pickplace {
namespace {

using yaml::child;

/// The tool pointing straight down: the default orientation of every pose in a task file.
const Rpy kToolDown{kPi, 0, 0};

struct Scale {
  double length = 1e-3;
  double angle = kDegToRad;
};

/// A Cartesian pose as read: in the world, and the frame it was written in (for patterns).
struct ReadPose {
  Pose X_W = Pose::Identity();
  Pose X_WF = Pose::Identity();
};

/// Offsets of a rows x columns x layers pattern along the x, y, z axes of its frame.
struct Pattern {
  int rows = 1, columns = 1, layers = 1;
  Vector3 pitch = Vector3::Zero();
  int count() const { return rows * columns * layers; }
  Vector3 offset(int row, int column, int layer) const {
    return {row * pitch.x(), column * pitch.y(), layer * pitch.z()};
  }
};

std::string quoted(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

template <class Map>
std::vector<std::string> keysOf(const Map& map) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : map) keys.push_back(key);
  return keys;
}

/// " (did you mean 'x'?)" or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string near = yaml::suggest(word, candidates);
  return near.empty() ? std::string() : fmt::format(" (did you mean '{}'?)", near);
}

bool looksLikeFile(const std::string& name) {
  return name.find('/') != std::string::npos || name.ends_with(".yaml") || name.ends_with(".yml");
}

class Reader {
 public:
  Reader(const yaml::Context& ctx, const TaskReadOptions& options) : ctx_(ctx), options_(options) {}

  Result<TaskFile> read(const YAML::Node& root);

 private:
  Result<void> readUnits(const YAML::Node& root);
  Result<RobotModel> readRobot(const YAML::Node& root);
  Result<Pose> readFrameValue(const YAML::Node& node, const std::string& field,
                              bool frame_key = false);
  Result<void> readFrames(const YAML::Node& root);
  Result<Pose> frameByName(const YAML::Node& node, const std::string& field);
  Result<ReadPose> readCartesian(const YAML::Node& node, const std::string& field,
                                 const Rpy& default_rpy, bool allow_branch,
                                 std::optional<Branch>* branch);
  Result<JointVector> readJoints(const YAML::Node& node, const std::string& field);
  Result<Target> readTarget(const YAML::Node& node, const std::string& field);
  Result<Target> namedPose(const YAML::Node& node, const std::string& field);
  Result<ReadPose> readPlacePose(const YAML::Node& node, const std::string& field);
  Result<void> readPoses(const YAML::Node& root);
  Result<void> readHome(const YAML::Node& root);
  Result<void> readObjects(const YAML::Node& root);
  Result<void> readTable(const YAML::Node& root);
  Result<Pattern> readPattern(const YAML::Node& node, const std::string& field);
  Result<int> readCount(const YAML::Node& node, const std::string& field);
  Result<double> readPositive(const YAML::Node& node, const std::string& field, double factor);
  Result<void> readMotion(const YAML::Node& node, const std::string& field, MotionSettings& motion);
  Result<void> readJointMotion(const YAML::Node& node, const std::string& field,
                               JointMotion& joint);
  Result<void> readLinearMotion(const YAML::Node& node, const std::string& field,
                                LinearMotion& linear);
  Result<ProfileType> readProfile(const YAML::Node& node, const std::string& field);
  Result<void> readChecks(const YAML::Node& root);
  Result<std::vector<std::string>> readPicks(const YAML::Node& node, const std::string& field);
  Result<void> readTasks(const YAML::Node& tasks);
  Result<void> readTask(const YAML::Node& node, size_t index);
  Result<void> readProgram(const YAML::Node& program);
  Result<void> readStep(const YAML::Node& node, size_t index);
  Result<void> requireObject(const YAML::Node& node, const std::string& field,
                             const std::string& name) const;

  const yaml::Context& ctx_;
  TaskReadOptions options_;
  Scale scale_;
  std::optional<RobotModel> robot_;
  JointVector home_ = JointVector::Zero();
  std::map<std::string, Pose> frames_;
  std::map<std::string, Target> poses_;
  std::map<std::string, Pose> pose_frames_;  ///< the frame each Cartesian named pose is in
  std::vector<ObjectSpec> objects_;
  std::map<std::string, std::vector<std::string>> groups_;  ///< pattern name -> objects
  std::optional<double> table_z_;
  MotionSettings motion_;
  CheckSettings checks_;
  std::vector<PickPlaceTask> tasks_;
  std::vector<Step> program_;
};

Result<void> Reader::readUnits(const YAML::Node& root) {
  const YAML::Node units = root["units"];
  if (!units) return {};
  PP_TRY(ctx_.checkKeys(units, "units", {"length", "angle"}));
  if (const YAML::Node length = units["length"]) {
    auto text = ctx_.string(length, "units.length");
    if (!text) return tl::unexpected(text.error());
    auto unit = parseLengthUnit(*text);
    if (!unit) return ctx_.error(length, "units.length", fmt::format("'{}' is not mm or m", *text));
    scale_.length = toSi(*unit);
  }
  if (const YAML::Node angle = units["angle"]) {
    auto text = ctx_.string(angle, "units.angle");
    if (!text) return tl::unexpected(text.error());
    auto unit = parseAngleUnit(*text);
    if (!unit)
      return ctx_.error(angle, "units.angle", fmt::format("'{}' is not deg or rad", *text));
    scale_.angle = toSi(*unit);
  }
  return {};
}

Result<RobotModel> Reader::readRobot(const YAML::Node& root) {
  std::string name = kDefaultRobot;
  const YAML::Node node = root["robot"];
  if (node) {
    auto text = ctx_.string(node, "robot");
    if (!text) return tl::unexpected(text.error());
    name = *text;
  }
  std::string path = name;
  if (looksLikeFile(name) && !options_.base_dir.empty() &&
      std::filesystem::path(name).is_relative()) {
    path = (std::filesystem::path(options_.base_dir) / name).string();
  }
  auto model = loadRobot(path);
  if (!model) {
    std::string reason = model.error().message;
    if (!looksLikeFile(name)) reason += didYouMean(name, builtinRobotNames());
    return ctx_.error(node, "robot", reason);
  }
  Pose X_FT = model->toolFrame();
  if (const YAML::Node tool = root["tool"]) {
    auto X = readFrameValue(tool, "tool");
    if (!X) return tl::unexpected(X.error());
    X_FT = *X;
  }
  auto with_tool = model->withFrames(model->baseFrame(), X_FT);
  if (!with_tool) return ctx_.error(root["tool"], "tool", with_tool.error().message);
  return with_tool;
}

/// {xyz, rpy}: a frame, identity by default.
Result<Pose> Reader::readFrameValue(const YAML::Node& node, const std::string& field,
                                    bool frame_key) {
  if (frame_key) {
    PP_TRY(ctx_.checkKeys(node, field, {"xyz", "rpy", "frame"}));
  } else {
    PP_TRY(ctx_.checkKeys(node, field, {"xyz", "rpy"}));
  }
  Vector3 xyz = Vector3::Zero();
  Rpy rpy;
  if (node["xyz"]) {
    auto v = ctx_.numbers(node["xyz"], child(field, "xyz"), 3);
    if (!v) return tl::unexpected(v.error());
    xyz = Vector3((*v)[0], (*v)[1], (*v)[2]) * scale_.length;
  }
  if (node["rpy"]) {
    auto v = ctx_.numbers(node["rpy"], child(field, "rpy"), 3);
    if (!v) return tl::unexpected(v.error());
    rpy = {(*v)[0] * scale_.angle, (*v)[1] * scale_.angle, (*v)[2] * scale_.angle};
  }
  return poseFromXyzRpy(xyz, rpy);
}

Result<Pose> Reader::frameByName(const YAML::Node& node, const std::string& field) {
  auto name = ctx_.string(node, field);
  if (!name) return tl::unexpected(name.error());
  if (*name == "world") return Pose::Identity();
  const auto it = frames_.find(*name);
  if (it == frames_.end()) {
    std::vector<std::string> names = keysOf(frames_);
    names.push_back("world");
    return ctx_.error(node, field, fmt::format("no frame '{}'{}", *name, didYouMean(*name, names)));
  }
  return it->second;
}

Result<void> Reader::readFrames(const YAML::Node& root) {
  const YAML::Node frames = root["frames"];
  if (!frames) return {};
  PP_TRY(ctx_.requireMap(frames, "frames"));
  std::map<std::string, YAML::Node> nodes;
  for (const auto& item : frames) {
    const std::string name = item.first.Scalar();
    if (name == "world") {
      return ctx_.error(item.first, child("frames", name), "'world' is the world frame itself");
    }
    nodes[name] = item.second;
  }
  // Resolve parents first, in any order of definition; a cycle is an error.
  std::set<std::string> visiting;
  std::function<Result<void>(const std::string&)> resolve =
      [&](const std::string& name) -> Result<void> {
    if (frames_.count(name)) return {};
    const YAML::Node& node = nodes.at(name);
    const std::string field = child("frames", name);
    PP_TRY(ctx_.requireMap(node, field));
    Pose X_WP = Pose::Identity();
    if (const YAML::Node parent = node["frame"]) {
      auto parent_name = ctx_.string(parent, child(field, "frame"));
      if (!parent_name) return tl::unexpected(parent_name.error());
      if (*parent_name != "world") {
        if (!nodes.count(*parent_name)) {
          std::vector<std::string> names = keysOf(nodes);
          names.push_back("world");
          return ctx_.error(
              parent, child(field, "frame"),
              fmt::format("no frame '{}'{}", *parent_name, didYouMean(*parent_name, names)));
        }
        if (visiting.count(*parent_name)) {
          return ctx_.error(parent, child(field, "frame"),
                            fmt::format("frame '{}' is defined relative to itself through '{}'",
                                        name, *parent_name));
        }
        visiting.insert(name);
        PP_TRY(resolve(*parent_name));
        visiting.erase(name);
        X_WP = frames_.at(*parent_name);
      }
    }
    auto X_PF = readFrameValue(node, field, true);
    if (!X_PF) return tl::unexpected(X_PF.error());
    frames_[name] = X_WP * *X_PF;
    return {};
  };
  for (const auto& [name, node] : nodes) PP_TRY(resolve(name));
  return {};
}

/// {xyz, rpy, frame[, branch]} or the name of a named pose: a TCP or grasp pose in the world.
Result<ReadPose> Reader::readCartesian(const YAML::Node& node, const std::string& field,
                                       const Rpy& default_rpy, bool allow_branch,
                                       std::optional<Branch>* branch) {
  if (node && node.IsScalar()) {
    auto target = namedPose(node, field);
    if (!target) return tl::unexpected(target.error());
    ReadPose out;
    if (target->kind == Target::Kind::Joints) {
      out.X_W = forwardKinematics(*robot_, target->q);
    } else {
      out.X_W = target->X_WT;
      out.X_WF = pose_frames_.at(node.Scalar());
      if (branch != nullptr) *branch = target->branch;
    }
    return out;
  }
  if (!node) return fail(fmt::format("{}: {}: missing", ctx_.source(), field));
  if (allow_branch) {
    PP_TRY(ctx_.checkKeys(node, field, {"xyz", "rpy", "frame", "branch"}));
  } else {
    PP_TRY(ctx_.checkKeys(node, field, {"xyz", "rpy", "frame"}));
  }
  if (!node["xyz"]) return ctx_.error(node, child(field, "xyz"), "missing");
  auto xyz = ctx_.numbers(node["xyz"], child(field, "xyz"), 3);
  if (!xyz) return tl::unexpected(xyz.error());
  Rpy rpy = default_rpy;
  if (node["rpy"]) {
    auto v = ctx_.numbers(node["rpy"], child(field, "rpy"), 3);
    if (!v) return tl::unexpected(v.error());
    rpy = {(*v)[0] * scale_.angle, (*v)[1] * scale_.angle, (*v)[2] * scale_.angle};
  }
  ReadPose out;
  if (node["frame"]) {
    auto X_WF = frameByName(node["frame"], child(field, "frame"));
    if (!X_WF) return tl::unexpected(X_WF.error());
    out.X_WF = *X_WF;
  }
  const Vector3 p((*xyz)[0], (*xyz)[1], (*xyz)[2]);
  out.X_W = out.X_WF * poseFromXyzRpy(p * scale_.length, rpy);
  if (node["branch"] && branch != nullptr) {
    auto label = ctx_.string(node["branch"], child(field, "branch"));
    if (!label) return tl::unexpected(label.error());
    auto parsed = parseBranch(*label);
    if (!parsed) {
      return ctx_.error(node["branch"], child(field, "branch"),
                        fmt::format("'{}' is not a branch such as front/up/noflip "
                                    "(shoulder front|back, elbow up|down, wrist noflip|flip)",
                                    *label));
    }
    *branch = *parsed;
  }
  return out;
}

Result<JointVector> Reader::readJoints(const YAML::Node& node, const std::string& field) {
  auto values = ctx_.numbers(node, field, kDof);
  if (!values) return tl::unexpected(values.error());
  JointVector q;
  for (int i = 0; i < kDof; ++i) q[i] = (*values)[static_cast<size_t>(i)] * scale_.angle;
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& limits = robot_->limits(i);
    if (q[i] < limits.min - 1e-12 || q[i] > limits.max + 1e-12) {
      const double unit = scale_.angle;
      const char* name = unit == 1.0 ? "rad" : "deg";
      return ctx_.error(
          node[static_cast<size_t>(i)], child(field, static_cast<size_t>(i)),
          fmt::format("joint {} ({}) at {:g} {} is outside its limits [{:g}, {:g}] {}", i + 1,
                      robot_->joint(i).name, q[i] / unit, name, limits.min / unit,
                      limits.max / unit, name));
    }
  }
  return q;
}

Result<Target> Reader::namedPose(const YAML::Node& node, const std::string& field) {
  auto name = ctx_.string(node, field);
  if (!name) return tl::unexpected(name.error());
  const auto it = poses_.find(*name);
  if (it == poses_.end()) {
    return ctx_.error(
        node, field, fmt::format("no named pose '{}'{}", *name, didYouMean(*name, keysOf(poses_))));
  }
  return it->second;
}

/// A move target: a named pose, a list of joint values, {joints: [...]} or a Cartesian pose.
Result<Target> Reader::readTarget(const YAML::Node& node, const std::string& field) {
  if (!node) return fail(fmt::format("{}: {}: missing", ctx_.source(), field));
  if (node.IsScalar()) return namedPose(node, field);
  if (node.IsSequence()) {
    auto q = readJoints(node, field);
    if (!q) return tl::unexpected(q.error());
    return Target::joints(*q, "joints");
  }
  if (node.IsMap() && node["joints"]) {
    PP_TRY(ctx_.checkKeys(node, field, {"joints"}));
    auto q = readJoints(node["joints"], child(field, "joints"));
    if (!q) return tl::unexpected(q.error());
    return Target::joints(*q, "joints");
  }
  if (!node.IsMap()) {
    return ctx_.error(node, field, "expected a named pose, joints or {xyz, rpy, frame}");
  }
  std::optional<Branch> branch;
  auto pose = readCartesian(node, field, kToolDown, true, &branch);
  if (!pose) return tl::unexpected(pose.error());
  const Vector3 p = pose->X_W.translation() / scale_.length;
  Target target =
      Target::pose(pose->X_W, fmt::format("the pose at ({:g}, {:g}, {:g}) {}", p.x(), p.y(), p.z(),
                                          scale_.length == 1.0 ? "m" : "mm"));
  target.branch = branch;
  return target;
}

Result<void> Reader::readPoses(const YAML::Node& root) {
  for (const auto& [name, q] : robot_->namedPoses()) {
    poses_[name] = Target::joints(q, fmt::format("the robot's pose '{}'", name));
  }
  const YAML::Node poses = root["poses"];
  if (!poses) return {};
  PP_TRY(ctx_.requireMap(poses, "poses"));
  for (const auto& item : poses) {
    const std::string name = item.first.Scalar();
    const std::string field = child("poses", name);
    const YAML::Node& value = item.second;
    if (value.IsScalar()) {
      return ctx_.error(value, field,
                        "expected joints [6 numbers], {joints: [...]} or {xyz, rpy, frame}");
    }
    if (value.IsMap() && !value["joints"]) {
      std::optional<Branch> branch;
      auto pose = readCartesian(value, field, kToolDown, true, &branch);
      if (!pose) return tl::unexpected(pose.error());
      Target target = Target::pose(pose->X_W, fmt::format("named pose '{}'", name));
      target.branch = branch;
      poses_[name] = target;
      pose_frames_[name] = pose->X_WF;
      continue;
    }
    auto target = readTarget(value, field);
    if (!target) return tl::unexpected(target.error());
    target->description = fmt::format("named pose '{}'", name);
    poses_[name] = *target;
  }
  return {};
}

Result<void> Reader::readHome(const YAML::Node& root) {
  home_ = robot_->home();
  if (const YAML::Node home = root["home"]) {
    auto target = readTarget(home, "home");
    if (!target) return tl::unexpected(target.error());
    if (target->kind != Target::Kind::Joints) {
      return ctx_.error(home, "home",
                        "the home pose must be joint values (a list of 6 numbers or a named "
                        "joint pose), not a Cartesian pose");
    }
    home_ = target->q;
  }
  poses_["home"] = Target::joints(home_, "the home pose");
  return {};
}

Result<int> Reader::readCount(const YAML::Node& node, const std::string& field) {
  auto value = ctx_.number(node, field);
  if (!value) return tl::unexpected(value.error());
  if (*value < 1 || *value > 1000 || std::floor(*value) != *value) {
    return ctx_.error(node, field,
                      fmt::format("expected a whole number from 1 to 1000, got {:g}", *value));
  }
  return static_cast<int>(*value);
}

Result<double> Reader::readPositive(const YAML::Node& node, const std::string& field,
                                    double factor) {
  auto value = ctx_.number(node, field);
  if (!value) return tl::unexpected(value.error());
  if (!(*value > 0)) return ctx_.error(node, field, fmt::format("must be > 0, got {:g}", *value));
  return *value * factor;
}

/// {rows, columns, layers, pitch: [x, y(, z)]}.
Result<Pattern> Reader::readPattern(const YAML::Node& node, const std::string& field) {
  PP_TRY(ctx_.checkKeys(node, field, {"rows", "columns", "layers", "pitch"}));
  Pattern pattern;
  int* counts[] = {&pattern.rows, &pattern.columns, &pattern.layers};
  const char* keys[] = {"rows", "columns", "layers"};
  for (size_t i = 0; i < 3; ++i) {
    if (!node[keys[i]]) continue;
    auto n = readCount(node[keys[i]], child(field, keys[i]));
    if (!n) return tl::unexpected(n.error());
    *counts[i] = *n;
  }
  const YAML::Node pitch = node["pitch"];
  if (!pitch) {
    if (pattern.count() > 1) return ctx_.error(node, child(field, "pitch"), "missing");
    return pattern;
  }
  auto values = ctx_.numbers(pitch, child(field, "pitch"), -1);
  if (!values) return tl::unexpected(values.error());
  if (values->size() != 2 && values->size() != 3) {
    return ctx_.error(pitch, child(field, "pitch"),
                      fmt::format("expected [x, y] or [x, y, z], got {} numbers", values->size()));
  }
  if (values->size() == 2 && pattern.layers > 1) {
    return ctx_.error(pitch, child(field, "pitch"),
                      "several layers need a third pitch, the layer height: [x, y, z]");
  }
  pattern.pitch =
      Vector3((*values)[0], (*values)[1], values->size() == 3 ? (*values)[2] : 0.0) * scale_.length;
  const double pitches[] = {pattern.pitch.x(), pattern.pitch.y(), pattern.pitch.z()};
  for (size_t i = 0; i < 3; ++i) {
    if (*counts[i] > 1 && pitches[i] == 0) {
      return ctx_.error(pitch, child(field, "pitch"),
                        fmt::format("{} {} need a pitch other than 0", *counts[i], keys[i]));
    }
  }
  return pattern;
}

Result<void> Reader::readObjects(const YAML::Node& root) {
  const YAML::Node objects = root["objects"];
  if (!objects) return {};
  PP_TRY(ctx_.requireSequence(objects, "objects"));
  std::map<std::string, YAML::Node> seen;
  auto addName = [&](const std::string& name, const YAML::Node& node,
                     const std::string& field) -> Result<void> {
    if (name == "home" || name.empty()) {
      return ctx_.error(node, field, fmt::format("'{}' cannot name an object", name));
    }
    if (const auto it = seen.find(name); it != seen.end()) {
      return ctx_.error(node, field,
                        fmt::format("a second object named '{}' (the first is at line {})", name,
                                    it->second.Mark().line + 1));
    }
    seen[name] = node;
    return {};
  };
  for (size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node& node = objects[i];
    const std::string field = child("objects", i);
    PP_TRY(ctx_.checkKeys(node, field, {"name", "size", "at", "pattern"}));
    if (!node["name"]) return ctx_.error(node, child(field, "name"), "missing");
    auto name = ctx_.string(node["name"], child(field, "name"));
    if (!name) return tl::unexpected(name.error());
    PP_TRY(addName(*name, node["name"], child(field, "name")));
    if (!node["size"]) return ctx_.error(node, child(field, "size"), "missing");
    auto size = ctx_.numbers(node["size"], child(field, "size"), 3);
    if (!size) return tl::unexpected(size.error());
    for (size_t k = 0; k < 3; ++k) {
      if (!((*size)[k] > 0)) {
        return ctx_.error(node["size"][k], child(child(field, "size"), k),
                          fmt::format("must be > 0, got {:g}", (*size)[k]));
      }
    }
    if (!node["at"]) return ctx_.error(node, child(field, "at"), "missing");
    auto at = readCartesian(node["at"], child(field, "at"), kToolDown, false, nullptr);
    if (!at) return tl::unexpected(at.error());
    ObjectSpec object;
    object.name = *name;
    object.size = Vector3((*size)[0], (*size)[1], (*size)[2]) * scale_.length;
    if (!node["pattern"]) {
      object.X_WG = at->X_W;
      objects_.push_back(object);
      continue;
    }
    auto pattern = readPattern(node["pattern"], child(field, "pattern"));
    if (!pattern) return tl::unexpected(pattern.error());
    // Members are numbered in the order they are picked: the top layer first.
    const Pose X_FG = at->X_WF.inverse() * at->X_W;
    std::vector<std::string> members;
    for (int layer = pattern->layers - 1; layer >= 0; --layer) {
      for (int row = 0; row < pattern->rows; ++row) {
        for (int column = 0; column < pattern->columns; ++column) {
          ObjectSpec member = object;
          member.name = fmt::format("{}{}", *name, members.size() + 1);
          member.group = *name;
          PP_TRY(addName(member.name, node["name"], child(field, "name")));
          Pose X_slot = Pose::Identity();
          X_slot.translation() = pattern->offset(row, column, layer);
          member.X_WG = at->X_WF * X_slot * X_FG;
          members.push_back(member.name);
          objects_.push_back(member);
        }
      }
    }
    groups_[*name] = members;
  }
  return {};
}

Result<void> Reader::readTable(const YAML::Node& root) {
  if (const YAML::Node table = root["table"]) {
    PP_TRY(ctx_.checkKeys(table, "table", {"z"}));
    if (!table["z"]) return ctx_.error(table, "table.z", "missing");
    auto z = ctx_.number(table["z"], "table.z");
    if (!z) return tl::unexpected(z.error());
    table_z_ = *z * scale_.length;
    return {};
  }
  // By default the table lies at the bottom of the lowest object.
  for (const auto& object : objects_) {
    for (int corner = 0; corner < 8; ++corner) {
      const Vector3 p_G((corner & 1 ? 0.5 : -0.5) * object.size.x(),
                        (corner & 2 ? 0.5 : -0.5) * object.size.y(),
                        corner & 4 ? object.size.z() : 0.0);
      const double z = (object.X_WG * p_G).z();
      if (!table_z_ || z < *table_z_) table_z_ = z;
    }
  }
  return {};
}

Result<ProfileType> Reader::readProfile(const YAML::Node& node, const std::string& field) {
  auto text = ctx_.string(node, field);
  if (!text) return tl::unexpected(text.error());
  auto profile = parseProfileType(*text);
  if (!profile) {
    return ctx_.error(node, field,
                      fmt::format("'{}' is not a profile: cubic, quintic, lspb or scurve", *text));
  }
  return *profile;
}

Result<void> Reader::readJointMotion(const YAML::Node& node, const std::string& field,
                                     JointMotion& joint) {
  PP_TRY(ctx_.checkKeys(node, field, {"profile", "speed", "blend"}));
  if (node["profile"]) {
    auto profile = readProfile(node["profile"], child(field, "profile"));
    if (!profile) return tl::unexpected(profile.error());
    joint.profile = *profile;
  }
  if (const YAML::Node speed = node["speed"]) {
    auto x = ctx_.number(speed, child(field, "speed"));
    if (!x) return tl::unexpected(x.error());
    if (!(*x > 0 && *x <= 1)) {
      return ctx_.error(speed, child(field, "speed"),
                        fmt::format("is a fraction of the joint limits in (0, 1], got {:g}", *x));
    }
    joint.speed = *x;
  }
  if (const YAML::Node blend = node["blend"]) {
    auto x = ctx_.number(blend, child(field, "blend"));
    if (!x) return tl::unexpected(x.error());
    if (!(*x > 0 && *x <= 0.5)) {
      return ctx_.error(blend, child(field, "blend"),
                        fmt::format("is the blend time as a fraction of the move in (0, 0.5], "
                                    "got {:g}",
                                    *x));
    }
    joint.blend = *x;
  }
  if (joint.blend && joint.profile != ProfileType::Lspb) {
    return ctx_.error(
        node["blend"] ? node["blend"] : node, child(field, "blend"),
        fmt::format("a blend belongs to the lspb profile, not {}", profileTypeName(joint.profile)));
  }
  return {};
}

Result<void> Reader::readLinearMotion(const YAML::Node& node, const std::string& field,
                                      LinearMotion& linear) {
  PP_TRY(ctx_.checkKeys(node, field, {"profile", "speed", "acceleration", "rotation_speed"}));
  if (const YAML::Node value = node["profile"]) {
    auto profile = readProfile(value, child(field, "profile"));
    if (!profile) return tl::unexpected(profile.error());
    if (*profile != ProfileType::Lspb && *profile != ProfileType::SCurve) {
      return ctx_.error(value, child(field, "profile"),
                        fmt::format("a straight-line move takes lspb or scurve, not {}",
                                    profileTypeName(*profile)));
    }
    linear.profile = *profile;
  }
  if (node["speed"]) {
    auto v = readPositive(node["speed"], child(field, "speed"), scale_.length);
    if (!v) return tl::unexpected(v.error());
    linear.speed = *v;
  }
  if (node["acceleration"]) {
    auto v = readPositive(node["acceleration"], child(field, "acceleration"), scale_.length);
    if (!v) return tl::unexpected(v.error());
    linear.acceleration = *v;
  }
  if (node["rotation_speed"]) {
    auto v = readPositive(node["rotation_speed"], child(field, "rotation_speed"), scale_.angle);
    if (!v) return tl::unexpected(v.error());
    linear.rotation_speed = *v;
  }
  return {};
}

Result<void> Reader::readMotion(const YAML::Node& node, const std::string& field,
                                MotionSettings& motion) {
  PP_TRY(ctx_.checkKeys(node, field, {"joint", "linear", "gripper", "dt"}));
  if (node["joint"]) PP_TRY(readJointMotion(node["joint"], child(field, "joint"), motion.joint));
  if (node["linear"]) {
    PP_TRY(readLinearMotion(node["linear"], child(field, "linear"), motion.linear));
  }
  if (const YAML::Node gripper = node["gripper"]) {
    const std::string gfield = child(field, "gripper");
    PP_TRY(ctx_.checkKeys(gripper, gfield, {"close", "open"}));
    for (const char* key : {"close", "open"}) {
      const YAML::Node value = gripper[key];
      if (!value) continue;
      auto t = ctx_.number(value, child(gfield, key));
      if (!t) return tl::unexpected(t.error());
      if (*t < 0) {
        return ctx_.error(value, child(gfield, key), fmt::format("must be >= 0 s, got {:g}", *t));
      }
      (std::string_view(key) == "close" ? motion.gripper.close : motion.gripper.open) = *t;
    }
  }
  if (const YAML::Node dt = node["dt"]) {
    auto t = ctx_.number(dt, child(field, "dt"));
    if (!t) return tl::unexpected(t.error());
    if (!(*t >= 1e-4 && *t <= 0.1)) {
      return ctx_.error(dt, child(field, "dt"),
                        fmt::format("the sample time must lie in [0.0001, 0.1] s, got {:g}", *t));
    }
    motion.dt = *t;
  }
  return {};
}

Result<void> Reader::readChecks(const YAML::Node& root) {
  const YAML::Node checks = root["checks"];
  if (!checks) return {};
  PP_TRY(ctx_.checkKeys(checks, "checks", {"attach_distance", "attach_angle", "support_distance"}));
  if (checks["attach_distance"]) {
    auto v = readPositive(checks["attach_distance"], "checks.attach_distance", scale_.length);
    if (!v) return tl::unexpected(v.error());
    checks_.attach_distance = *v;
  }
  if (checks["attach_angle"]) {
    auto v = readPositive(checks["attach_angle"], "checks.attach_angle", scale_.angle);
    if (!v) return tl::unexpected(v.error());
    checks_.attach_angle = *v;
  }
  if (checks["support_distance"]) {
    auto v = readPositive(checks["support_distance"], "checks.support_distance", scale_.length);
    if (!v) return tl::unexpected(v.error());
    checks_.support_distance = *v;
  }
  return {};
}

Result<void> Reader::requireObject(const YAML::Node& node, const std::string& field,
                                   const std::string& name) const {
  for (const auto& object : objects_) {
    if (object.name == name) return {};
  }
  std::vector<std::string> names;
  for (const auto& object : objects_) names.push_back(object.name);
  for (const auto& [group, members] : groups_) names.push_back(group);
  if (names.empty()) {
    return ctx_.error(node, field,
                      fmt::format("no object '{}': the file defines no objects", name));
  }
  return ctx_.error(node, field, fmt::format("no object '{}'{}", name, didYouMean(name, names)));
}

/// An object name, a pattern's name (all its objects) or a list of them.
Result<std::vector<std::string>> Reader::readPicks(const YAML::Node& node,
                                                   const std::string& field) {
  std::vector<std::string> picks;
  auto add = [&](const YAML::Node& item, const std::string& item_field) -> Result<void> {
    auto name = ctx_.string(item, item_field);
    if (!name) return tl::unexpected(name.error());
    if (const auto it = groups_.find(*name); it != groups_.end()) {
      picks.insert(picks.end(), it->second.begin(), it->second.end());
      return {};
    }
    PP_TRY(requireObject(item, item_field, *name));
    picks.push_back(*name);
    return {};
  };
  if (node.IsSequence()) {
    if (node.size() == 0) return ctx_.error(node, field, "names no object");
    for (size_t i = 0; i < node.size(); ++i) PP_TRY(add(node[i], child(field, i)));
  } else {
    PP_TRY(add(node, field));
  }
  return picks;
}

Result<ReadPose> Reader::readPlacePose(const YAML::Node& node, const std::string& field) {
  return readCartesian(node, field, kToolDown, false, nullptr);
}

Result<void> Reader::readTask(const YAML::Node& node, size_t index) {
  const std::string field = child("tasks", index);
  PP_TRY(ctx_.checkKeys(node, field,
                        {"name", "pick", "place", "approach", "pallet", "via", "motion"}));
  PickPlaceTask task;
  task.line = node.Mark().is_null() ? 0 : node.Mark().line + 1;
  task.joint = motion_.joint;
  task.linear = motion_.linear;
  std::string name;
  if (node["name"]) {
    auto text = ctx_.string(node["name"], child(field, "name"));
    if (!text) return tl::unexpected(text.error());
    name = *text;
  }
  if (!node["pick"]) return ctx_.error(node, child(field, "pick"), "missing");
  auto picks = readPicks(node["pick"], child(field, "pick"));
  if (!picks) return tl::unexpected(picks.error());
  if (!node["place"]) return ctx_.error(node, child(field, "place"), "missing");

  if (const YAML::Node approach = node["approach"]) {
    const std::string afield = child(field, "approach");
    auto readDistance = [&](const YAML::Node& value, const std::string& vfield) -> Result<double> {
      auto d = ctx_.number(value, vfield);
      if (!d) return tl::unexpected(d.error());
      if (*d < 0) return ctx_.error(value, vfield, fmt::format("must be >= 0, got {:g}", *d));
      return *d * scale_.length;
    };
    if (approach.IsMap()) {
      PP_TRY(ctx_.checkKeys(approach, afield, {"pick", "place"}));
      if (approach["pick"]) {
        auto d = readDistance(approach["pick"], child(afield, "pick"));
        if (!d) return tl::unexpected(d.error());
        task.approach_pick = *d;
      }
      if (approach["place"]) {
        auto d = readDistance(approach["place"], child(afield, "place"));
        if (!d) return tl::unexpected(d.error());
        task.approach_place = *d;
      }
    } else {
      auto d = readDistance(approach, afield);
      if (!d) return tl::unexpected(d.error());
      task.approach_pick = task.approach_place = *d;
    }
  }
  if (const YAML::Node via = node["via"]) {
    const std::string vfield = child(field, "via");
    if (via.IsScalar()) {
      auto target = readTarget(via, vfield);
      if (!target) return tl::unexpected(target.error());
      task.via.push_back(*target);
    } else {
      PP_TRY(ctx_.requireSequence(via, vfield));
      for (size_t i = 0; i < via.size(); ++i) {
        auto target = readTarget(via[i], child(vfield, i));
        if (!target) return tl::unexpected(target.error());
        task.via.push_back(*target);
      }
    }
  }
  if (const YAML::Node motion = node["motion"]) {
    const std::string mfield = child(field, "motion");
    PP_TRY(ctx_.checkKeys(motion, mfield, {"joint", "linear"}));
    if (motion["joint"]) {
      PP_TRY(readJointMotion(motion["joint"], child(mfield, "joint"), task.joint));
    }
    if (motion["linear"]) {
      PP_TRY(readLinearMotion(motion["linear"], child(mfield, "linear"), task.linear));
    }
  }

  const YAML::Node place = node["place"];
  const std::string pfield = child(field, "place");
  const bool on = place.IsMap() && place["on"];
  auto label = [&](const std::string& object) {
    return name.empty() ? fmt::format("pick {}", object) : name;
  };
  if (on) {
    PP_TRY(ctx_.checkKeys(place, pfield, {"on", "xyz", "rpy"}));
    if (node["pallet"]) {
      return ctx_.error(node["pallet"], child(field, "pallet"),
                        "a pallet pattern and place.on exclude each other");
    }
    auto support = ctx_.string(place["on"], child(pfield, "on"));
    if (!support) return tl::unexpected(support.error());
    PP_TRY(requireObject(place["on"], child(pfield, "on"), *support));
    Vector3 xyz = Vector3::Zero();
    Rpy rpy;
    if (place["xyz"]) {
      auto v = ctx_.numbers(place["xyz"], child(pfield, "xyz"), 3);
      if (!v) return tl::unexpected(v.error());
      xyz = Vector3((*v)[0], (*v)[1], (*v)[2]) * scale_.length;
    }
    if (place["rpy"]) {
      auto v = ctx_.numbers(place["rpy"], child(pfield, "rpy"), 3);
      if (!v) return tl::unexpected(v.error());
      rpy = {(*v)[0] * scale_.angle, (*v)[1] * scale_.angle, (*v)[2] * scale_.angle};
    }
    if (picks->size() != 1) {
      return ctx_.error(
          node["pick"], child(field, "pick"),
          fmt::format("names {} objects; stacking on '{}' places one", picks->size(), *support));
    }
    if ((*picks)[0] == *support) {
      return ctx_.error(place["on"], child(pfield, "on"),
                        fmt::format("'{}' cannot be placed on itself", *support));
    }
    task.object = (*picks)[0];
    task.on = *support;
    const ObjectSpec* self = nullptr;
    for (const auto& object : objects_) {
      if (object.name == task.object) self = &object;
    }
    // On top: the grasp frame moved up (against its z) by this object's height.
    Pose X_SG = Pose::Identity();
    X_SG.translation() = Vector3(0, 0, -self->size.z()) + xyz;
    X_SG.linear() = rotationFromRpy(rpy);
    task.X_WG_place = X_SG;
    task.name = label(task.object);
    tasks_.push_back(task);
    return {};
  }

  auto place_pose = readPlacePose(place, pfield);
  if (!place_pose) return tl::unexpected(place_pose.error());
  if (!node["pallet"]) {
    if (picks->size() != 1) {
      return ctx_.error(node["pick"], child(field, "pick"),
                        fmt::format("names {} objects ({}) but there is one place pose; add a "
                                    "pallet pattern or one task per object",
                                    picks->size(), quoted(*picks)));
    }
    task.object = (*picks)[0];
    task.X_WG_place = place_pose->X_W;
    task.name = label(task.object);
    tasks_.push_back(task);
    return {};
  }
  auto pattern = readPattern(node["pallet"], child(field, "pallet"));
  if (!pattern) return tl::unexpected(pattern.error());
  if (static_cast<int>(picks->size()) != pattern->count()) {
    return ctx_.error(node["pick"], child(field, "pick"),
                      fmt::format("names {} object{} but the pallet has {} slot{} ({} x {} x {})",
                                  picks->size(), picks->size() == 1 ? "" : "s", pattern->count(),
                                  pattern->count() == 1 ? "" : "s", pattern->rows, pattern->columns,
                                  pattern->layers));
  }
  // Slots are filled bottom layer first, row by row; pitches along the place frame's axes.
  const Pose X_FP = place_pose->X_WF.inverse() * place_pose->X_W;
  size_t slot = 0;
  for (int layer = 0; layer < pattern->layers; ++layer) {
    for (int row = 0; row < pattern->rows; ++row) {
      for (int column = 0; column < pattern->columns; ++column, ++slot) {
        PickPlaceTask slot_task = task;
        slot_task.object = (*picks)[slot];
        Pose X_slot = Pose::Identity();
        X_slot.translation() = pattern->offset(row, column, layer);
        slot_task.X_WG_place = place_pose->X_WF * X_slot * X_FP;
        slot_task.name =
            name.empty() ? label(slot_task.object) : fmt::format("{}, slot {}", name, slot + 1);
        tasks_.push_back(slot_task);
      }
    }
  }
  return {};
}

Result<void> Reader::readTasks(const YAML::Node& tasks) {
  PP_TRY(ctx_.requireSequence(tasks, "tasks"));
  if (tasks.size() == 0) return ctx_.error(tasks, "tasks", "the list is empty");
  for (size_t i = 0; i < tasks.size(); ++i) PP_TRY(readTask(tasks[i], i));
  return {};
}

Result<void> Reader::readStep(const YAML::Node& node, size_t index) {
  const std::string field = child("program", index);
  static constexpr std::string_view kActions[] = {"movej", "movel", "grip", "release", "wait"};
  Step step;
  step.joint = motion_.joint;
  step.linear = motion_.linear;
  step.program_step = static_cast<int>(index);
  // "- grip" and "- release" may stand alone.
  if (node.IsScalar()) {
    const std::string word = node.Scalar();
    if (word == "grip" || word == "release") {
      step.kind = word == "grip" ? StageKind::Grip : StageKind::Release;
      step.duration = word == "grip" ? motion_.gripper.close : motion_.gripper.open;
      step.name = word;
      step.context = fmt::format("step {} ({})", index + 1, word);
      program_.push_back(step);
      return {};
    }
    const std::string near = yaml::suggest(word, {"grip", "release"});
    return ctx_.error(
        node, field,
        fmt::format("'{}' is not a step{}; steps are movej, movel, grip, release "
                    "and wait",
                    word, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
  }
  PP_TRY(ctx_.requireMap(node, field));
  std::vector<std::string> found;
  for (const auto action : kActions) {
    if (node[std::string(action)]) found.emplace_back(action);
  }
  if (found.size() != 1) {
    if (found.empty()) {
      // Point at a misspelt action if there is one.
      PP_TRY(ctx_.checkKeys(node, field,
                            {"movej", "movel", "grip", "release", "wait", "name", "speed",
                             "acceleration", "profile", "duration"}));
      return ctx_.error(node, field, "has no action: one of movej, movel, grip, release, wait");
    }
    return ctx_.error(
        node, field,
        fmt::format("has {} actions ({}); one step does one thing", found.size(), quoted(found)));
  }
  const std::string action = found[0];
  const std::string afield = child(field, action);
  const YAML::Node value = node[action];
  step.context = fmt::format("step {} ({})", index + 1, action);
  if (action == "movej" || action == "movel") {
    if (action == "movej") {
      PP_TRY(ctx_.checkKeys(node, field, {"movej", "name", "speed", "profile", "blend"}));
    } else {
      PP_TRY(ctx_.checkKeys(node, field, {"movel", "name", "speed", "acceleration", "profile"}));
    }
    auto target = readTarget(value, afield);
    if (!target) return tl::unexpected(target.error());
    step.kind = action == "movej" ? StageKind::Ptp : StageKind::Lin;
    step.target = *target;
    if (step.kind == StageKind::Lin && target->kind == Target::Kind::Joints) {
      // A line ends where the joint pose puts the TCP.
      step.target = Target::pose(forwardKinematics(*robot_, target->q), target->description);
    }
    step.name = fmt::format("{} {}", action,
                            value.IsScalar() ? "'" + value.Scalar() + "'" : target->description);
    // Per-move overrides, read like the motion section's.
    YAML::Node overrides(YAML::NodeType::Map);
    for (const char* key : {"speed", "acceleration", "profile", "blend"}) {
      if (node[key]) overrides[key] = node[key];
    }
    if (step.kind == StageKind::Ptp) {
      PP_TRY(readJointMotion(overrides, field, step.joint));
    } else {
      PP_TRY(readLinearMotion(overrides, field, step.linear));
    }
  } else if (action == "grip" || action == "release") {
    PP_TRY(ctx_.checkKeys(node, field, {action, "name", "duration"}));
    step.kind = action == "grip" ? StageKind::Grip : StageKind::Release;
    step.duration = action == "grip" ? motion_.gripper.close : motion_.gripper.open;
    if (!value.IsNull()) {
      auto object = ctx_.string(value, afield);
      if (!object) return tl::unexpected(object.error());
      PP_TRY(requireObject(value, afield, *object));
      step.object = *object;
    }
    step.name = step.object.empty() ? action : fmt::format("{} {}", action, step.object);
    if (node["duration"]) {
      auto t = ctx_.number(node["duration"], child(field, "duration"));
      if (!t) return tl::unexpected(t.error());
      if (*t < 0) {
        return ctx_.error(node["duration"], child(field, "duration"),
                          fmt::format("must be >= 0 s, got {:g}", *t));
      }
      step.duration = *t;
    }
  } else {
    PP_TRY(ctx_.checkKeys(node, field, {"wait", "name"}));
    auto t = ctx_.number(value, afield);
    if (!t) return tl::unexpected(t.error());
    if (!(*t > 0)) return ctx_.error(value, afield, fmt::format("must be > 0 s, got {:g}", *t));
    step.kind = StageKind::Wait;
    step.duration = *t;
    step.name = fmt::format("wait {:g} s", *t);
  }
  if (node["name"]) {
    auto name = ctx_.string(node["name"], child(field, "name"));
    if (!name) return tl::unexpected(name.error());
    step.name = *name;
  }
  program_.push_back(step);
  return {};
}

Result<void> Reader::readProgram(const YAML::Node& program) {
  PP_TRY(ctx_.requireSequence(program, "program"));
  if (program.size() == 0) return ctx_.error(program, "program", "the list is empty");
  for (size_t i = 0; i < program.size(); ++i) PP_TRY(readStep(program[i], i));
  return {};
}

Result<TaskFile> Reader::read(const YAML::Node& root) {
  if (!root || root.IsNull()) return fail(fmt::format("{}: the task file is empty", ctx_.source()));
  PP_TRY(
      ctx_.checkKeys(root, "",
                     {"name", "description", "robot", "units", "tool", "home", "objects", "table",
                      "frames", "poses", "tasks", "program", "motion", "checks", "io"}));
  PP_TRY(readUnits(root));
  auto robot = readRobot(root);
  if (!robot) return tl::unexpected(robot.error());
  robot_ = *robot;
  if (root["motion"]) PP_TRY(readMotion(root["motion"], "motion", motion_));
  PP_TRY(readChecks(root));
  PP_TRY(readFrames(root));
  PP_TRY(readPoses(root));
  PP_TRY(readHome(root));
  PP_TRY(readObjects(root));
  PP_TRY(readTable(root));
  const YAML::Node tasks = root["tasks"];
  const YAML::Node program = root["program"];
  if (tasks && program) {
    return ctx_.error(program, "program",
                      "a file holds either tasks or an explicit program, not both");
  }
  if (!tasks && !program) {
    return ctx_.error(root, "tasks", "missing: the file needs tasks or an explicit program");
  }
  if (tasks) PP_TRY(readTasks(tasks));
  if (program) PP_TRY(readProgram(program));

  PICKPLACE_TRY(const IoSettings io, readIoSection(root["io"], ctx_));  // formats/task_io.cpp
  TaskFile file{.source = ctx_.source(),
                .robot_name = root["robot"] ? root["robot"].Scalar() : kDefaultRobot,
                .robot = *robot_,
                .home = home_,
                .objects = objects_,
                .table_z = table_z_,
                .frames = frames_,
                .poses = poses_,
                .motion = motion_,
                .checks = checks_,
                .tasks = tasks_,
                .program = program_,
                .explicit_program = static_cast<bool>(program),
                .io = io};
  return file;
}

constexpr std::string_view kDefaultTask =
    R"(# The report's pick-and-place example: pick a 20 mm cube at (170, 0, 0) mm and place it at
# (0, 170, 0) mm, the tool pointing straight down, with a 50 mm approach. No tool offset: the
# TCP is the flange, as in the report.
robot: seed6r
units: {length: mm, angle: deg}
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
home: [0, 0, 0, 0, 0, 0]
objects:
  - name: cube
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
tasks:
  - pick: cube
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}
    approach: 50
motion:
  joint:   {profile: lspb, speed: 0.5}
  linear:  {profile: lspb, speed: 100}
  gripper: {close: 0.5, open: 0.5}
)";

constexpr std::string_view kExampleTask =
    R"(# A pickplace task file. Full schema: docs/task-file.md.
# Plan it:      pickplace plan THIS.yaml --json plan.json --csv plan.csv
# Simulate it:  pickplace simulate THIS.yaml --json run.json

robot: seed6r                             # a built-in robot (pickplace robot list) or a robot file
units: {length: mm, angle: deg}           # every length and angle below (the default)
tool: {xyz: [0, 0, 0], rpy: [0, 0, 0]}    # TCP in the flange frame, e.g. xyz: [0, 0, 40]
home: [0, 0, 0, 0, 0, 0]                  # joints; the cycle starts and ends here

# table: {z: -20}                         # table top; default: the bottom of the lowest object

# Work-object frames: poses can be written in them (frame: NAME).
# frames:
#   tray: {xyz: [0, 150, 0], rpy: [0, 0, 0]}

# Named poses: joints, or a TCP pose (tool down unless rpy says otherwise).
# poses:
#   ready: {joints: [0, 0, 0, 0, 0, 0]}
#   above_tray: {xyz: [0, 0, 60], frame: tray}

objects:                                  # boxes; `at` is the grasp frame: the centre of the
  - name: cube                            # top face, z pointing down into the object
    size: [20, 20, 20]
    at: {xyz: [170, 0, 0], rpy: [180, 0, 0]}
    # pattern: {rows: 2, columns: 2, pitch: [30, 30]}   # cube1..cube4 instead of one cube

tasks:                                    # each task: PTP above, LIN down, grip, LIN up,
  - pick: cube                            #            PTP above the place, LIN down, release,
    place: {xyz: [0, 170, 0], rpy: [180, 0, 0]}   #    LIN up; home at the start and the end
    approach: 50                          # back along the tool z axis, at pick and place
    # place: {on: other_cube}             # stack on another object instead
    # pallet: {rows: 2, columns: 2, layers: 1, pitch: [30, 30]}   # one task per slot
    # via: [ready]                        # joint moves between pick and place

# Or, instead of tasks, an explicit program:
# program:
#   - movej: {xyz: [170, 0, 50]}
#   - movel: {xyz: [170, 0, 0]}
#     speed: 50
#   - grip: cube
#   - movel: {xyz: [170, 0, 50]}
#   - movej: home
#   - wait: 0.5

motion:
  joint:   {profile: lspb, speed: 0.5}    # cubic|quintic|lspb|scurve; fraction of joint limits
  linear:  {profile: lspb, speed: 100}    # lspb|scurve; TCP speed, length unit per second
  gripper: {close: 0.5, open: 0.5}        # seconds
  dt: 0.001                               # sample time [s]
)";

}  // namespace

Result<TaskFile> parseTaskYaml(std::string_view text, const std::string& source,
                               const TaskReadOptions& options) {
  const yaml::Context ctx(source);
  auto root = yaml::parse(text, ctx);
  if (!root) return tl::unexpected(root.error());
  Reader reader(ctx, options);
  try {
    return reader.read(*root);
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws on a few malformed shapes (e.g. indexing a scalar); keep the position.
    return fail(fmt::format("{}: {}", ctx.where(e.mark, ""), e.msg));
  }
}

Result<TaskFile> loadTaskFile(const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return tl::unexpected(text.error());
  TaskReadOptions options;
  options.base_dir = std::filesystem::path(path).parent_path().string();
  return parseTaskYaml(*text, path, options);
}

std::string_view defaultTaskYaml() {
  return kDefaultTask;
}

std::string_view exampleTaskYaml() {
  return kExampleTask;
}

Result<TaskFile> defaultTask() {
  return parseTaskYaml(kDefaultTask, "<default program>");
}

Result<Plan> planTaskText(std::string_view text, const std::string& source,
                          const PlanOptions& options) {
  const bool blank = text.find_first_not_of(" \t\r\n") == std::string_view::npos;
  auto task =
      blank ? parseTaskYaml(defaultTaskYaml(), "<default program>") : parseTaskYaml(text, source);
  if (!task) return tl::unexpected(task.error());
  return planProgram(*task, options);
}

}  // namespace pickplace
