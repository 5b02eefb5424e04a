// Motion settings (the file's `motion`, a task's `motion`, a move's overrides) and the
// tolerances of the checks (`checks`).
#include <fmt/format.h>

#include "formats/task_reader.hpp"
#include "pickplace/core/text.hpp"
#include "pickplace/formats/document_limits.hpp"
#include "pickplace/program/planner.hpp"

namespace pickplace::task_reader {
namespace {

Result<double> readPositive(const Draft& draft, const YAML::Node& node, const std::string& field,
                            double factor) {
  PICKPLACE_TRY(const double value, draft.ctx.number(node, field));
  if (!(value > 0))
    return draft.ctx.error(node, field, fmt::format("must be > 0, got {:g}", value));
  return value * factor;
}

Result<ProfileType> readProfile(const Draft& draft, const YAML::Node& node,
                                const std::string& field) {
  PICKPLACE_TRY(const std::string text, draft.ctx.string(node, field));
  const auto profile = parseProfileType(text);
  if (!profile) {
    return draft.ctx.error(
        node, field,
        fmt::format("'{}' is not a profile: cubic, quintic, lspb or scurve", quoteInput(text)));
  }
  return *profile;
}

/// A number in [min, max] (an interval that excludes min when `open_min`), or `why`.
Result<double> readInRange(const Draft& draft, const YAML::Node& node, const std::string& field,
                           double min, double max, bool open_min, std::string_view why) {
  PICKPLACE_TRY(const double x, draft.ctx.number(node, field));
  const bool above_min = open_min ? x > min : x >= min;
  if (!(above_min && x <= max)) {
    return draft.ctx.error(node, field, fmt::format("{}, got {:g}", why, x));
  }
  return x;
}

Result<void> readGripper(const Draft& draft, const YAML::Node& gripper, const std::string& field,
                         GripperTiming& timing) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(gripper, field, {"close", "open"}));
  for (const char* key : {"close", "open"}) {
    const YAML::Node value = gripper[key];
    if (!value) continue;
    PICKPLACE_TRY(const double t, draft.ctx.number(value, child(field, key)));
    if (t < 0) {
      return draft.ctx.error(value, child(field, key), fmt::format("must be >= 0 s, got {:g}", t));
    }
    if (t > kMaxGripperSeconds) {
      return draft.ctx.error(
          value, child(field, key),
          fmt::format("must be at most {:g} s, got {:g}", kMaxGripperSeconds, t));
    }
    (std::string_view(key) == "close" ? timing.close : timing.open) = t;
  }
  return {};
}

}  // namespace

Result<double> readZone(const Draft& draft, const YAML::Node& node, const std::string& field) {
  constexpr std::string_view kWhat = "a zone radius >= 0 in the file's length unit, or 'fine'";
  if (node.IsScalar() && node.Scalar() == "fine") return 0.0;
  if (!node.IsScalar()) return draft.ctx.error(node, field, fmt::format("expected {}", kWhat));
  const auto value = draft.ctx.number(node, field);
  if (!value) {
    return draft.ctx.error(node, field, fmt::format("expected {}, got '{}'", kWhat, node.Scalar()));
  }
  if (*value < 0)
    return draft.ctx.error(node, field, fmt::format("expected {}, got {:g}", kWhat, *value));
  return *value * draft.scale.length;
}

Result<void> readJointMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                             JointMotion& joint) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(node, field, {"profile", "speed", "blend"}));
  if (const YAML::Node profile = node["profile"]) {
    PICKPLACE_TRY(joint.profile, readProfile(draft, profile, child(field, "profile")));
  }
  if (const YAML::Node speed = node["speed"]) {
    PICKPLACE_TRY(joint.speed, readInRange(draft, speed, child(field, "speed"), 0, 1, true,
                                           "is a fraction of the joint limits in (0, 1]"));
  }
  if (const YAML::Node blend = node["blend"]) {
    PICKPLACE_TRY(joint.blend,
                  readInRange(draft, blend, child(field, "blend"), 0, 0.5, true,
                              "is the blend time as a fraction of the move in (0, 0.5]"));
  }
  if (joint.blend && joint.profile != ProfileType::Lspb) {
    return draft.ctx.error(
        node["blend"] ? node["blend"] : node, child(field, "blend"),
        fmt::format("a blend belongs to the lspb profile, not {}", profileTypeName(joint.profile)));
  }
  return {};
}

