// Closed-form inverse kinematics for the seed6r/puma560 class, one branch after the other,
// derived on the product of exponentials of the model at q = 0 (docs/inverse-kinematics.md):
//   wrist centre c(q1, q2, q3) = exp(S1 q1) exp(S2 q2) exp(S3 q3) c0,
//   R_BF(q) = Rot(z1, q1) Rot(u, q2 + s3 q3) Rot(w4, q4) Rot(w5, q5) Rot(w6, q6) R_home.
// The steps: the wrist centre seen from axis 1; joint 1 keeps its component along axis 2 (the
// shoulder offset); joints 2 and 3 are a planar two-link arm in the plane (f, z1); joints 4, 5, 6
// a three-axis wrist (ZXZ Euler angles where the axes are perpendicular, else a general wrist).
// Angles come from atan2 of exact sines and cosines (the inline atan2 of core/atan2.hpp); no
// other trigonometric call. Every raw angle is in [-pi, pi]: IkSolver relies on it.
#include "kinematics/analytic_ik_general.hpp"

#include "kinematics/analytic_ik_arm.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/atan2.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

using namespace detail;  // the shared steps of analytic_ik_arm.hpp

/// The other wrist of a perpendicular wrist, exactly: (q4 + pi, 2 psi5 - q5, q6 + pi).
inline IkSolution flippedWrist(const IkSolution& sol, double psi5) {
  IkSolution flip = sol;
  flip.q[3] = wrap(sol.q[3] + kPi);
  flip.q[4] = wrap(wrap(2 * psi5) - sol.q[4]);
  flip.q[5] = wrap(sol.q[5] + kPi);
  return flip;
}

/// The flange rotation as the wrist needs it: Q = Zt R H for the ZXZ wrist; for any other,
/// Rp = R R_home^T and the tool axes it turns (v0 = Rp w6, y0 = Rp x6).
struct WristTarget {
  Rotation Q = Rotation::Zero(), Rp = Rotation::Zero();
  Vector3 v0 = Vector3::Zero(), y0 = Vector3::Zero();
};

WristTarget wristTarget(const AnalyticIkGeometry& g, const Rotation& R) {
  WristTarget t;
  if (g.zxz_wrist) {
    t.Q.noalias() = g.Zt * (R * g.H);
  } else {
    t.Rp.noalias() = R * g.R_home.transpose();
    t.v0 = t.Rp * g.w6;
    t.y0 = t.Rp * g.x6;
  }
  return t;
}

/// q4, q5, q6 of one wrist branch (flip or not) from the ZXZ matrix N.
void zxzWrist(const AnalyticIkGeometry& g, const Rotation& N, const ArmSolution& arm,
              const JointVector& reference, IkSolution& sol, bool flip) {
  // N = Rz(a) Rx(b) Rz(c): column 2 = (sin a sin b, -cos a sin b, cos b), a = q4, b = q5 - psi5.
  const double sw = flip ? -g.noflip_sign : g.noflip_sign;  // the sign of sin b
  const double cb = N(2, 2);
  const double sb_abs = std::sqrt(N(0, 2) * N(0, 2) + N(1, 2) * N(1, 2));
  const double sb = sw * sb_abs;
  double q4, ca, sa, b;
  if (sb_abs < kWristSingularTolerance) {
    // Axes 4 and 6 aligned: only q4 + sigma q6 is defined, from the top-left 2 x 2 block;
    // split it nearest to the reference.
    const double sigma = signOf(cb);
    const double sum = detail::atan2Fast(N(1, 0), N(0, 0));
    const double e = std::remainder(sum - reference[3] - sigma * reference[5], 2 * kPi);
    q4 = std::remainder(reference[3] + 0.5 * e, 2 * kPi);
    ca = std::cos(q4);
    sa = std::sin(q4);
    b = detail::atan2Fast(sb, cb);
  } else {
    const double inv_sb = 1 / sb;
    sa = N(0, 2) * inv_sb;
    ca = -N(1, 2) * inv_sb;
    detail::atan2Fast2(sa, ca, sb, cb, q4, b);
  }
  // q6 from Rx(-b) Rz(-a) N = Rz(c), given q4 and q5 as computed: with the angles of the same
  // rounding, the product reproduces N even next to the singularity, where sin b is tiny and
  // a alone is known only to round-off / sin b.
  const double c_cos = ca * N(0, 0) + sa * N(1, 0);
  const double c_sin = cb * (ca * N(1, 0) - sa * N(0, 0)) + sb * N(2, 0);
  const double q6 = detail::atan2Fast(c_sin, c_cos);
  sol.q << arm.j1.q1, arm.j23.q2, arm.j23.q3, q4, wrap(g.psi5 + b), q6;
  sol.within_limits = false;
  sol.has_branch = true;
  sol.singularity.wrist = sb_abs;
}

