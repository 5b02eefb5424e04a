#include "pickplace/kinematics/forward_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "core/pose_product.hpp"
#include "core/sincos.hpp"

namespace pickplace {
namespace {

// One DH row as rotation R and translation p, written out in closed form: cheaper than
// multiplying four elementary transforms.
struct RowTransform {
  Rotation R;
  Vector3 p;
};

inline RowTransform rowTransform(const RobotModel& model, int i, double ct, double st) {
  const DhRow& dh = model.dh(i);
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

inline RowTransform rowTransform(const RobotModel& model, int i, double q) {
  double st = 0, ct = 1;
  detail::sincos(q + model.dh(i).theta_offset, st, ct);
  return rowTransform(model, i, ct, st);
}

// Plane rotation of two columns: (u, v) <- (c u + s v, -s u + c v). Right-multiplying by
// RotX or RotZ only mixes two columns, which is cheaper and shallower than a 3x3 product.
inline void rotateColumns(Rotation& R, int u, int v, double c, double s) {
  const Vector3 cu = R.col(u), cv = R.col(v);
  R.col(u) = c * cu + s * cv;
  R.col(v) = c * cv - s * cu;
}

// (R, p) <- (R, p) * X_{i-1,i}(theta) for a DH row, given cos and sin of theta.
template <DhConvention kConvention>
inline void applyRow(const RobotModel::PackedRow& row, double ct, double st, Rotation& R,
                     Vector3& p) {
  if constexpr (kConvention == DhConvention::Modified) {
    // RotX(alpha) TransX(a) RotZ(theta) TransZ(d)
    rotateColumns(R, 1, 2, row.cos_alpha, row.sin_alpha);
    p += row.a * R.col(0);
    rotateColumns(R, 0, 1, ct, st);
    p += row.d * R.col(2);
  } else {
    // RotZ(theta) TransZ(d) TransX(a) RotX(alpha)
    rotateColumns(R, 0, 1, ct, st);
    p += row.d * R.col(2) + row.a * R.col(0);
    rotateColumns(R, 1, 2, row.cos_alpha, row.sin_alpha);
  }
}

// (R, p) <- (R, p) * origin * Motion(q) for a general chain joint, given cos and sin of q.
inline void applyJoint(const RobotModel::PackedJoint& joint, double q, double c, double s,
                       Rotation& R, Vector3& p) {
  p += R * joint.p;
  R = R * joint.R;
  if (joint.prismatic) {
    p += q * (R * joint.axis);
  } else if (joint.u >= 0) {
    rotateColumns(R, joint.u, joint.v, c, joint.sign * s);
  } else {
    R = R * Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  }
}

inline void applyFlange(const RobotModel& model, Rotation& R, Vector3& p) {
  const Pose& X_6F = model.flangeInLastJoint();
  p += R * X_6F.translation();
  R = R * X_6F.linear();
}

// All six sines and cosines of theta, two at a time.
inline void sinCos(const std::array<double, kDof>& theta, std::array<double, kDof>& s,
                   std::array<double, kDof>& c) {
  bool reducible = true;
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    reducible = reducible && std::abs(theta[i]) < detail::kMaxReducible;
  }
  // One range check for all six keeps the sine-cosine loop branch-free.
  if (reducible) {
    static_assert(kDof % 2 == 0);
    for (size_t i = 0; i < static_cast<size_t>(kDof); i += 2)
      detail::sincosReduced2(theta[i], theta[i + 1], s[i], c[i], s[i + 1], c[i + 1]);
  } else {
    for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) detail::sincos(theta[i], s[i], c[i]);
  }
}

// All six sines and cosines of theta = q + offset (DH models).
inline void jointSinCos(const RobotModel& model, const JointVector& q, std::array<double, kDof>& s,
                        std::array<double, kDof>& c) {
  std::array<double, kDof> theta{};
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    theta[i] = q[static_cast<Eigen::Index>(i)] + model.packedRow(static_cast<int>(i)).theta_offset;
  }
  sinCos(theta, s, c);
}

