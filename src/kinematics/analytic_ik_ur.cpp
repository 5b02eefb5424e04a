// Closed-form inverse kinematics of the UR class, derived on the product of exponentials of the
// model at q = 0 like the spherical-wrist class (docs/inverse-kinematics.md, "The UR class"):
//   R_BF(q) = Rot(z1, q1) Rot(u, theta) Rot(w5, q5) Rot(w6, q6) R_home, theta = q2 + s3 q3 + s4 q4
// and the wrist centre c (where axes 5 and 6 meet) moves with joints 1 to 4 only.
// The steps: joint 1 from the wrist centre and the shoulder offset (shared with the spherical
// wrist, analytic_ik_arm.hpp); joint 5 from the angle between axis 6 and axis 2 turned by q1
// (joints 2 to 4 turn about parallel axes, so they leave it alone); joint 6 from the same
// direction seen about axis 6; theta from axis 5; then axis 4 is where the wrist centre's arm
// of length |c0 - p4| turned by theta ends, and joints 2 and 3 are the planar two-link arm
// reaching it (shared), joint 4 what is left of theta. Angles from atan2 of exact sines and
// cosines; every raw angle in [-pi, pi].
#include "kinematics/analytic_ik_ur.hpp"

#include <fmt/format.h>

#include <cmath>

#include "kinematics/analytic_ik_arm.hpp"

