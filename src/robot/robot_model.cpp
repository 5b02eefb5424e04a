#include "pickplace/robot/robot_model.hpp"

#include <fmt/format.h>

#include <algorithm>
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

Result<void> checkFrame(const std::string& field, const Pose& X) {
  if (!X.matrix().allFinite()) return fail(fmt::format("{}: must be finite", field));
  if (!isRotation(X.linear())) return fail(fmt::format("{}: rotation is not orthonormal", field));
  return {};
}

/// A general chain's joint: a finite frame and a unit axis (made unit here).
Result<void> checkChainJoint(size_t index, JointSpec& joint) {
  const std::string where = jointLabel(index, joint);
  PICKPLACE_CHECK(checkFrame(where + ": origin", joint.chain.origin));
  const double norm = joint.chain.axis.norm();
  if (!std::isfinite(norm) || norm < 1e-9) {
    return fail(fmt::format("{}: the axis must be a finite, non-zero vector", where));
  }
  joint.chain.axis /= norm;
  return {};
}

/// Exact zeros for the right angles DH tables are made of keep FK free of 1e-17 noise.
double cosOfDhAngle(double angle) {
  return std::abs(std::abs(angle) - kPi / 2) < 1e-15 ? 0.0 : std::cos(angle);
}
double sinOfDhAngle(double angle) {
  return std::abs(angle) < 1e-15 ? 0.0 : std::sin(angle);
}

/// RotX(alpha) with the exact zeros of the FK path's packed rows.
Pose dhRotX(double angle) {
  Pose X = Pose::Identity();
  const double c = cosOfDhAngle(angle), s = sinOfDhAngle(angle);
  X.linear() << 1, 0, 0, 0, c, -s, 0, s, c;
  return X;
}

/// The axis index k when `axis` is +-e_k exactly, else -1.
int unitAxisIndex(const Vector3& axis, double& sign) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(axis[k]) - 1.0) < 1e-15 && axis.norm() - std::abs(axis[k]) < 1e-15) {
      sign = axis[k] < 0 ? -1.0 : 1.0;
      return k;
    }
  }
  return -1;
}

}  // namespace

void dhToChain(DhConvention convention, std::vector<JointSpec>& joints, Pose& X_6F) {
  // Modified: RotX(alpha) TransX(a) RotZ(offset) TransZ(d) RotZ(q), since RotZ(q) commutes with
  // TransZ(d). Standard: the product of RotZ(q + offset) T_i, T_i = TransZ(d) TransX(a)
  // RotX(alpha), regrouped as RotZ(offset_1) RotZ(q_1) [T_1 RotZ(offset_2)] RotZ(q_2) ... T_6.
  Pose previous = Pose::Identity();  // standard: T_{i-1}
  for (JointSpec& joint : joints) {
    const DhRow& dh = joint.dh;
    joint.chain = ChainJoint{};
    if (convention == DhConvention::Modified) {
      joint.chain.origin = dhRotX(dh.alpha) * transX(dh.a) * rotZ(dh.theta_offset) * transZ(dh.d);
    } else {
      joint.chain.origin = previous * rotZ(dh.theta_offset);
      previous = transZ(dh.d) * transX(dh.a) * dhRotX(dh.alpha);
    }
  }
  X_6F = previous;
}

RobotModel::RobotModel(RobotSpec spec) : spec_(std::move(spec)) {
  tool_is_flange_ = spec_.X_FT.matrix() == Eigen::Matrix4d::Identity();
  const bool dh = spec_.form == ChainForm::Dh;
  if (dh) dhToChain(spec_.convention, spec_.joints, spec_.X_6F);
  for (size_t i = 0; i < spec_.joints.size() && i < packed_.size(); ++i) {
    const JointSpec& joint = spec_.joints[i];
    if (dh) {
      const DhRow& row = joint.dh;
      packed_[i].cos_alpha = cosOfDhAngle(row.alpha);
      packed_[i].sin_alpha = sinOfDhAngle(row.alpha);
      packed_[i].a = row.a;
      packed_[i].d = row.d;
      packed_[i].theta_offset = row.theta_offset;
      chain_length_ += std::abs(row.a) + std::abs(row.d);
      reach_bound_ += std::hypot(row.a, row.d);
    } else {
      const double length = joint.chain.origin.translation().norm();
      chain_length_ += length;
      reach_bound_ += length;
      if (joint.chain.type == JointType::Prismatic) {
        reach_bound_ += std::max(std::abs(joint.limits.min), std::abs(joint.limits.max));
      }
    }
    PackedJoint& packed = packed_joints_[i];
    packed.R = joint.chain.origin.linear();
    packed.p = joint.chain.origin.translation();
    packed.axis = joint.chain.axis;
    packed.prismatic = joint.chain.type == JointType::Prismatic;
    const int k = unitAxisIndex(packed.axis, packed.sign);
    // A turn about e_z mixes columns (0, 1), about e_x (1, 2), about e_y (2, 0).
    if (k >= 0) {
      packed.u = (k + 1) % 3;
      packed.v = (k + 2) % 3;
    }
  }
  if (!dh) {
    const double length = spec_.X_6F.translation().norm();
    chain_length_ += length;
    reach_bound_ += length;
  }
}

Result<RobotModel> RobotModel::create(RobotSpec spec) {
  if (spec.joints.size() != static_cast<size_t>(kDof)) {
    return fail(fmt::format("robot {}: needs exactly {} joints, has {}", spec.name, kDof,
                            spec.joints.size()));
  }
  for (size_t i = 0; i < spec.joints.size(); ++i) {
    if (auto ok = checkJoint(i, spec.joints[i]); !ok) return tl::unexpected(ok.error());
    if (spec.form == ChainForm::General) PICKPLACE_CHECK(checkChainJoint(i, spec.joints[i]));
  }
  if (auto ok = checkFrame("base", spec.X_WB); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkFrame("tool", spec.X_FT); !ok) return tl::unexpected(ok.error());
  if (auto ok = checkFrame("flange", spec.X_6F); !ok) return tl::unexpected(ok.error());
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

Result<RobotModel> asGeneralChain(const RobotModel& model) {
  RobotSpec spec = model.spec();  // its chain and X_6F are filled for DH models too
  spec.form = ChainForm::General;
  return RobotModel::create(std::move(spec));
}

Result<RobotModel> RobotModel::withFrames(const Pose& X_WB, const Pose& X_FT) const {
  RobotSpec spec = spec_;
  spec.X_WB = X_WB;
  spec.X_FT = X_FT;
  return create(std::move(spec));
}

}  // namespace pickplace
