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

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/atan2.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

/// Rodrigues: x turned about the unit axis n by the angle whose cosine and sine are c, s.
inline Vector3 rotate(const Vector3& n, double c, double s, const Vector3& x) {
  return c * x + s * n.cross(x) + ((1.0 - c) * n.dot(x)) * n;
}

inline double wrap(double angle) {
  if (angle > kPi) return angle - 2 * kPi;
  if (angle < -kPi) return angle + 2 * kPi;
  return angle;
}

/// The other wrist of a perpendicular wrist, exactly: (q4 + pi, 2 psi5 - q5, q6 + pi).
inline IkSolution flippedWrist(const IkSolution& sol, double psi5) {
  IkSolution flip = sol;
  flip.q[3] = wrap(sol.q[3] + kPi);
  flip.q[4] = wrap(wrap(2 * psi5) - sol.q[4]);
  flip.q[5] = wrap(sol.q[5] + kPi);
  return flip;
}

inline double signOf(double x) {
  return x < 0 ? -1.0 : 1.0;
}

/// 4 x the area of the triangle with sides x, y, z, accurate for needle-like triangles (Kahan);
/// 0 when the sides do not close (within round-off).
inline double triangleArea4(double x, double y, double z) {
  if (x < y) std::swap(x, y);
  if (y < z) std::swap(y, z);
  if (x < y) std::swap(x, y);
  const double p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return p > 0 ? std::sqrt(p) : 0.0;
}

/// Which branches a call solves.
struct BranchSelection {
  bool all = true;
  int shoulder = -1, elbow = -1;  ///< the one shoulder and elbow when not all

  explicit BranchSelection(int only_branch)
      : all(only_branch < 0 || only_branch >= kIkBranches),
        shoulder(all ? -1 : only_branch / 4),
        elbow(all ? -1 : (only_branch / 2) % 2) {}
  bool hasShoulder(int s) const { return all || s == shoulder; }
  bool hasElbow(int e) const { return all || e == elbow; }
};

/// The wrist centre seen from axis 1, in the directions u, f and z1 [m].
struct WristCentre {
  double alpha1 = 0, alpha2 = 0, h = 0;
  double rho2 = 0;  ///< squared distance from axis 1 [m^2]
  double S = 0;     ///< sqrt(rho^2 - beta^2): the shoulder singularity distance [m]
};