Result<void> readLinearMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                              LinearMotion& linear) {
  PICKPLACE_CHECK(
      draft.ctx.checkKeys(node, field, {"profile", "speed", "acceleration", "rotation_speed"}));
  if (const YAML::Node value = node["profile"]) {
    PICKPLACE_TRY(const ProfileType profile, readProfile(draft, value, child(field, "profile")));
    if (profile != ProfileType::Lspb && profile != ProfileType::SCurve) {
      return draft.ctx.error(value, child(field, "profile"),
                             fmt::format("a straight-line move takes lspb or scurve, not {}",
                                         profileTypeName(profile)));
    }
    linear.profile = profile;
  }
  const double length = draft.scale.length;
  if (const YAML::Node value = node["speed"]) {
    PICKPLACE_TRY(linear.speed, readPositive(draft, value, child(field, "speed"), length));
  }
  if (const YAML::Node value = node["acceleration"]) {
    PICKPLACE_TRY(linear.acceleration,
                  readPositive(draft, value, child(field, "acceleration"), length));
  }
  if (const YAML::Node value = node["rotation_speed"]) {
    PICKPLACE_TRY(linear.rotation_speed,
                  readPositive(draft, value, child(field, "rotation_speed"), draft.scale.angle));
  }
  return {};
}

Result<void> readMotion(const Draft& draft, const YAML::Node& node, const std::string& field,
                        MotionSettings& motion) {
  PICKPLACE_CHECK(draft.ctx.checkKeys(node, field, {"joint", "linear", "gripper", "dt", "zone"}));
  if (const YAML::Node joint = node["joint"]) {
    PICKPLACE_CHECK(readJointMotion(draft, joint, child(field, "joint"), motion.joint));
  }
  if (const YAML::Node linear = node["linear"]) {
    PICKPLACE_CHECK(readLinearMotion(draft, linear, child(field, "linear"), motion.linear));
  }
  if (const YAML::Node gripper = node["gripper"]) {
    PICKPLACE_CHECK(readGripper(draft, gripper, child(field, "gripper"), motion.gripper));
  }
  if (const YAML::Node dt = node["dt"]) {
    PICKPLACE_TRY(motion.dt,
                  readInRange(draft, dt, child(field, "dt"), kMinSampleTime, kMaxSampleTime, false,
                              fmt::format("the sample time must lie in [{:g}, {:g}] s",
                                          kMinSampleTime, kMaxSampleTime)));
  }
  if (const YAML::Node zone = node["zone"]) {
    PICKPLACE_TRY(motion.zone, readZone(draft, zone, child(field, "zone")));
  }
  return {};
}

Result<void> readChecks(Draft& draft, const YAML::Node& root) {
  const YAML::Node checks = root["checks"];
  if (!checks) return {};
  PICKPLACE_CHECK(draft.ctx.checkKeys(checks, "checks",
                                      {"attach_distance", "attach_angle", "support_distance"}));
  struct Tolerance {
    const char* key;
    double* value;
    double factor;
  };
  const Tolerance tolerances[] = {
      {"attach_distance", &draft.checks.attach_distance, draft.scale.length},
      {"attach_angle", &draft.checks.attach_angle, draft.scale.angle},
      {"support_distance", &draft.checks.support_distance, draft.scale.length},
  };
  for (const Tolerance& t : tolerances) {
    if (const YAML::Node value = checks[t.key]) {
      PICKPLACE_TRY(*t.value,
                    readPositive(draft, value, fmt::format("checks.{}", t.key), t.factor));
    }
  }
  return {};
}

}  // namespace pickplace::task_reader
