// The URDF reader: urdfdom parses the XML (its messages captured, not printed), then the serial
// chain from the root link to the tip becomes a general chain (ChainJoint per moving joint, the
// fixed joints folded into the next joint's origin or into X_6F), with the limits the URDF
// gives and the side file's (or the documented defaults) for acceleration and jerk.
#include <console_bridge/console.h>
#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>

#include "formats/urdf_reader.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/atomic_file.hpp"

namespace pickplace {
namespace urdf_reader {

Pose toPose(const urdf::Pose& pose) {
  Pose X = Pose::Identity();
  X.translation() << pose.position.x, pose.position.y, pose.position.z;
  const Quaternion q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

}  // namespace urdf_reader

namespace {

using urdf_reader::toPose;
using urdf_reader::UrdfChain;

/// Documented defaults (docs/robot-file.md): where the URDF gives no velocity, and the
/// acceleration and jerk limits a URDF never has, as multiples of the velocity limit.
constexpr double kDefaultRevoluteVelocity = kPi / 2;  // rad/s
constexpr double kDefaultPrismaticVelocity = 0.25;    // m/s
constexpr double kAccelerationPerVelocity = 3.0;      // 1/s: max_acceleration = 3 max_velocity
constexpr double kJerkPerVelocity = 30.0;             // 1/s^2: max_jerk = 30 max_velocity
constexpr double kContinuousLimit = 2 * kPi;          // rad: a continuous joint's +-limit

/// urdfdom reports through console_bridge (it would print on stderr): collected here instead.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level == console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors, warnings;
};

Error urdfError(const std::string& source, const std::string& field, const std::string& reason) {
  ErrorLocation location;
  location.file = source;
  location.field = field;
  const std::string where = field.empty() ? source : fmt::format("{}: {}", source, field);
  return Error{ErrorKind::BadInput, fmt::format("{}: {}", where, reason), location};
}

std::string jointField(const urdf::Joint& joint) {
  return fmt::format("joint '{}'", joint.name);
}

/// The offset of the first byte that breaks UTF-8, or npos. TinyXML 2.6.2 (under urdfdom) steps
/// over a multi-byte lead by its length without looking: a lead at the end of the text reads past
/// it (found by fuzz_urdf), so only well-formed UTF-8 reaches it.
size_t firstBadUtf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const size_t length = lead < 0x80           ? 1
                          : (lead >> 5) == 0x6  ? 2
                          : (lead >> 4) == 0xE  ? 3
                          : (lead >> 3) == 0x1E ? 4
                                                : 0;
    if (length == 0 || i + length > text.size()) return i;
    for (size_t k = 1; k < length; ++k) {
      if ((static_cast<unsigned char>(text[i + k]) >> 6) != 0x2) return i;
    }
    i += length;
  }
  return std::string_view::npos;
}

Result<urdf::ModelInterfaceSharedPtr> parseXml(std::string_view text, const std::string& source,
                                               std::vector<std::string>& warnings) {
  if (const size_t bad = firstBadUtf8(text); bad != std::string_view::npos) {
    return tl::unexpected(urdfError(
        source, "", fmt::format("is not UTF-8 text: a broken byte sequence at byte {}", bad)));
  }
  static std::mutex console_mutex;  // the output handler is process-wide
  std::lock_guard lock(console_mutex);
  CapturedLog log;
  console_bridge::useOutputHandler(&log);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(std::string(text));
  } catch (const std::exception& e) {
    log.errors.emplace_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  for (const std::string& w : log.warnings) warnings.push_back(fmt::format("{}: {}", source, w));
  if (!model) {
    const std::string reason = log.errors.empty() ? "not a URDF urdfdom can read"
                                                  : fmt::format("{}", fmt::join(log.errors, "; "));
    return tl::unexpected(urdfError(source, "", fmt::format("cannot read the URDF: {}", reason)));
  }
  return model;
}

/// urdfdom builds the tree from the joints' parent and child names and does not refuse every
/// loop (the fuzzer found one): a link whose chain of parents does not reach the root within as
/// many steps as there are links is in a cycle, and pathTo would walk it for ever.
Result<void> refuseCycles(const urdf::ModelInterface& model, const std::string& source) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  for (const auto& link : links) {
    std::size_t steps = 0;
    for (urdf::LinkConstSharedPtr at = link; at && at->parent_joint; at = at->getParent()) {
      if (++steps > links.size()) {
        // The links of a cycle own each other (child_links holds shared_ptrs): cut every
        // link's edges so the model is freed with the refusal instead of leaking.
        for (const auto& each : links) {
          each->child_links.clear();
          each->child_joints.clear();
        }
        return tl::unexpected(
            urdfError(source, "",
                      fmt::format("the links form a cycle through link '{}' (a URDF is a tree)",
                                  link->name)));
      }
    }
  }
  return {};
}