/// False (with out's failure) when the wrist centre is nearer to axis 1 than the shoulder offset
/// lets it be; within kReachTolerance it is solved at the boundary.
bool locateWristCentre(const AnalyticIkGeometry& g, const Vector3& p_BF, const Rotation& R_BF,
                       WristCentre& c, AnalyticIkSolutions& out) {
  const Vector3 r = p_BF + R_BF * g.c_F - g.o1;
  c.alpha1 = g.u.dot(r);
  c.alpha2 = g.f.dot(r);
  c.h = g.z1.dot(r);
  c.rho2 = c.alpha1 * c.alpha1 + c.alpha2 * c.alpha2;
  const double rho = std::sqrt(c.rho2);
  double S2 = (rho - std::abs(g.beta)) * (rho + std::abs(g.beta));
  if (S2 < 0) {
    const double gap = std::abs(g.beta) - rho;
    if (gap > kReachTolerance) {
      out.failure = IkFailure::OutOfReach;
      out.reach_bound = ReachBound::ShoulderOffset;
      out.out_of_reach_by = gap;
      return false;
    }
    S2 = 0;
  }
  c.S = std::sqrt(S2);
  return true;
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

struct JointOne {
  double q1 = 0, c1 = 1, s1 = 0;
};

/// Joint 1 of both shoulders at once (front, back), not yet normalised: cf = -sigma S must be
/// front * forward_sign * S. Not for the shoulder singularity.
struct Shoulders {
  std::array<double, 2> c1{}, s1{}, q1{};
};

Shoulders bothShoulders(const AnalyticIkGeometry& g, const WristCentre& c) {
  Shoulders j;
  const double inv_rho2 = 1 / c.rho2;
  for (size_t k = 0; k < 2; ++k) {
    const double sigma = (k == 0 ? -1.0 : 1.0) * g.forward_sign;
    j.c1[k] = (c.alpha1 * g.beta - sigma * c.alpha2 * c.S) * inv_rho2;
    j.s1[k] = (c.alpha2 * g.beta + sigma * c.alpha1 * c.S) * inv_rho2;
  }
  detail::atan2Fast2(j.s1[0], j.c1[0], j.s1[1], j.c1[1], j.q1[0], j.q1[1]);
  return j;
}

JointOne jointOne(const Shoulders& both, int shoulder, bool singular,
                  const JointVector& reference) {
  JointOne j;
  if (singular) {
    // Wrist centre on axis 1 (and no shoulder offset): joint 1 from the reference.
    j.q1 = std::remainder(reference[0] + (shoulder == 0 ? 0.0 : kPi), 2 * kPi);
    j.c1 = std::cos(j.q1);
    j.s1 = std::sin(j.q1);
    return j;
  }
  const auto k = static_cast<size_t>(shoulder);
  j.c1 = both.c1[k];
  j.s1 = both.s1[k];
  j.q1 = both.q1[k];
  const double inv_n = 1 / std::sqrt(j.c1 * j.c1 + j.s1 * j.s1);
  j.c1 *= inv_n;
  j.s1 *= inv_n;
  return j;
}

/// The link lengths of the planar arm and what the law of cosines needs of them.
struct ArmLengths {
  double L2, L3;     ///< upper arm, forearm [m]
  double k3;         ///< L3 / L2
  double inv_2L2L3;  ///< 1 / (2 L2 L3) [1/m^2]
  explicit ArmLengths(const AnalyticIkGeometry& g)
      : L2(g.upper_arm), L3(g.forearm), k3(L3 / L2), inv_2L2L3(1 / (2 * L2 * L3)) {}
};

/// Where the arm missed the wrist centre by the least, over the shoulders tried.
struct ReachMiss {
  double excess = INFINITY;  ///< m
  ReachBound bound = ReachBound::None;
  bool reached = false;  ///< some shoulder's arm reaches

  void miss(double by, ReachBound where) {
    if (by < excess) {
      excess = by;
      bound = where;
    }
  }
};

/// The planar arm of one shoulder: the target (tx, ty) of the shoulder-to-wrist line in the
/// plane (f, z1) and the elbow angle theta0 in [0, pi] with its cosine and |sine|.
struct PlanarArm {
  double tx = 0, ty = 0;
  double cth = 1, sth = 0, theta0 = 0;
};

/// False where the wrist centre is beyond the stretched arm or inside the folded one.
bool planarArm(const AnalyticIkGeometry& g, const ArmLengths& L, const WristCentre& c,
               const JointOne& j1, PlanarArm& arm, ReachMiss& reach) {
  const double cf = j1.c1 * c.alpha2 - j1.s1 * c.alpha1;
  arm.tx = cf - g.shoulder_x;
  arm.ty = c.h - g.shoulder_y;
  const double D2 = arm.tx * arm.tx + arm.ty * arm.ty;
  const double D = std::sqrt(D2);
  if (D > L.L2 + L.L3 + kReachTolerance) {
    reach.miss(D - (L.L2 + L.L3), ReachBound::TooFar);
    return false;
  }
  if (D < std::abs(L.L2 - L.L3) - kReachTolerance) {
    reach.miss(std::abs(L.L2 - L.L3) - D, ReachBound::TooNear);
    return false;
  }
  reach.reached = true;
  arm.cth = std::clamp((D2 - L.L2 * L.L2 - L.L3 * L.L3) * L.inv_2L2L3, -1.0, 1.0);
  // |sin| of the elbow angle from the triangle's area (Kahan's form of Heron's formula):
  // sqrt(1 - cos^2) would lose half the digits next to the stretched and folded arm.
  arm.sth = std::min(1.0, triangleArea4(L.L2, L.L3, D) * L.inv_2L2L3);
  arm.theta0 = detail::atan2Fast(arm.sth, arm.cth);  // the elbow angle, in [0, pi]
  return true;
}

/// Joint 2 of both elbows at once (up, down): the angle from the elbow-to-wrist direction
/// (ex, ey) to the target direction (tx, ty), as cross and dot products and the raw angle.
struct Elbows {
  double up_sign = 1;  ///< the sign of the elbow angle of elbow up
  std::array<double, 2> cr{}, dt{}, q2{};
};

Elbows bothElbows(const AnalyticIkGeometry& g, const ArmLengths& L, const PlanarArm& arm,
                  int shoulder) {
  Elbows e;
  const double front = shoulder == 0 ? 1.0 : -1.0;
  // Elbow up: the elbow above the shoulder-wrist line as seen from the side the arm reaches.
  e.up_sign = -g.forward_sign * front;
  for (size_t k = 0; k < 2; ++k) {
    const double st = (k == 0 ? e.up_sign : -e.up_sign) * arm.sth;
    const double ex = g.a_x + L.k3 * (arm.cth * g.a_x - st * g.a_y);
    const double ey = g.a_y + L.k3 * (st * g.a_x + arm.cth * g.a_y);
    e.cr[k] = ex * arm.ty - ey * arm.tx;
    e.dt[k] = ex * arm.tx + ey * arm.ty;
  }
  detail::atan2Fast2(e.cr[0], e.dt[0], e.cr[1], e.dt[1], e.q2[0], e.q2[1]);
  return e;
}

/// Joints 2 and 3 of one elbow, and the cosine and sine of q2 + s3 q3, the turn about axis 2
/// the wrist is seen through.
struct JointsTwoThree {
  double q2 = 0, q3 = 0, c23 = 1, s23 = 0;
};

JointsTwoThree jointsTwoThree(const AnalyticIkGeometry& g, const PlanarArm& arm, const Elbows& both,
                              int elbow, const JointVector& reference) {
  JointsTwoThree j;
  const auto k = static_cast<size_t>(elbow);
  const double sign = elbow == 0 ? both.up_sign : -both.up_sign;
  const double st = sign * arm.sth;
  const double cr = both.cr[k], dt = both.dt[k];
  const double nn = std::sqrt(cr * cr + dt * dt);
  double c2, s2;
  if (nn < 1e-24) {
    // Wrist centre on axis 2 (upper arm = forearm, folded): joint 2 from the reference.
    j.q2 = std::remainder(reference[1], 2 * kPi);
    c2 = std::cos(j.q2);
    s2 = std::sin(j.q2);
  } else {
    j.q2 = both.q2[k];
    const double inv_nn = 1 / nn;
    c2 = dt * inv_nn;
    s2 = cr * inv_nn;
  }
  // theta - psi: the joint 3 angle (times s3)
  const double c3 = arm.cth * g.cos_psi + st * g.sin_psi;
  const double s3 = st * g.cos_psi - arm.cth * g.sin_psi;
  j.q3 = g.s3 * wrap(sign * arm.theta0 - g.psi);
  j.c23 = c2 * c3 - s2 * s3;
  j.s23 = s2 * c3 + c2 * s3;
  return j;
}

/// What every solution of one arm solution shares besides its wrist.
struct ArmSolution {
  JointOne j1;
  JointsTwoThree j23;
  double S = 0, sth = 0;  ///< shoulder and elbow singularity distances
  int index = 0;          ///< branch index of its noflip wrist
};

/// Records the solution of branch `index` in `out`.
IkSolution& validBranch(AnalyticIkSolutions& out, int index, const ArmSolution& arm) {
  IkSolution& sol = out.solutions[static_cast<size_t>(index)];
  sol.branch = branchFromIndex(index);
  sol.singularity.shoulder = arm.S;
  sol.singularity.elbow = arm.sth;
  out.valid[static_cast<size_t>(index)] = true;
  ++out.valid_count;
  return sol;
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

void clearSolutions(AnalyticIkSolutions& out) {
  for (auto& v : out.valid) v = false;
  out.valid_count = 0;
  out.failure = IkFailure::None;
  out.reach_bound = ReachBound::None;
  out.out_of_reach_by = 0;
}

/// No branch solved: the arm missed the wrist centre everywhere, or only the wrist failed.
void recordFailure(const ReachMiss& reach, AnalyticIkSolutions& out) {
  if (out.valid_count != 0) return;
  if (reach.reached) {
    out.failure = IkFailure::OrientationUnreachable;
  } else {
    out.failure = IkFailure::OutOfReach;
    out.reach_bound = reach.bound;
    out.out_of_reach_by = reach.excess;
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
    if (!planarArm(g, lengths, centre, arm.j1, planar, reach)) continue;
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
