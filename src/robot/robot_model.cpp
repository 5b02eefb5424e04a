#include "pickplace/robot/robot_model.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

std::string jointLabel(size_t index, const JointSpec& joint) {
  return joint.name.empty() ? fmt::format("joint {}", index + 1)
                            : fmt::format("joint {} ({})", index + 1, joint.name);
}

Result<void> checkFinite(const std::string& where, const char* field, double value) {
  if (!std::isfinite(value))
    return fail(fmt::format("{}: {} must be a finite number", where, field));
  return {};
}

Result<void> checkPositive(const std::string& where, const char* field, double value) {
  if (auto ok = checkFinite(where, field, value); !ok) return ok;
  if (!(value > 0)) return fail(fmt::format("{}: {} must be > 0, got {}", where, field, value));
  return {};
}

Result<void> checkJoint(size_t index, const JointSpec& joint) {
  const std::string where = jointLabel(index, joint);
  const DhRow& dh = joint.dh;
  const JointLimits& lim = joint.limits;
  for (auto [field, value] : {std::pair{"alpha", dh.alpha}, std::pair{"a", dh.a},
                              std::pair{"d", dh.d}, std::pair{"theta_offset", dh.theta_offset},
                              std::pair{"min", lim.min}, std::pair{"max", lim.max}}) {
    if (auto ok = checkFinite(where, field, value); !ok) return ok;
  }
  if (lim.min > lim.max) {
    return fail(
        fmt::format("{}: min ({} rad) is greater than max ({} rad)", where, lim.min, lim.max));
  }
  for (auto [field, value] :
       {std::pair{"max_velocity", lim.max_velocity},
        std::pair{"max_acceleration", lim.max_acceleration}, std::pair{"max_jerk", lim.max_jerk}}) {
    if (auto ok = checkPositive(where, field, value); !ok) return ok;
  }
  if (auto ok = checkFinite(where, "link_radius", joint.link_radius); !ok) return ok;
  if (joint.link_radius < 0) {
    return fail(fmt::format("{}: link_radius must be >= 0 (0: the default), got {}", where,
                            joint.link_radius));
  }
  return {};
}

Result<void> checkFrame(const char* field, const Pose& X) {
  if (!X.matrix().allFinite()) return fail(fmt::format("{}: must be finite", field));
  if (!isRotation(X.linear())) return fail(fmt::format("{}: rotation is not orthonormal", field));
  return {};
}

}  // namespace

RobotModel::RobotModel(RobotSpec spec) : spec_(std::move(spec)) {
  for (size_t i = 0; i < spec_.joints.size() && i < packed_.size(); ++i) {
    const DhRow& dh = spec_.joints[i].dh;
    // Exact zeros for the right angles DH tables are made of keep FK free of 1e-17 noise.
    packed_[i].cos_alpha =
        std::abs(std::abs(dh.alpha) - kPi / 2) < 1e-15 ? 0.0 : std::cos(dh.alpha);
    packed_[i].sin_alpha = std::abs(dh.alpha) < 1e-15 ? 0.0 : std::sin(dh.alpha);
    packed_[i].a = dh.a;
    packed_[i].d = dh.d;
    packed_[i].theta_offset = dh.theta_offset;
  }
}

Result<RobotModel> RobotModel::create(RobotSpec spec) {
  if (spec.joints.size() != static_cast<size_t>(kDof)) {
    return fail(fmt::format("robot {}: needs exactly {} joints, has {}", spec.name, kDof,
                            spec.joints.size()));
  }
  for (size_t i = 0; i < spec.joints.size(); ++i) {
    if (auto ok = checkJoint(i, spec.joints[i]); !ok) return tl::unexpected(ok.error());
  }
  if (auto ok = checkFrame("base", spec.X_WB); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkFrame("tool", spec.X_FT); !ok) return tl::unexpected(ok.error());
  if (!spec.named_poses.contains("home")) spec.named_poses["home"] = JointVector::Zero();
  for (const auto& pair : spec.collision_ignore) {
    for (const int link : pair) {
      if (link < 0 || link > kDof) {
        return fail(fmt::format("robot {}: collision.ignore names link {}: links are 0 to {}",
                                spec.name, link, kDof));
      }
    }
  }
  RobotModel model(std::move(spec));
  for (const auto& [pose_name, q] : model.spec_.named_poses) {
    if (!q.allFinite()) return fail(fmt::format("pose {}: must be finite", pose_name));
    for (int i = 0; i < kDof; ++i) {
      const auto& lim = model.limits(i);
      if (q[i] < lim.min - 1e-12 || q[i] > lim.max + 1e-12) {
        return fail(fmt::format("pose {}: {} value {} rad is outside [{}, {}] rad", pose_name,
                                jointLabel(static_cast<size_t>(i), model.joint(i)), q[i], lim.min,
                                lim.max));
      }
    }
  }
  return model;
}

#define PICKPLACE_JOINT_VECTOR(method, field)              \
  JointVector RobotModel::method() const {                 \
    JointVector v;                                         \
    for (int i = 0; i < kDof; ++i) v[i] = limits(i).field; \
    return v;                                              \
  }
PICKPLACE_JOINT_VECTOR(minPositions, min)
PICKPLACE_JOINT_VECTOR(maxPositions, max)
PICKPLACE_JOINT_VECTOR(maxVelocities, max_velocity)
PICKPLACE_JOINT_VECTOR(maxAccelerations, max_acceleration)
PICKPLACE_JOINT_VECTOR(maxJerks, max_jerk)
#undef PICKPLACE_JOINT_VECTOR

bool RobotModel::withinLimits(const JointVector& q, double tol) const {
  for (int i = 0; i < kDof; ++i) {
    if (!(q[i] >= limits(i).min - tol && q[i] <= limits(i).max + tol)) return false;
  }
  return true;
}

Result<RobotModel> RobotModel::withFrames(const Pose& X_WB, const Pose& X_FT) const {
  RobotSpec spec = spec_;
  spec.X_WB = X_WB;
  spec.X_FT = X_FT;
  return create(std::move(spec));
}

}  // namespace pickplace