/// The joints from the root to `link`, root first (refuseCycles has run).
std::vector<urdf::JointConstSharedPtr> pathTo(const urdf::LinkConstSharedPtr& link) {
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr at = link; at && at->parent_joint; at = at->getParent()) {
    path.push_back(at->parent_joint);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<std::string> movingJoints(const std::vector<urdf::JointConstSharedPtr>& path) {
  std::vector<std::string> names;
  for (const auto& joint : path) {
    if (joint->type != urdf::Joint::FIXED) names.push_back(joint->name);
  }
  return names;
}

bool isStrictPrefix(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return a.size() < b.size() && std::equal(a.begin(), a.end(), b.begin());
}

/// The tip: the one given, the only leaf, or the end of the only longest chain of moving joints
/// (leaves that hang off it by fixed joints only, as ROS's base, ee_link and tool0 frames, do
/// not make another chain; several of them after the last joint: that joint's link, warned).
Result<urdf::LinkConstSharedPtr> findTip(const urdf::ModelInterface& model,
                                         const std::string& source, const UrdfOptions& options,
                                         std::vector<std::string>& warnings) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::sort(links.begin(), links.end(),
            [](const auto& a, const auto& b) { return a->name < b->name; });
  if (!options.tip.empty()) {
    if (auto tip = model.getLink(options.tip)) return urdf::LinkConstSharedPtr(tip);
    std::vector<std::string> names;
    for (const auto& link : links) names.push_back(link->name);
    return tl::unexpected(urdfError(
        source, "",
        fmt::format("--tip {}: no such link (links: {})", options.tip, fmt::join(names, ", "))));
  }
  std::vector<urdf::LinkConstSharedPtr> leaves;
  for (const auto& link : links) {
    if (link->child_joints.empty()) leaves.push_back(link);
  }
  if (leaves.size() == 1) return leaves.front();
  std::vector<std::vector<std::string>> chains;
  for (const auto& leaf : leaves) chains.push_back(movingJoints(pathTo(leaf)));
  std::vector<size_t> longest;  // leaves whose chain is no prefix of another leaf's
  for (size_t i = 0; i < leaves.size(); ++i) {
    const bool prefix = std::any_of(chains.begin(), chains.end(), [&](const auto& other) {
      return isStrictPrefix(chains[i], other);
    });
    if (!prefix) longest.push_back(i);
  }
  std::vector<std::string> tip_names;
  for (const auto& leaf : leaves) tip_names.push_back(leaf->name);
  const bool one_chain =
      !longest.empty() && std::all_of(longest.begin(), longest.end(), [&](size_t i) {
        return chains[i] == chains[longest.front()];
      });
  if (!one_chain || chains[longest.front()].empty()) {
    return tl::unexpected(urdfError(
        source, "",
        fmt::format("the URDF is a tree with several tips ({}): --tip LINK names the chain's "
                    "last link",
                    fmt::join(tip_names, ", "))));
  }
  if (longest.size() == 1) return leaves[longest.front()];
  const std::string& last_joint = chains[longest.front()].back();
  const auto joint = model.getJoint(last_joint);
  auto tip = model.getLink(joint->child_link_name);
  std::vector<std::string> after;
  for (size_t i : longest) after.push_back(leaves[i]->name);
  warnings.push_back(fmt::format(
      "{}: several tips after joint '{}' ({}): the chain ends at its link '{}' (--tip LINK picks "
      "another)",
      source, last_joint, fmt::join(after, ", "), tip->name));
  return urdf::LinkConstSharedPtr(tip);
}

