#pragma once
// The steps of the closed form that every class shares, up to the wrist: the wrist centre seen
// from axis 1, joint 1 of both shoulders (keeping the shoulder offset), the planar arm of joints
// 2 and 3 (law of cosines, Kahan's triangle area), joints 2 and 3 of both elbows, and the
// bookkeeping of branches and failures. The spherical-wrist class (analytic_ik_general.cpp) and
// the UR class (analytic_ik_ur.cpp) put their wrists on top. Inline: they are the hot path.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "core/atan2.hpp"
#include "kinematics/analytic_ik_geometry.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace::detail {

/// Rodrigues: x turned about the unit axis n by the angle whose cosine and sine are c, s.
inline Vector3 rotate(const Vector3& n, double c, double s, const Vector3& x) {
  return c * x + s * n.cross(x) + ((1.0 - c) * n.dot(x)) * n;
}

inline double wrap(double angle) {
  if (angle > kPi) return angle - 2 * kPi;
  if (angle < -kPi) return angle + 2 * kPi;
  return angle;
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
inline bool locateWristCentre(const AnalyticIkGeometry& g, const Vector3& p_BF,
                              const Rotation& R_BF, WristCentre& c, AnalyticIkSolutions& out) {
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

struct JointOne {
  double q1 = 0, c1 = 1, s1 = 0;
};

/// Joint 1 of both shoulders at once (front, back), not yet normalised: cf = -sigma S must be
/// front * forward_sign * S. Not for the shoulder singularity.
struct Shoulders {
  std::array<double, 2> c1{}, s1{}, q1{};
};

inline Shoulders bothShoulders(const AnalyticIkGeometry& g, const WristCentre& c) {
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

inline JointOne jointOne(const Shoulders& both, int shoulder, bool singular,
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

/// The wrist centre's coordinate along f once joint 1 has turned the arm plane to it [m].
inline double armPlaneX(const WristCentre& c, const JointOne& j1) {
  return j1.c1 * c.alpha2 - j1.s1 * c.alpha1;
}

/// The planar arm reaching the point (px, py) of the arm plane (along f and z1 from axis 1's
/// point o1, joint 1 turned): the wrist centre for a spherical wrist, axis 4 for the UR class.
/// False where the point is beyond the stretched arm or inside the folded one.
inline bool planarArm(const AnalyticIkGeometry& g, const ArmLengths& L, double px, double py,
                      PlanarArm& arm, ReachMiss& reach) {
  arm.tx = px - g.shoulder_x;
  arm.ty = py - g.shoulder_y;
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

inline Elbows bothElbows(const AnalyticIkGeometry& g, const ArmLengths& L, const PlanarArm& arm,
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

inline JointsTwoThree jointsTwoThree(const AnalyticIkGeometry& g, const PlanarArm& arm,
                                     const Elbows& both, int elbow, const JointVector& reference) {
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
inline IkSolution& validBranch(AnalyticIkSolutions& out, int index, const ArmSolution& arm) {
  IkSolution& sol = out.solutions[static_cast<size_t>(index)];
  sol.branch = branchFromIndex(index);
  sol.singularity.shoulder = arm.S;
  sol.singularity.elbow = arm.sth;
  out.valid[static_cast<size_t>(index)] = true;
  ++out.valid_count;
  return sol;
}

inline void clearSolutions(AnalyticIkSolutions& out) {
  for (auto& v : out.valid) v = false;
  out.valid_count = 0;
  out.failure = IkFailure::None;
  out.reach_bound = ReachBound::None;
  out.out_of_reach_by = 0;
}

/// No branch solved: the arm missed the wrist centre everywhere, or only the wrist failed.
inline void recordFailure(const ReachMiss& reach, AnalyticIkSolutions& out) {
  if (out.valid_count != 0) return;
  if (reach.reached) {
    out.failure = IkFailure::OrientationUnreachable;
  } else {
    out.failure = IkFailure::OutOfReach;
    out.reach_bound = reach.bound;
    out.out_of_reach_by = reach.excess;
  }
}

}  // namespace pickplace::detail