// The sines and cosines of q itself (general chains: offsets are in the origins).
inline void chainSinCos(const JointVector& q, std::array<double, kDof>& s,
                        std::array<double, kDof>& c) {
  std::array<double, kDof> theta{};
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) theta[i] = q[static_cast<Eigen::Index>(i)];
  sinCos(theta, s, c);
}

// The chain X_B6 composed onto (R, p), with all six sines and cosines taken first.
template <DhConvention kConvention>
inline void composeChain(const RobotModel& model, const JointVector& q, Rotation& R, Vector3& p) {
  std::array<double, kDof> s{}, c{};
  jointSinCos(model, q, s, c);
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    applyRow<kConvention>(model.packedRow(static_cast<int>(i)), c[i], s[i], R, p);
  }
}

// The general chain X_B6 X_6F composed onto (R, p).
inline void composeGeneralChain(const RobotModel& model, const JointVector& q, Rotation& R,
                                Vector3& p) {
  std::array<double, kDof> s{}, c{};
  chainSinCos(q, s, c);
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    applyJoint(model.packedJoint(static_cast<int>(i)), q[static_cast<Eigen::Index>(i)], c[i], s[i],
               R, p);
  }
  applyFlange(model, R, p);
}

inline void composeChain(const RobotModel& model, const JointVector& q, Rotation& R, Vector3& p) {
  if (!model.hasDh()) {
    composeGeneralChain(model, q, R, p);
  } else if (model.convention() == DhConvention::Modified) {
    composeChain<DhConvention::Modified>(model, q, R, p);
  } else {
    composeChain<DhConvention::Standard>(model, q, R, p);
  }
}

}  // namespace

Pose dhTransform(const RobotModel& model, int joint, double q) {
  const RowTransform T = rowTransform(model, joint, q);
  Pose X = Pose::Identity();
  X.linear() = T.R;
  X.translation() = T.p;
  return X;
}

Pose chainJointTransform(const RobotModel& model, int joint, double q) {
  Rotation R = Rotation::Identity();
  Vector3 p = Vector3::Zero();
  applyJoint(model.packedJoint(joint), q, std::cos(q), std::sin(q), R, p);
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Pose forwardKinematicsGeneral(const RobotModel& model, const JointVector& q) {
  Rotation R = model.baseFrame().linear();
  Vector3 p = model.baseFrame().translation();
  composeGeneralChain(model, q, R, p);
  Pose X = Pose::Identity();
  X.translation() = p + R * model.toolFrame().translation();
  X.linear() = R * model.toolFrame().linear();
  return X;
}

Pose chainPose(const RobotModel& model, const JointVector& q) {
  Rotation R = Rotation::Identity();
  Vector3 p = Vector3::Zero();
  composeChain(model, q, R, p);
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Pose forwardKinematics(const RobotModel& model, const JointVector& q) {
  Rotation R = model.baseFrame().linear();
  Vector3 p = model.baseFrame().translation();
  composeChain(model, q, R, p);
  const Pose& X_FT = model.toolFrame();
  Pose X = Pose::Identity();
  X.translation() = p + R * X_FT.translation();
  X.linear() = R * X_FT.linear();
  return X;
}

namespace {

void computeGeneralLinkFrames(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  out.X_W[0] = model.baseFrame();
  Rotation R = model.baseFrame().linear();
  Vector3 p = model.baseFrame().translation();
  std::array<double, kDof> sines{}, cosines{};
  chainSinCos(q, sines, cosines);
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    const RobotModel::PackedJoint& joint = model.packedJoint(i);
    out.axis_point[k] = p + R * joint.p;
    applyJoint(joint, q[i], cosines[k], sines[k], R, p);
    out.axis_direction[k] = R * joint.axis;
    out.prismatic[k] = joint.prismatic;
    if (i + 1 == kDof) applyFlange(model, R, p);
    Pose& X = out.X_W[k + 1];
    X.linear() = R;
    X.translation() = p;
    X.makeAffine();
  }
  out.X_W[kDof + 1] = out.X_W[kDof] * model.toolFrame();
}

// The DH path, one convention throughout: each axis is read off its frame as the chain passes
// it (frame i's z in the standard convention, frame i+1's in the modified one).
template <DhConvention kConvention, bool kEveryFrame>
void computeDhLinkFrames(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  constexpr bool kModified = kConvention == DhConvention::Modified;
  out.prismatic = {};
  out.X_W[0] = model.baseFrame();
  Rotation R = model.baseFrame().linear();
  Vector3 p = model.baseFrame().translation();
  std::array<double, kDof> sines{}, cosines{};
  jointSinCos(model, q, sines, cosines);
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    if constexpr (!kModified) {
      out.axis_point[i] = p;
      out.axis_direction[i] = R.col(2);
    }
    applyRow<kConvention>(model.packedRow(static_cast<int>(i)), cosines[i], sines[i], R, p);
    if constexpr (kModified) {
      out.axis_point[i] = p;
      out.axis_direction[i] = R.col(2);
    }
    if constexpr (kEveryFrame) {
      Pose& X = out.X_W[i + 1];
      X.linear() = R;
      X.translation() = p;
      X.makeAffine();
    }
  }
  if constexpr (!kEveryFrame) {
    Pose& X = out.X_W[kDof];
    X.linear() = R;
    X.translation() = p;
    X.makeAffine();
  }
  // Without a tool the TCP is the flange (the product with the identity is skipped).
  out.X_W[kDof + 1] =
      model.toolIsFlange() ? out.X_W[kDof] : composed(out.X_W[kDof], model.toolFrame());
}

// The model's own path: a general chain computes every frame either way.
template <bool kEveryFrame>
void computeFrames(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  if (!model.hasDh()) {
    computeGeneralLinkFrames(model, q, out);
  } else if (model.convention() == DhConvention::Modified) {
    computeDhLinkFrames<DhConvention::Modified, kEveryFrame>(model, q, out);
  } else {
    computeDhLinkFrames<DhConvention::Standard, kEveryFrame>(model, q, out);
  }
}

}  // namespace

