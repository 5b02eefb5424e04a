#include "pickplace/kinematics/forward_kinematics.hpp"

#include <cmath>

namespace pickplace {
namespace {

// One DH row as rotation R and translation p, written out in closed form: cheaper than
// multiplying four elementary transforms.
struct RowTransform {
  Rotation R;
  Vector3 p;
};

inline RowTransform rowTransform(const RobotModel& model, int i, double q) {
  const DhRow& dh = model.dh(i);
  const double theta = q + dh.theta_offset;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = model.cosAlpha(i), sa = model.sinAlpha(i);
  RowTransform T;
  if (model.convention() == DhConvention::Modified) {
    T.R << ct, -st, 0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca;
    T.p << dh.a, -sa * dh.d, ca * dh.d;
  } else {
    T.R << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    T.p << dh.a * ct, dh.a * st, dh.d;
  }
  return T;
}

inline void compose(Rotation& R, Vector3& p, const RowTransform& T) {
  p += R * T.p;
  R = R * T.R;
}

}  // namespace

Pose dhTransform(const RobotModel& model, int joint, double q) {
  const RowTransform T = rowTransform(model, joint, q);
  Pose X = Pose::Identity();
  X.linear() = T.R;
  X.translation() = T.p;
  return X;
}

Pose chainPose(const RobotModel& model, const JointVector& q) {
  Rotation R = Rotation::Identity();
  Vector3 p = Vector3::Zero();
  for (int i = 0; i < kDof; ++i) compose(R, p, rowTransform(model, i, q[i]));
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Pose forwardKinematics(const RobotModel& model, const JointVector& q) {
  Rotation R = model.baseFrame().linear();
  Vector3 p = model.baseFrame().translation();
  for (int i = 0; i < kDof; ++i) compose(R, p, rowTransform(model, i, q[i]));
  const Pose& X_FT = model.toolFrame();
  Pose X = Pose::Identity();
  X.translation() = p + R * X_FT.translation();
  X.linear() = R * X_FT.linear();
  return X;
}

void computeLinkFrames(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  out.X_W[0] = model.baseFrame();
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    out.X_W[k + 1] = out.X_W[k] * dhTransform(model, i, q[i]);
  }
  out.X_W[kDof + 1] = out.X_W[kDof] * model.toolFrame();
  const size_t shift = model.convention() == DhConvention::Modified ? 1 : 0;
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    const Pose& X = out.X_W[i + shift];
    out.axis_point[i] = X.translation();
    out.axis_direction[i] = X.linear().col(2);
  }
}

LinkFrames linkFrames(const RobotModel& model, const JointVector& q) {
  LinkFrames frames;
  computeLinkFrames(model, q, frames);
  return frames;
}

Jacobian jacobian(const LinkFrames& frames) {
  Jacobian J;
  const Vector3 p_tcp = frames.tcp().translation();
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    const Vector3& z = frames.axis_direction[i];
    const auto c = static_cast<Eigen::Index>(i);
    J.block<3, 1>(0, c) = z.cross(p_tcp - frames.axis_point[i]);
    J.block<3, 1>(3, c) = z;
  }
  return J;
}

Jacobian jacobian(const RobotModel& model, const JointVector& q) {
  LinkFrames frames;
  computeLinkFrames(model, q, frames);
  return jacobian(frames);
}

double manipulability(const Jacobian& J) {
  const double det = (J * J.transpose()).determinant();
  return det > 0 ? std::sqrt(det) : 0.0;
}

double manipulability(const RobotModel& model, const JointVector& q) {
  return manipulability(jacobian(model, q));
}

}  // namespace pickplace
