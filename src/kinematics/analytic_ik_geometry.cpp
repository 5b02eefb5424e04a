// The geometry of the closed form read from the model at q = 0, in four steps: the joint axes
// as lines, the class conditions (axis 1 perpendicular to the parallel axes 2 and 3, a
// spherical wrist), the planar arm of joints 2 and 3, and the wrist (with its ZXZ fast path
// where the wrist axes are perpendicular). An arm without a spherical wrist may be of the UR
// class (analytic_ik_ur.cpp). The first condition that fails is the error.
#include "kinematics/analytic_ik_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "kinematics/analytic_ik_lanes.hpp"
#include "kinematics/analytic_ik_ur.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {

AxesAtZero axesAtZero(const RobotModel& model) {
  std::array<Pose, kDof + 1> X;
  X[0] = Pose::Identity();
  double scale = 1.0;
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    X[k + 1] = X[k] * dhTransform(model, i, 0.0);
    scale += std::abs(model.dh(i).a) + std::abs(model.dh(i).d);
  }
  const size_t shift = model.convention() == DhConvention::Modified ? 1 : 0;
  AxesAtZero axes;
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    axes.p[i] = X[i + shift].translation();
    axes.w[i] = X[i + shift].linear().col(2);
  }
  axes.x1 = X[1].linear().col(0);
  axes.flange = X[kDof];
  axes.tol_length = 1e-9 * scale;
  return axes;
}

Result<void> checkArmAxes(const AxesAtZero& a) {
  const auto& w = a.w;
  if (std::abs(w[0].dot(w[1])) > a.tol_angle) {
    return fail(fmt::format("axis 1 is not perpendicular to axis 2 ({:.6g} deg off)",
                            degreesOfSine(w[0].dot(w[1]))));
  }
  if (w[1].cross(w[2]).norm() > a.tol_angle) {
    return fail(fmt::format("axes 2 and 3 are not parallel ({:.6g} deg apart)",
                            degreesOfSine(w[1].cross(w[2]).norm())));
  }
  return {};
}

namespace {

/// Spherical wrist: axes 4 and 5 intersect, axis 6 passes through that point, the wrist
/// centre (returned).
Result<Vector3> sphericalWristCentre(const AxesAtZero& a) {
  const auto& p = a.p;
  const auto& w = a.w;
  const Vector3 n45 = w[3].cross(w[4]);
  if (n45.norm() < a.tol_angle) return fail("axes 4 and 5 are parallel: no spherical wrist");
  if (std::abs((p[4] - p[3]).dot(n45)) / n45.norm() > a.tol_length) {
    return fail(fmt::format("axes 4 and 5 do not intersect ({:.6g} mm apart): no spherical wrist",
                            std::abs((p[4] - p[3]).dot(n45)) / n45.norm() * 1e3));
  }
  if (w[4].cross(w[5]).norm() < a.tol_angle) {
    return fail("axes 5 and 6 are parallel: no spherical wrist");
  }
  const double t4 = (p[4] - p[3]).cross(w[4]).dot(n45) / n45.squaredNorm();
  const Vector3 c0 = p[3] + t4 * w[3];
  const double off6 = (c0 - p[5]).cross(w[5]).norm();
  if (off6 > a.tol_length) {
    return fail(fmt::format(
        "axis 6 passes {:.6g} mm from the intersection of axes 4 and 5: no spherical wrist",
        off6 * 1e3));
  }
  return c0;
}

}  // namespace

double degreesOfSine(double s) {
  return std::asin(std::min(1.0, std::abs(s))) * kRadToDeg;
}

Result<void> readArm(const AxesAtZero& a, const Vector3& c0, const Vector3& forearm_end,
                     AnalyticIkGeometry& g) {
  const auto& p = a.p;
  const auto& w = a.w;
  g.z1 = w[0];
  g.o1 = p[0];
  g.u = w[1];
  g.s3 = w[1].dot(w[2]) < 0 ? -1.0 : 1.0;
  g.f = g.z1.cross(g.u).normalized();
  g.forward_sign = a.x1.dot(g.f) < -1e-6 ? -1.0 : 1.0;
  g.c0 = c0;
  g.beta = g.u.dot(c0 - g.o1);
  const auto planar = [&g](const Vector3& v, double& x, double& y) {
    x = g.f.dot(v);
    y = g.z1.dot(v);
  };
  planar(p[1] - g.o1, g.shoulder_x, g.shoulder_y);
  planar(p[2] - p[1], g.a_x, g.a_y);
  planar(forearm_end - p[2], g.b_x, g.b_y);
  g.upper_arm = std::hypot(g.a_x, g.a_y);
  g.forearm = std::hypot(g.b_x, g.b_y);
  if (g.upper_arm < a.tol_length) return fail("axes 2 and 3 coincide: no upper arm");
  if (g.forearm < a.tol_length) return fail("the forearm ends on axis 3: no forearm");
  const double ab = g.upper_arm * g.forearm;
  g.cos_psi = (g.a_x * g.b_x + g.a_y * g.b_y) / ab;
  g.sin_psi = (g.a_x * g.b_y - g.a_y * g.b_x) / ab;
  g.psi = std::atan2(g.sin_psi, g.cos_psi);
  return {};
}

