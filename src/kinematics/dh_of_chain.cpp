// A general chain as modified (Craig) DH rows, from its joint axes at q = 0: z_i along axis i,
// x_i along the common normal to axis i + 1, origins where the normals meet the axes (d = 0
// where two axes are parallel and the origin is free). Frame 0 is the base frame when axis 1 can
// be reached from it by RotX TransX, otherwise frame 1 at q = 0, the difference going into
// `base`; frame 6 is the flange when the flange sits on axis 6 with z along it, otherwise the
// difference goes into `tool`. The rows are then checked: FK of the DH model must match the
// chain's (1e-9 m).
#include "pickplace/kinematics/dh_of_chain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

constexpr double kTol = 1e-9;

/// The frames of modified DH: origin o and axes x, z (y = z x x) in the base frame B.
struct DhFrame {
  Vector3 o, x, z;
  Pose pose() const {
    Pose X = Pose::Identity();
    X.linear().col(0) = x;
    X.linear().col(1) = z.cross(x);
    X.linear().col(2) = z;
    X.translation() = o;
    return X;
  }
};

/// A unit vector perpendicular to z, preferring `hint`'s direction.
Vector3 perpendicular(const Vector3& z, const Vector3& hint) {
  const Vector3 v = hint - hint.dot(z) * z;
  return v.norm() > kTol ? Vector3(v.normalized()) : Vector3(z.unitOrthogonal());
}

double signedAngle(const Vector3& from, const Vector3& to, const Vector3& about) {
  return std::atan2(from.cross(to).dot(about), from.dot(to));
}

/// Frame i (origin on axis (p, z)) and its x axis toward the next axis (q, w); `free_origin` is
/// where the origin goes when it is free (parallel axes).
DhFrame frameToward(const Vector3& p, const Vector3& z, const Vector3& q, const Vector3& w,
                    const Vector3& free_origin, const Vector3& previous_x) {
  DhFrame f;
  f.z = z;
  const Vector3 n = z.cross(w);
  if (n.norm() > kTol) {
    // Not parallel: the common normal is forced; o on axis i nearest to axis i + 1.
    const double t = (q - p).cross(w).dot(n) / n.squaredNorm();
    f.o = p + t * z;
    const Vector3 foot_next = q + (q - p).cross(z).dot(n) / n.squaredNorm() * w;
    const Vector3 between = foot_next - f.o;
    f.x = between.norm() > kTol ? Vector3(between.normalized()) : Vector3(n.normalized());
  } else {
    // Parallel: the origin is free along the axis (here: level with `free_origin`).
    f.o = p + (free_origin - p).dot(z) * z;
    const Vector3 between = (q - f.o) - (q - f.o).dot(z) * z;
    f.x = between.norm() > kTol ? Vector3(between.normalized()) : perpendicular(z, previous_x);
  }
  return f;
}

}  // namespace

Result<RobotModel> dhModelOfChain(const RobotModel& model) {
  if (model.hasDh()) return model;
  for (int i = 0; i < kDof; ++i) {
    if (model.isPrismatic(i)) {
      return fail(fmt::format(
          "{}: joint {} ({}) is prismatic: DH rows (a robot file, the closed form) hold six "
          "revolute joints",
          model.name(), i + 1, model.joint(i).name));
    }
  }
  // The axes and the flange at q = 0, in the base frame B.
  std::array<Vector3, kDof> p, w;
  Pose X = Pose::Identity();
  for (int i = 0; i < kDof; ++i) {
    X = X * model.chainJoint(i).origin;
    p[static_cast<size_t>(i)] = X.translation();
    w[static_cast<size_t>(i)] = X.linear() * model.chainJoint(i).axis;
  }
  const Pose X_BF = X * model.flangeInLastJoint();

  std::array<DhFrame, kDof + 1> f;  // DH frames 0..6 at q = 0
  // Frames 1..5 toward the next axis; frame 1's free origin level with B's origin.
  Vector3 free_origin = Vector3::Zero();
  Vector3 previous_x = Vector3::UnitX();
  for (size_t i = 0; i + 1 < static_cast<size_t>(kDof); ++i) {
    f[i + 1] = frameToward(p[i], w[i], p[i + 1], w[i + 1], free_origin, previous_x);
    // The next free origin: where this frame's normal meets the next axis (d = 0).
    free_origin = f[i + 1].o + (p[i + 1] - f[i + 1].o).dot(f[i + 1].x) * f[i + 1].x;
    previous_x = f[i + 1].x;
  }
  // Frame 6: the flange when it sits on axis 6 with z along it; else on axis 6, x as frame 5's.
  const Vector3 z6 = w[kDof - 1];
  const bool flange_on_axis = (X_BF.linear().col(2) - z6).norm() < kTol &&
                              (X_BF.translation() - p[kDof - 1]).cross(z6).norm() < kTol;
  if (flange_on_axis) {
    f[kDof] = {X_BF.translation(), X_BF.linear().col(0), z6};
  } else {
    f[kDof] = {p[kDof - 1] + (free_origin - p[kDof - 1]).dot(z6) * z6,
               perpendicular(z6, previous_x), z6};
  }
  // Frame 0: B itself when axis 1 is perpendicular to B's x and meets the x axis line.
  const Vector3 z1 = w[0];
  const bool base_is_frame0 =
      std::abs(z1.x()) < kTol && std::abs(p[0].y() * z1.z() - p[0].z() * z1.y()) < kTol;
  if (base_is_frame0) {
    f[0] = {Vector3::Zero(), Vector3::UnitX(), Vector3::UnitZ()};
  } else {
    f[0] = f[1];
  }

  RobotSpec spec = model.spec();
  spec.form = ChainForm::Dh;
  spec.convention = DhConvention::Modified;
  spec.links.clear();
  for (size_t i = 1; i <= static_cast<size_t>(kDof); ++i) {
    const DhFrame& prev = f[i - 1];
    const DhFrame& cur = f[i];
    DhRow& row = spec.joints[i - 1].dh;
    row.alpha = signedAngle(prev.z, cur.z, prev.x);
    row.a = (cur.o - prev.o).dot(prev.x);
    row.d = (cur.o - prev.o).dot(cur.z);
    // theta_i at q = 0: the turn from x_{i-1} (turned onto frame i by alpha) to x_i about z_i.
    row.theta_offset = signedAngle(prev.x, cur.x, cur.z);
  }
  spec.X_WB = model.baseFrame() * f[0].pose();
  spec.X_FT = f[kDof].pose().inverse() * X_BF * model.toolFrame();
  spec.X_6F = Pose::Identity();
  PICKPLACE_TRY(RobotModel dh, RobotModel::create(std::move(spec)));
  // The check: both models at seeded random configurations.
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  double worst = 0;
  for (int trial = 0; trial < 64; ++trial) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) q[i] = trial == 0 ? 0.0 : angle(rng);
    const Pose a = forwardKinematics(model, q), b = forwardKinematics(dh, q);
    worst = std::max(worst, (a.matrix() - b.matrix()).cwiseAbs().maxCoeff());
  }
  if (!(worst < 1e-9)) {
    return fail(fmt::format(
        "{}: the chain cannot be written as DH rows (the rows found differ from it by {:.3g} "
        "at some joint angles)",
        model.name(), worst));
  }
  return dh;
}

Result<RobotModel> closedFormModel(const RobotModel& model) {
  if (model.hasDh()) return model;
  return dhModelOfChain(model);
}

}  // namespace pickplace
