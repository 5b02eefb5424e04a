// The line planner's first pass: everything in the request checked once, at the boundary, and
// the IK branch of the start configuration, which the whole line keeps.
#include <fmt/format.h>

#include <cmath>
#include <utility>

#include "motion/lin_passes.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace::detail {
namespace {

constexpr double kStartTolerance = 1e-6;  ///< m and rad: start configuration vs `from`

Result<void> validatePose(const Pose& X, const char* what) {
  if (!X.matrix().allFinite()) return fail(fmt::format("lin: the {} pose is not finite", what));
  if (!isRotation(X.linear(), 1e-6))
    return fail(fmt::format("lin: the {} pose's rotation is not orthonormal", what));
  return {};
}

Result<void> validateLimits(const CartesianLimits& L) {
  const std::pair<const char*, double> limits[] = {
      {"speed [m/s]", L.speed},
      {"acceleration [m/s^2]", L.acceleration},
      {"jerk [m/s^3]", L.jerk},
      {"rotation speed [rad/s]", L.rotation_speed},
      {"rotation acceleration [rad/s^2]", L.rotation_acceleration},
      {"rotation jerk [rad/s^3]", L.rotation_jerk}};
  for (const auto& [name, value] : limits)
    if (!(std::isfinite(value) && value > 0))
      return fail(fmt::format("lin: TCP {} must be > 0, got {}", name, value));
  return {};
}

/// The start configuration: finite, within the limits, at the start pose.
Result<void> validateStart(const RobotModel& model, const CartesianMoveRequest& r) {
  if (!r.start.allFinite()) return fail("lin: the start configuration is not finite");
  if (!model.withinLimits(r.start, 1e-9))
    return fail("lin: the start configuration is outside the joint limits");
  const Pose X0 = forwardKinematics(model, r.start);
  const double dp = (X0.translation() - r.from.translation()).norm();
  const double da = rotationAngleBetween(X0.linear(), r.from.linear());
  if (dp > kStartTolerance || da > kStartTolerance)
    return fail(fmt::format(
        "lin: the start configuration is not at the start pose (off by {:.4f} mm and {:.4f} "
        "deg)",
        dp * 1e3, da * 180 / 3.14159265358979323846));
  return {};
}

}  // namespace

Result<void> checkLinRequest(const RobotModel& model, const CartesianMoveRequest& r) {
  PICKPLACE_CHECK(validatePose(r.from, "start"));
  PICKPLACE_CHECK(validatePose(r.to, "goal"));
  if (r.profile != ProfileType::Lspb && r.profile != ProfileType::SCurve)
    return fail(fmt::format("lin: the path profile must be lspb or scurve, not {}",
                            profileTypeName(r.profile)));
  PICKPLACE_CHECK(validateLimits(r.limits));
  if (!(r.joint_limit_fraction > 0 && r.joint_limit_fraction <= 1))
    return fail(
        fmt::format("lin: joint limit fraction must be in (0, 1], got {}", r.joint_limit_fraction));
  if (!(r.sample_period > 0 && r.sample_period <= 0.1))
    return fail(fmt::format("lin: sample period must be in (0, 0.1] s, got {} s", r.sample_period));
  return validateStart(model, r);
}

Result<Branch> startBranch(const IkSolver& ik, const CartesianMoveRequest& r) {
  Branch branch;
  if (!ik.isAnalytic()) return branch;
  const IkResult all = ik.solveAll(r.from, r.start);
  double best = INFINITY;
  for (const IkSolution& s : all) {
    const double d = (s.q - r.start).squaredNorm();
    if (d < best) best = d, branch = s.branch;
  }
  if (!(best < 1e-6))
    return fail("lin: the start configuration is not an IK solution of the start pose");
  return branch;
}

}  // namespace pickplace::detail