namespace pickplace {
namespace {

using namespace detail;  // the shared steps of analytic_ik_arm.hpp

Result<void> checkUrAxes(const AxesAtZero& a) {
  const auto& w = a.w;
  if (w[1].cross(w[3]).norm() > a.tol_angle) {
    return fail(fmt::format("axis 4 is not parallel to axes 2 and 3 ({:.6g} deg apart)",
                            degreesOfSine(w[1].cross(w[3]).norm())));
  }
  if (std::abs(w[3].dot(w[4])) > a.tol_angle) {
    return fail(fmt::format("axis 5 is not perpendicular to axis 4 ({:.6g} deg off)",
                            degreesOfSine(w[3].dot(w[4]))));
  }
  if (std::abs(w[4].dot(w[5])) > a.tol_angle) {
    return fail(fmt::format("axis 6 is not perpendicular to axis 5 ({:.6g} deg off)",
                            degreesOfSine(w[4].dot(w[5]))));
  }
  return {};
}

/// Where axes 5 and 6 meet (they are perpendicular here).
Result<Vector3> urWristCentre(const AxesAtZero& a) {
  const auto& p = a.p;
  const auto& w = a.w;
  const Vector3 n56 = w[4].cross(w[5]);
  const double gap = std::abs((p[5] - p[4]).dot(n56)) / n56.norm();
  if (gap > a.tol_length) {
    return fail(fmt::format("axes 5 and 6 do not meet ({:.6g} mm apart)", gap * 1e3));
  }
  const double t5 = (p[5] - p[4]).cross(w[5]).dot(n56) / n56.squaredNorm();
  return Vector3(p[4] + t5 * w[4]);
}

}  // namespace

Result<AnalyticIkGeometry> readUrGeometry(const AxesAtZero& axes) {
  PICKPLACE_CHECK(checkUrAxes(axes));
  PICKPLACE_TRY(const Vector3 c0, urWristCentre(axes));
  AnalyticIkGeometry g;
  g.ik_class = AnalyticIkClass::UrWrist;
  PICKPLACE_CHECK(readArm(axes, c0, axes.p[3], g));
  const Pose& M = axes.flange;
  g.R_home = M.linear();
  g.c_F = M.linear().transpose() * (c0 - M.translation());
  g.w4 = axes.w[3];
  g.w5 = axes.w[4];
  g.w6 = axes.w[5];
  UrWristGeometry& ur = g.ur;
  ur.s4 = g.w4.dot(g.u) < 0 ? -1.0 : 1.0;
  const Vector3 c_arm = c0 - axes.p[3];
  ur.c_x = g.f.dot(c_arm);
  ur.c_y = g.z1.dot(c_arm);
  ur.w5_f = g.f.dot(g.w5);
  ur.w5_z = g.z1.dot(g.w5);
  // u . Rot(w5, q5) w6 = cos(q5 - psi5): u and w6 both lie in the plane perpendicular to w5.
  g.cos_psi5 = g.u.dot(g.w6);
  g.sin_psi5 = g.u.dot(g.w5.cross(g.w6));
  g.psi5 = std::atan2(g.sin_psi5, g.cos_psi5);
  // noflip: the side of the singularity that holds q5 = 0, or where q5 = 0 is itself singular
  // (Universal Robots' zero), the side with sin q5 > 0.
  g.noflip_sign =
      std::abs(g.sin_psi5) > 1e-9 ? (g.sin_psi5 > 0 ? -1.0 : 1.0) : (g.cos_psi5 < 0 ? -1.0 : 1.0);
  Rotation Z, W;
  Z << g.u, g.f, g.z1;
  W << g.w6, g.w5, g.w6.cross(g.w5);
  g.Zt = Z.transpose();
  ur.H = g.R_home.transpose() * W;
  ur.lane_kernel = bestUrLaneKernel();
  return g;
}

namespace {

/// Joints 1, 5 and 6 and the turn theta of one shoulder's noflip wrist (the flip: q5 mirrored
/// about psi5, q6 + pi, theta + pi).
struct UrWrist {
  JointOne j1;
  double sg = 0;          ///< |sin gamma|: the wrist singularity distance
  double gamma = 0;       ///< the angle between axis 6 and axis 2 turned by q1, in [0, pi]
  double q6 = 0;          ///< noflip
  double ct = 1, st = 0;  ///< cos and sin of theta, noflip
  bool singular = false;
};

/// x, X1, X2: axis 2 turned by q1 seen from the flange, along axis 6 and across it.
struct AxisTwoSeen {
  double x = 1, X1 = 0, X2 = 0;
};

AxisTwoSeen axisTwoSeen(const Rotation& P, const JointOne& j1) {
  return {j1.c1 * P(0, 0) + j1.s1 * P(1, 0), j1.c1 * P(0, 1) + j1.s1 * P(1, 1),
          j1.c1 * P(0, 2) + j1.s1 * P(1, 2)};
}

/// theta from q6 (c6, s6): axis 5 at q = 0 turned about u onto t = Rz(-q1) P (c6 e2 - s6 e3).
void turnTheta(const UrWristGeometry& ur, const Rotation& P, double c6, double s6, UrWrist& w) {
  const double c1 = w.j1.c1, s1 = w.j1.s1;
  const double v0 = c6 * P(0, 1) - s6 * P(0, 2);
  const double v1 = c6 * P(1, 1) - s6 * P(1, 2);
  const double v2 = c6 * P(2, 1) - s6 * P(2, 2);
  const double ty = c1 * v1 - s1 * v0, tz = v2;
  const double ct = ur.w5_f * ty + ur.w5_z * tz, st = ur.w5_f * tz - ur.w5_z * ty;
  const double inv_n = 1 / std::sqrt(ct * ct + st * st);
  w.ct = ct * inv_n;
  w.st = st * inv_n;
}

/// Both shoulders' wrists, their angles two at a time.
void bothWrists(const AnalyticIkGeometry& g, const Rotation& P, const Shoulders& shoulders,
                bool shoulder_singular, const JointVector& reference,
                const BranchSelection& selected, std::array<UrWrist, 2>& w) {
  std::array<AxisTwoSeen, 2> a;
  for (size_t k = 0; k < 2; ++k) {
    w[k].j1 = jointOne(shoulders, static_cast<int>(k), shoulder_singular, reference);
    a[k] = axisTwoSeen(P, w[k].j1);
    w[k].sg = std::sqrt(a[k].X1 * a[k].X1 + a[k].X2 * a[k].X2);
    w[k].singular = w[k].sg < kWristSingularTolerance;
  }
  const double s = g.noflip_sign;
  atan2Fast2(w[0].sg, a[0].x, w[1].sg, a[1].x, w[0].gamma, w[1].gamma);
  atan2Fast2(s * a[0].X1, s * a[0].X2, s * a[1].X1, s * a[1].X2, w[0].q6, w[1].q6);
  for (size_t k = 0; k < 2; ++k) {
    if (!selected.hasShoulder(static_cast<int>(k))) continue;
    double c6, s6;
    if (w[k].singular) {
      // Axis 6 parallel to axes 2 to 4: only theta + q6 is defined; q6 from the reference.
      w[k].q6 = std::remainder(reference[5], 2 * kPi);
      c6 = std::cos(w[k].q6);
      s6 = std::sin(w[k].q6);
    } else {
      const double inv = s / w[k].sg;
      c6 = a[k].X2 * inv;
      s6 = a[k].X1 * inv;
    }
    turnTheta(g.ur, P, c6, s6, w[k]);
  }
}

}  // namespace

void solveUr(const AnalyticIkGeometry& g, const Pose& X_BF, const JointVector& reference,
             AnalyticIkSolutions& out, int only_branch) {
  const BranchSelection selected(only_branch);
  clearSolutions(out);
  const Rotation R = X_BF.linear();
  WristCentre centre;
  if (!locateWristCentre(g, X_BF.translation(), R, centre, out)) return;
  const UrWristGeometry& ur = g.ur;
  // Columns: axis 6, and axis 5 and axis 6 x axis 5 at q6 = 0, in Z = [u, f, z1].
  Rotation P;
  P.noalias() = g.Zt * (R * ur.H);
  const ArmLengths lengths(g);
  ReachMiss reach;

  const bool shoulder_singular =
      centre.rho2 < kShoulderSingularTolerance * kShoulderSingularTolerance;
  const Shoulders shoulders = shoulder_singular ? Shoulders{} : bothShoulders(g, centre);
  std::array<UrWrist, 2> wrists;
  bothWrists(g, P, shoulders, shoulder_singular, reference, selected, wrists);
  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    if (!selected.hasShoulder(shoulder)) continue;
    const UrWrist& w = wrists[static_cast<size_t>(shoulder)];
    ArmSolution arm;
    arm.j1 = w.j1;
    arm.S = centre.S;
    const double cf = armPlaneX(centre, arm.j1);
    for (int wrist = 0; wrist < 2; ++wrist) {
      // The flip: q5 on the other side of psi5, q6 + pi, theta + pi.
      const double flip = wrist == 0 ? 1.0 : -1.0;
      const double q5 = wrap(g.psi5 + flip * g.noflip_sign * w.gamma);
      const double q6 = wrist == 0 || w.singular ? w.q6 : wrap(w.q6 + kPi);
      const double turn = w.singular ? 1.0 : flip;  // singular: both wrists are one
      const double ct = turn * w.ct, st = turn * w.st;
      // Axis 4 in the arm plane: the wrist centre less its arm turned by theta.
      const double px = cf - (ct * ur.c_x - st * ur.c_y);
      const double py = centre.h - (st * ur.c_x + ct * ur.c_y);
      PlanarArm planar;
      if (!planarArm(g, lengths, px, py, planar, reach)) continue;
      arm.sth = planar.sth;
      const Elbows elbows = bothElbows(g, lengths, planar, shoulder);
      std::array<JointsTwoThree, 2> j23;
      std::array<double, 2> q4{};
      for (size_t e = 0; e < 2; ++e) {
        j23[e] = jointsTwoThree(g, planar, elbows, static_cast<int>(e), reference);
      }
      // q4 = s4 (theta - (q2 + s3 q3)), from the sines and cosines of both.
      atan2Fast2(st * j23[0].c23 - ct * j23[0].s23, ct * j23[0].c23 + st * j23[0].s23,
                 st * j23[1].c23 - ct * j23[1].s23, ct * j23[1].c23 + st * j23[1].s23, q4[0],
                 q4[1]);
      for (int elbow = 0; elbow < 2; ++elbow) {
        if (!selected.hasElbow(elbow)) continue;
        const auto e = static_cast<size_t>(elbow);
        arm.j23 = j23[e];
        const int index = shoulder * 4 + elbow * 2 + wrist;
        IkSolution& sol = validBranch(out, index, arm);
        sol.q << arm.j1.q1, arm.j23.q2, arm.j23.q3, ur.s4 * q4[e], q5, q6;
        sol.within_limits = false;
        sol.has_branch = true;
        sol.singularity.wrist = w.sg;
      }
    }
  }
  recordFailure(reach, out);
}

}  // namespace pickplace