void computeLinkFrames(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  computeFrames<true>(model, q, out);
}

void computeAxesAndTcp(const RobotModel& model, const JointVector& q, LinkFrames& out) {
  computeFrames<false>(model, q, out);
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
    if (frames.prismatic[i]) {
      J.block<3, 1>(0, c) = z;
      J.block<3, 1>(3, c).setZero();
      continue;
    }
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

double jacobianDeterminant(const LinkFrames& frames) {
  const auto& p = frames.axis_point;
  const auto& z = frames.axis_direction;
  // c: the point of axis 4 nearest to axis 5.
  const Vector3 n = z[3].cross(z[4]);
  const double n2 = n.squaredNorm();
  const bool revolute = std::none_of(frames.prismatic.begin(), frames.prismatic.end(),
                                     [](bool prismatic) { return prismatic; });
  if (revolute && n2 > 1e-12) {
    const Vector3 c = p[3] + ((p[4] - p[3]).cross(z[4]).dot(n) / n2) * z[3];
    const double scale = 1.0 + (c - p[0]).norm();
    const double off5 = std::abs((c - p[4]).dot(n)) / std::sqrt(n2);
    const double off6 = (c - p[5]).cross(z[5]).norm();
    if (off5 < 1e-12 * scale && off6 < 1e-12 * scale) {
      Eigen::Matrix3d A;
      for (Eigen::Index i = 0; i < 3; ++i) {
        const auto k = static_cast<size_t>(i);
        A.col(i) = z[k].cross(c - p[k]);
      }
      return A.determinant() * z[3].dot(z[4].cross(z[5]));
    }
  }
  return jacobian(frames).determinant();
}

double manipulability(const Jacobian& J) {
  const double det = (J * J.transpose()).determinant();
  return det > 0 ? std::sqrt(det) : 0.0;
}

double manipulability(const RobotModel& model, const JointVector& q) {
  return manipulability(jacobian(model, q));
}

}  // namespace pickplace