/// Both wrists of a ZXZ wrist from Q1 = Rz(-q1) Q: N = Ct Rx(-(q2 + s3 q3)) Q1.
void solveZxzWrists(const AnalyticIkGeometry& g, const Rotation& Q1, const ArmSolution& arm,
                    const JointVector& reference, AnalyticIkSolutions& out) {
  const double c23 = arm.j23.c23, s23 = arm.j23.s23;
  Rotation Q2;  // Rx(-(q2 + s3 q3)) Q1
  Q2.row(0) = Q1.row(0);
  Q2.row(1) = c23 * Q1.row(1) + s23 * Q1.row(2);
  Q2.row(2) = c23 * Q1.row(2) - s23 * Q1.row(1);
  Rotation N;
  N.noalias() = g.Ct * Q2;
  IkSolution& sol = out.solutions[static_cast<size_t>(arm.index)];
  zxzWrist(g, N, arm, reference, sol, /*flip=*/false);
  validBranch(out, arm.index, arm);
  IkSolution& flip = out.solutions[static_cast<size_t>(arm.index + 1)];
  if (sol.singularity.wrist < kWristSingularTolerance) {
    zxzWrist(g, N, arm, reference, flip, /*flip=*/true);
  } else {
    flip = flippedWrist(sol, g.psi5);
  }
  validBranch(out, arm.index + 1, arm);
}

/// Both wrists of any other spherical wrist, from the tool axes turned back by joint 1 (v1 =
/// R_1^T Rp w6, y1 = R_1^T Rp x6). A wrist whose axes are not perpendicular may not point the
/// tool every way: then neither branch is valid.
void solveGeneralWrists(const AnalyticIkGeometry& g, const WristTarget& target, const Vector3& v1,
                        const Vector3& y1, const ArmSolution& arm, const JointVector& reference,
                        AnalyticIkSolutions& out) {
  const double c1 = arm.j1.c1, s1 = arm.j1.s1;
  const double c23 = arm.j23.c23, s23 = arm.j23.s23;
  const Vector3 v = rotate(g.u, c23, -s23, v1);  // R_w w6
  const Vector3 y = rotate(g.u, c23, -s23, y1);  // R_w x6
  const auto applyRw = [&](const Vector3& x) {
    return rotate(g.u, c23, -s23, rotate(g.z1, c1, -s1, Vector3(target.Rp * x)));
  };

  const double x = g.w4.dot(v);
  double cg, sg;
  if (g.perpendicular_wrist) {
    cg = std::clamp(x, -1.0, 1.0);
    sg = g.w4.cross(v).norm();
  } else {
    cg = (x - g.wrist_c) / g.wrist_m;
    if (std::abs(cg) > 1.0 + 1e-12) return;  // this wrist cannot point the tool so
    cg = std::clamp(cg, -1.0, 1.0);
    sg = std::sqrt(std::max(0.0, 1.0 - cg * cg));
  }

  for (int wrist = 0; wrist < 2; ++wrist) {
    const int index = arm.index + wrist;
    const double sw = wrist == 0 ? g.noflip_sign : -g.noflip_sign;
    const double c5 = g.cos_psi5 * cg - g.sin_psi5 * sw * sg;
    const double s5 = g.sin_psi5 * cg + g.cos_psi5 * sw * sg;
    const double q5 = detail::atan2Fast(s5, c5);
    const Vector3 wv = c5 * g.w6 + s5 * g.w5_x_w6 + ((1 - c5) * g.w5_dot_w6) * g.w5;
    const double wrist_distance = g.perpendicular_wrist ? sg : g.w4.cross(wv).norm();
    const bool singular = wrist_distance < kWristSingularTolerance;
    double q4, c4, s4;
    if (singular) {
      // Only q4 + sigma q6 is defined: split it nearest to the reference.
      const double sigma = signOf(g.w4.dot(wv));
      const Vector3 z = applyRw(rotate(g.w5, c5, -s5, g.x4));
      const double sum = detail::atan2Fast(g.w4.dot(g.x4.cross(z)), g.x4.dot(z));
      const double e = std::remainder(sum - reference[3] - sigma * reference[5], 2 * kPi);
      q4 = std::remainder(reference[3] + 0.5 * e, 2 * kPi);
      c4 = std::cos(q4);
      s4 = std::sin(q4);
    } else {
      // The parts perpendicular to axis 4, taken apart first: near the singularity they
      // are tiny and a dot product of the whole vectors would cancel catastrophically.
      const Vector3 wp = wv - g.w4.dot(wv) * g.w4, vp = v - x * g.w4;
      const double a = g.w4.dot(wp.cross(vp));
      const double b = wp.dot(vp);
      q4 = detail::atan2Fast(a, b);
      const double n = std::sqrt(a * a + b * b);
      c4 = b / n;
      s4 = a / n;
    }
    const Vector3 y6 = rotate(g.w5, c5, -s5, rotate(g.w4, c4, -s4, y));
    const double q6 = detail::atan2Fast(g.w6.dot(g.x6.cross(y6)), g.x6.dot(y6));

    IkSolution& sol = out.solutions[static_cast<size_t>(index)];
    sol.q << arm.j1.q1, arm.j23.q2, arm.j23.q3, q4, q5, q6;
    sol.within_limits = false;
    sol.has_branch = true;
    sol.singularity.wrist = wrist_distance;
    validBranch(out, index, arm);

    if (wrist == 0 && g.perpendicular_wrist && !singular) {
      IkSolution& flip = out.solutions[static_cast<size_t>(index + 1)];
      flip = flippedWrist(sol, g.psi5);
      flip.branch = branchFromIndex(index + 1);
      out.valid[static_cast<size_t>(index + 1)] = true;
      ++out.valid_count;
      break;
    }
  }
}

}  // namespace