namespace {

/// Joints 4, 5 and 6 about the wrist centre c0, and the flange around them.
Result<void> readWrist(const AxesAtZero& a, const Vector3& c0, AnalyticIkGeometry& g) {
  const Pose& M = a.flange;
  g.R_home = M.linear();
  g.c_F = M.linear().transpose() * (c0 - M.translation());
  g.w4 = a.w[3];
  g.w5 = a.w[4];
  g.w6 = a.w[5];
  g.w5_x_w6 = g.w5.cross(g.w6);
  g.w5_dot_w6 = g.w5.dot(g.w6);
  const double d45 = g.w4.dot(g.w5);
  // w4 . exp(w5 q5) w6 = a cos q5 + b sin q5 + c
  g.wrist_a = g.w4.dot(g.w6) - g.w5_dot_w6 * d45;
  g.wrist_b = g.w4.dot(g.w5_x_w6);
  g.wrist_c = g.w5_dot_w6 * d45;
  g.wrist_m = std::hypot(g.wrist_a, g.wrist_b);
  if (g.wrist_m < a.tol_angle) return fail("axis 4 or axis 6 is parallel to axis 5");
  g.cos_psi5 = g.wrist_a / g.wrist_m;
  g.sin_psi5 = g.wrist_b / g.wrist_m;
  g.psi5 = std::atan2(g.wrist_b, g.wrist_a);
  // noflip is the side of the singularity where q5 = 0 lies: sign of sin(0 - psi5).
  g.noflip_sign = -g.sin_psi5 < -1e-9 ? -1.0 : 1.0;
  g.perpendicular_wrist = std::abs(d45) < 1e-12 && std::abs(g.w5_dot_w6) < 1e-12;
  g.x4 = g.w4.unitOrthogonal();
  g.x6 = g.w6.unitOrthogonal();
  return {};
}

/// A perpendicular wrist whose axes make a ZXZ Euler product: the fast path and its lanes.
void readZxzWrist(AnalyticIkGeometry& g) {
  if (!g.perpendicular_wrist) return;
  Rotation Z, E;
  Z << g.u, g.f, g.z1;  // f = z1 x u
  E << g.w5, g.w4.cross(g.w5).normalized(), g.w4;
  // K = Rx(-psi5) turns e_z to (0, sin psi5, cos psi5), which must be w6 in E.
  const Vector3 w6_E = E.transpose() * g.w6;
  const Rotation K = Eigen::AngleAxisd(-g.psi5, Vector3::UnitX()).toRotationMatrix();
  if (!((K.col(2) - w6_E).norm() < 1e-12)) return;
  g.zxz_wrist = true;
  g.Zt = Z.transpose();
  g.Ct = E.transpose() * Z;
  g.H = g.R_home.transpose() * E * K;
  g.lane_kernel = detail::bestIkLaneKernel();  // nullptr where no vector code is built
}

}  // namespace

Result<AnalyticIkGeometry> readAnalyticIkGeometry(const RobotModel& model) {
  const AxesAtZero axes = axesAtZero(model);
  PICKPLACE_CHECK(checkArmAxes(axes));
  const auto spherical = sphericalWristCentre(axes);
  if (!spherical) {
    auto ur = readUrGeometry(axes);
    if (ur) return ur;
    return fail(
        fmt::format("{}; nor of the UR class: {}", spherical.error().message, ur.error().message));
  }
  const Vector3 c0 = *spherical;
  AnalyticIkGeometry g;
  PICKPLACE_CHECK(readArm(axes, c0, c0, g));
  PICKPLACE_CHECK(readWrist(axes, c0, g));
  readZxzWrist(g);
  return g;
}

}  // namespace pickplace