/// The joint's limits from the URDF; acceleration and jerk are filled later.
Result<JointLimits> readLimits(const urdf::Joint& joint, const std::string& source,
                               std::vector<std::string>& defaulted_velocity) {
  JointLimits limits;
  const bool prismatic = joint.type == urdf::Joint::PRISMATIC;
  const auto& urdf_limits = joint.limits;
  if (joint.type == urdf::Joint::CONTINUOUS) {
    limits.min = -kContinuousLimit;
    limits.max = kContinuousLimit;
  } else {
    if (!urdf_limits) return tl::unexpected(urdfError(source, jointField(joint), "has no <limit>"));
    limits.min = urdf_limits->lower;
    limits.max = urdf_limits->upper;
    if (!(limits.min <= limits.max)) {
      return tl::unexpected(urdfError(
          source, jointField(joint),
          fmt::format("<limit> lower ({}) is greater than upper ({})", limits.min, limits.max)));
    }
  }
  limits.max_velocity = urdf_limits ? urdf_limits->velocity : 0.0;
  if (!(limits.max_velocity > 0) || !std::isfinite(limits.max_velocity)) {
    limits.max_velocity = prismatic ? kDefaultPrismaticVelocity : kDefaultRevoluteVelocity;
    defaulted_velocity.push_back(joint.name);
  }
  return limits;
}

/// The moving joint as a chain joint, after the fixed transforms `pending` since the last one.
Result<JointSpec> readMovingJoint(const urdf::Joint& joint, const Pose& pending,
                                  const std::string& source,
                                  std::vector<std::string>& defaulted_velocity) {
  if (joint.mimic) {
    return tl::unexpected(urdfError(
        source, jointField(joint),
        fmt::format("mimics joint '{}': pickplace moves every joint of the chain on its own "
                    "and does not support mimic joints",
                    joint.mimic->joint_name)));
  }
  JointSpec spec;
  spec.name = joint.name;
  spec.chain.origin = pending * toPose(joint.parent_to_joint_origin_transform);
  spec.chain.axis = Vector3(joint.axis.x, joint.axis.y, joint.axis.z);
  if (!(spec.chain.axis.norm() > 1e-9)) {
    return tl::unexpected(urdfError(source, jointField(joint), "<axis> is zero"));
  }
  spec.chain.type =
      joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
  PICKPLACE_TRY(spec.limits, readLimits(joint, source, defaulted_velocity));
  return spec;
}

/// Acceleration and jerk from the side file or the defaults (warned), velocity overrides.
Result<void> applySideLimits(const UrdfOptions& options, const std::string& source, RobotSpec& spec,
                             std::vector<std::string>& warnings) {
  std::vector<std::string> names;
  std::vector<bool> prismatic;
  for (const JointSpec& joint : spec.joints) {
    names.push_back(joint.name);
    prismatic.push_back(joint.chain.type == JointType::Prismatic);
  }
  urdf_reader::SideLimits side;
  if (!options.limits_yaml.empty()) {
    PICKPLACE_TRY(side, urdf_reader::parseSideLimits(options.limits_yaml, options.limits_source,
                                                     names, prismatic));
  }
  std::vector<std::string> defaulted;
  for (JointSpec& joint : spec.joints) {
    auto it = side.joints.find(joint.name);
    const urdf_reader::SideLimits::Joint given =
        it != side.joints.end() ? it->second : urdf_reader::SideLimits::Joint{};
    JointLimits& limits = joint.limits;
    if (given.max_velocity > 0) limits.max_velocity = given.max_velocity;
    // `defaults` are in the angle unit: revolute joints only.
    const bool revolute = joint.chain.type == JointType::Revolute;
    const double acceleration = given.max_acceleration > 0 ? given.max_acceleration
                                : revolute                 ? side.defaults.max_acceleration
                                                           : 0.0;
    const double jerk = given.max_jerk > 0 ? given.max_jerk
                        : revolute         ? side.defaults.max_jerk
                                           : 0.0;
    if (!(acceleration > 0) || !(jerk > 0)) defaulted.push_back(joint.name);
    limits.max_acceleration =
        acceleration > 0 ? acceleration : kAccelerationPerVelocity * limits.max_velocity;
    limits.max_jerk = jerk > 0 ? jerk : kJerkPerVelocity * limits.max_velocity;
  }
  if (!defaulted.empty()) {
    warnings.push_back(fmt::format(
        "{}: no acceleration or jerk limit for joint{} {} (a URDF has none; {} can give them): "
        "using max_acceleration = 3 x max_velocity per s and max_jerk = 30 x max_velocity "
        "per s^2",
        source, defaulted.size() == 1 ? "" : "s", fmt::join(defaulted, ", "),
        options.limits_source.empty() ? urdfLimitsPath(source) : options.limits_source));
  }
  return {};
}

}  // namespace