void solveGeneral(const AnalyticIkGeometry& g, const Pose& X_BF, const JointVector& reference,
                  AnalyticIkSolutions& out, int only_branch) {
  const BranchSelection selected(only_branch);
  clearSolutions(out);
  const Rotation R = X_BF.linear();
  WristCentre centre;
  if (!locateWristCentre(g, X_BF.translation(), R, centre, out)) return;
  const WristTarget target = wristTarget(g, R);
  const ArmLengths lengths(g);
  ReachMiss reach;

  const bool shoulder_singular =
      centre.rho2 < kShoulderSingularTolerance * kShoulderSingularTolerance;
  const Shoulders shoulders = shoulder_singular ? Shoulders{} : bothShoulders(g, centre);
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    if (!selected.hasShoulder(shoulder)) continue;
    ArmSolution arm;
    arm.j1 = jointOne(shoulders, shoulder, shoulder_singular, reference);
    PlanarArm planar;
    if (!planarArm(g, lengths, armPlaneX(centre, arm.j1), centre.h, planar, reach)) continue;
    arm.S = centre.S;
    arm.sth = planar.sth;
    // The wrist seen through joint 1: Rz(-q1) Q (ZXZ) or the tool axes turned back.
    const double c1 = arm.j1.c1, s1 = arm.j1.s1;
    Rotation Q1 = target.Q;
    Vector3 v1 = target.v0, y1 = target.y0;
    if (g.zxz_wrist) {
      Q1.row(0) = c1 * target.Q.row(0) + s1 * target.Q.row(1);
      Q1.row(1) = c1 * target.Q.row(1) - s1 * target.Q.row(0);
    } else {
      v1 = rotate(g.z1, c1, -s1, target.v0);
      y1 = rotate(g.z1, c1, -s1, target.y0);
    }
    const Elbows elbows = bothElbows(g, lengths, planar, shoulder);
    for (int elbow = 0; elbow < 2; ++elbow) {
      if (!selected.hasElbow(elbow)) continue;
      arm.j23 = jointsTwoThree(g, planar, elbows, elbow, reference);
      arm.index = shoulder * 4 + elbow * 2;
      if (g.zxz_wrist) {
        solveZxzWrists(g, Q1, arm, reference, out);
      } else {
        solveGeneralWrists(g, target, v1, y1, arm, reference, out);
      }
    }
  }
  recordFailure(reach, out);
}

}  // namespace pickplace