bool namesUrdfFile(std::string_view path) {
  return path.ends_with(".urdf") || path.ends_with(".URDF");
}

std::string urdfLimitsPath(const std::string& urdf_path) {
  std::filesystem::path path(urdf_path);
  path.replace_extension(".limits.yaml");
  return path.string();
}

Result<UrdfRobot> parseUrdf(std::string_view text, const std::string& source,
                            const UrdfOptions& options) {
  std::vector<std::string> warnings;
  PICKPLACE_TRY(const urdf::ModelInterfaceSharedPtr model, parseXml(text, source, warnings));
  if (auto acyclic = refuseCycles(*model, source); !acyclic) return tl::unexpected(acyclic.error());
  PICKPLACE_TRY(const urdf::LinkConstSharedPtr tip, findTip(*model, source, options, warnings));
  UrdfChain chain;
  chain.joints = pathTo(tip);
  chain.root = model->getRoot()->name;
  chain.tip = tip->name;

  RobotSpec spec;
  spec.form = ChainForm::General;
  spec.name = model->getName();
  spec.source_file = source;
  spec.root_link = chain.root;
  spec.tip_link = chain.tip;
  Pose pending = Pose::Identity();  // the fixed joints since the last moving one
  std::vector<std::string> defaulted_velocity;
  for (const auto& joint : chain.joints) {
    switch (joint->type) {
      case urdf::Joint::FIXED:
        pending = pending * toPose(joint->parent_to_joint_origin_transform);
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        PICKPLACE_TRY(JointSpec spec_joint,
                      readMovingJoint(*joint, pending, source, defaulted_velocity));
        spec.joints.push_back(std::move(spec_joint));
        pending = Pose::Identity();
        break;
      }
      default:
        return tl::unexpected(urdfError(
            source, jointField(*joint),
            "is floating, planar or of an unknown type: the chain takes revolute, continuous, "
            "prismatic and fixed joints"));
    }
  }
  spec.X_6F = pending;
  if (spec.joints.size() != static_cast<size_t>(kDof)) {
    std::vector<std::string> names;
    for (const JointSpec& joint : spec.joints) names.push_back(joint.name);
    return tl::unexpected(urdfError(
        source, "",
        fmt::format("the chain from link '{}' to link '{}' has {} moving joint{}{}: pickplace "
                    "plans for 6-DOF arms and needs exactly {} (--tip LINK picks another chain)",
                    chain.root, chain.tip, names.size(), names.size() == 1 ? "" : "s",
                    names.empty() ? "" : fmt::format(" ({})", fmt::join(names, ", ")), kDof)));
  }
  if (!defaulted_velocity.empty()) {
    warnings.push_back(fmt::format(
        "{}: no velocity limit for joint{} {}: using {} rad/s (revolute) or {} m/s (prismatic)",
        source, defaulted_velocity.size() == 1 ? "" : "s", fmt::join(defaulted_velocity, ", "),
        kDefaultRevoluteVelocity, kDefaultPrismaticVelocity));
  }
  PICKPLACE_CHECK(applySideLimits(options, source, spec, warnings));
  JointVector home = JointVector::Zero();  // 0 where the limits allow it
  for (int i = 0; i < kDof; ++i) {
    const JointLimits& limits = spec.joints[static_cast<size_t>(i)].limits;
    home[i] = std::clamp(0.0, limits.min, limits.max);
  }
  spec.named_poses["home"] = home;
  urdf_reader::readLinkGeometry(*model, chain, source, options, spec, warnings);
  auto robot = RobotModel::create(std::move(spec));
  if (!robot) return tl::unexpected(urdfError(source, "", robot.error().message));
  return UrdfRobot{std::move(*robot), std::move(warnings)};
}

Result<UrdfRobot> loadUrdfFile(const std::string& path, UrdfOptions options) {
  PICKPLACE_TRY(const std::string text, readTextFile(path));
  if (options.limits_yaml.empty()) {
    const std::string side = urdfLimitsPath(path);
    std::error_code ec;
    if (std::filesystem::is_regular_file(side, ec)) {
      PICKPLACE_TRY(options.limits_yaml, readTextFile(side));
      options.limits_source = side;
    }
  }
  return parseUrdf(text, path, options);
}

}  // namespace pickplace
