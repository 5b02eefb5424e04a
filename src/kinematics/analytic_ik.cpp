// Closed-form inverse kinematics for the seed6r/puma560 class, derived on the product of
// exponentials of the model at q = 0 (see docs/inverse-kinematics.md for the derivation):
//   wrist centre c(q1, q2, q3) = exp(S1 q1) exp(S2 q2) exp(S3 q3) c0,
//   R_BF(q) = Rot(z1, q1) Rot(u, q2 + s3 q3) Rot(w4, q4) Rot(w5, q5) Rot(w6, q6) R_home.
// Joint 1 keeps the wrist centre's component along axis 2 (the shoulder offset); joints 2 and 3
// are a planar two-link arm in the plane (f, z1); joints 4, 5, 6 a three-axis wrist.
// Angles come from atan2 of exact sines and cosines (the inline atan2 of core/atan2.hpp); no
// other trigonometric call. Every raw angle is in [-pi, pi]: IkSolver relies on it.
#include "pickplace/kinematics/analytic_ik.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/atan2.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"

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

}  // namespace

int branchIndex(const Branch& branch) {
  return (branch.shoulder == Shoulder::Back ? 4 : 0) + (branch.elbow == Elbow::Down ? 2 : 0) +
         (branch.wrist == Wrist::Flip ? 1 : 0);
}

Result<AnalyticIk> AnalyticIk::create(const RobotModel& model) {
  // Every frame at q = 0 in the base frame; joint i turns about axis i.
  std::array<Pose, kDof + 1> X;
  X[0] = Pose::Identity();
  double scale = 1.0;
  for (int i = 0; i < kDof; ++i) {
    const auto k = static_cast<size_t>(i);
    X[k + 1] = X[k] * dhTransform(model, i, 0.0);
    scale += std::abs(model.dh(i).a) + std::abs(model.dh(i).d);
  }
  const size_t shift = model.convention() == DhConvention::Modified ? 1 : 0;
  std::array<Vector3, kDof> p, w;
  for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
    p[i] = X[i + shift].translation();
    w[i] = X[i + shift].linear().col(2);
  }
  const double tol_angle = 1e-9;
  const double tol_length = 1e-9 * scale;
  const auto deg = [](double s) { return std::asin(std::min(1.0, std::abs(s))) * kRadToDeg; };

  if (std::abs(w[0].dot(w[1])) > tol_angle) {
    return fail(
        fmt::format("axis 1 is not perpendicular to axis 2 ({:.6g} deg off)", deg(w[0].dot(w[1]))));
  }
  if (w[1].cross(w[2]).norm() > tol_angle) {
    return fail(fmt::format("axes 2 and 3 are not parallel ({:.6g} deg apart)",
                            deg(w[1].cross(w[2]).norm())));
  }
  // Spherical wrist: axes 4 and 5 intersect, axis 6 passes through that point.
  const Vector3 n45 = w[3].cross(w[4]);
  if (n45.norm() < tol_angle) return fail("axes 4 and 5 are parallel: no spherical wrist");
  if (std::abs((p[4] - p[3]).dot(n45)) / n45.norm() > tol_length) {
    return fail(fmt::format("axes 4 and 5 do not intersect ({:.6g} mm apart): no spherical wrist",
                            std::abs((p[4] - p[3]).dot(n45)) / n45.norm() * 1e3));
  }
  if (w[4].cross(w[5]).norm() < tol_angle) {
    return fail("axes 5 and 6 are parallel: no spherical wrist");
  }
  const double t4 = (p[4] - p[3]).cross(w[4]).dot(n45) / n45.squaredNorm();
  const Vector3 c0 = p[3] + t4 * w[3];
  const double off6 = (c0 - p[5]).cross(w[5]).norm();
  if (off6 > tol_length) {
    return fail(fmt::format(
        "axis 6 passes {:.6g} mm from the intersection of axes 4 and 5: no spherical wrist",
        off6 * 1e3));
  }

  AnalyticIk solver;
  AnalyticIkGeometry& g = solver.g_;
  g.z1 = w[0];
  g.o1 = p[0];
  g.u = w[1];
  g.s3 = signOf(w[1].dot(w[2]));
  g.f = g.z1.cross(g.u).normalized();
  const Vector3 x1 = X[1].linear().col(0);
  g.forward_sign = x1.dot(g.f) < -1e-6 ? -1.0 : 1.0;
  g.c0 = c0;
  g.beta = g.u.dot(c0 - g.o1);
  const auto planar = [&g](const Vector3& v, double& x, double& y) {
    x = g.f.dot(v);
    y = g.z1.dot(v);
  };
  planar(p[1] - g.o1, g.shoulder_x, g.shoulder_y);
  planar(p[2] - p[1], g.a_x, g.a_y);
  planar(c0 - p[2], g.b_x, g.b_y);
  g.upper_arm = std::hypot(g.a_x, g.a_y);
  g.forearm = std::hypot(g.b_x, g.b_y);
  if (g.upper_arm < tol_length) return fail("axes 2 and 3 coincide: no upper arm");
  if (g.forearm < tol_length) return fail("the wrist centre lies on axis 3: no forearm");
  const double ab = g.upper_arm * g.forearm;
  g.cos_psi = (g.a_x * g.b_x + g.a_y * g.b_y) / ab;
  g.sin_psi = (g.a_x * g.b_y - g.a_y * g.b_x) / ab;
  g.psi = std::atan2(g.sin_psi, g.cos_psi);

  const Pose& M = X[kDof];
  g.R_home = M.linear();
  g.c_F = M.linear().transpose() * (c0 - M.translation());
  g.w4 = w[3];
  g.w5 = w[4];
  g.w6 = w[5];
  g.w5_x_w6 = g.w5.cross(g.w6);
  g.w5_dot_w6 = g.w5.dot(g.w6);
  const double d45 = g.w4.dot(g.w5);
  // w4 . exp(w5 q5) w6 = a cos q5 + b sin q5 + c
  g.wrist_a = g.w4.dot(g.w6) - g.w5_dot_w6 * d45;
  g.wrist_b = g.w4.dot(g.w5_x_w6);
  g.wrist_c = g.w5_dot_w6 * d45;
  g.wrist_m = std::hypot(g.wrist_a, g.wrist_b);
  if (g.wrist_m < tol_angle) return fail("axis 4 or axis 6 is parallel to axis 5");
  g.cos_psi5 = g.wrist_a / g.wrist_m;
  g.sin_psi5 = g.wrist_b / g.wrist_m;
  g.psi5 = std::atan2(g.wrist_b, g.wrist_a);
  // noflip is the side of the singularity where q5 = 0 lies: sign of sin(0 - psi5).
  g.noflip_sign = -g.sin_psi5 < -1e-9 ? -1.0 : 1.0;
  g.perpendicular_wrist = std::abs(d45) < 1e-12 && std::abs(g.w5_dot_w6) < 1e-12;
  g.x4 = g.w4.unitOrthogonal();
  g.x6 = g.w6.unitOrthogonal();
  if (g.perpendicular_wrist) {
    Rotation Z, E;
    Z << g.u, g.f, g.z1;  // f = z1 x u
    E << g.w5, g.w4.cross(g.w5).normalized(), g.w4;
    // K = Rx(-psi5) turns e_z to (0, sin psi5, cos psi5), which must be w6 in E.
    const Vector3 w6_E = E.transpose() * g.w6;
    const Rotation K = Eigen::AngleAxisd(-g.psi5, Vector3::UnitX()).toRotationMatrix();
    if ((K.col(2) - w6_E).norm() < 1e-12) {
      g.zxz_wrist = true;
      g.Zt = Z.transpose();
      g.Ct = E.transpose() * Z;
      g.H = g.R_home.transpose() * E * K;
#if defined(PICKPLACE_LANES)
      solver.lane_kernel_ = detail::bestIkLaneKernel();
#endif
    }
  }
  return solver;
}

void AnalyticIk::solveWristZxz(const Rotation& N, double q1, double q2, double q3,
                               const JointVector& reference, IkSolution& sol, bool flip) const {
  const AnalyticIkGeometry& g = g_;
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
  sol.q << q1, q2, q3, q4, wrap(g.psi5 + b), q6;
  sol.within_limits = false;
  sol.has_branch = true;
  sol.singularity.wrist = sb_abs;
}

namespace {

/// The lane path (analytic_ik_lanes.hpp): false when the pose is not regular, for solveGeneral.
bool solveRegular(const AnalyticIkGeometry& g, detail::IkLaneKernel kernel, const Pose& X_BF,
                  AnalyticIkLanes& out) {
  const Rotation R = X_BF.linear();
  const Vector3 r = X_BF.translation() + R * g.c_F - g.o1;
  detail::IkLaneInput in;
  in.alpha1 = g.u.dot(r);
  in.alpha2 = g.f.dot(r);
  in.h = g.z1.dot(r);
  const double rho2 = in.alpha1 * in.alpha1 + in.alpha2 * in.alpha2;
  if (rho2 < kShoulderSingularTolerance * kShoulderSingularTolerance) return false;
  const double rho = std::sqrt(rho2);
  const double S2 = (rho - std::abs(g.beta)) * (rho + std::abs(g.beta));
  if (S2 < 0) return false;
  in.S = std::sqrt(S2);
  in.inv_rho2 = 1 / rho2;
  const Vector3 q0 = g.Zt * (R * g.H.col(0)), q2 = g.Zt * (R * g.H.col(2));
  in.Q_col0 = {q0.x(), q0.y(), q0.z()};
  in.Q_col2 = {q2.x(), q2.y(), q2.z()};
  return kernel(g, in, out) && out.valid != 0;
}

}  // namespace

void lanesToSolutions(const AnalyticIkLanes& lanes, AnalyticIkSolutions& out) {
  out.valid_count = 0;
  out.failure = IkFailure::None;
  out.reach_bound = ReachBound::None;
  out.out_of_reach_by = 0;
  for (int b = 0; b < kIkBranches; ++b) {
    const auto bi = static_cast<size_t>(b), l = static_cast<size_t>(laneOfBranch(b));
    out.valid[bi] = (lanes.valid >> l & 1) != 0;
    if (!out.valid[bi]) continue;
    ++out.valid_count;
    IkSolution& sol = out.solutions[bi];
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      sol.q[static_cast<Eigen::Index>(j)] = lanes.q[j][l];
    }
    sol.branch = branchFromIndex(b);
    sol.within_limits = false;
    sol.has_branch = true;
    sol.singularity = {lanes.wrist[l], lanes.shoulder, lanes.elbow[l]};
  }
}

void solutionsToLanes(const AnalyticIkSolutions& solutions, AnalyticIkLanes& out) {
  out.valid = 0;
  out.shoulder = 0;
  for (int b = 0; b < kIkBranches; ++b) {
    const auto bi = static_cast<size_t>(b), l = static_cast<size_t>(laneOfBranch(b));
    const bool valid = solutions.valid[bi];
    const IkSolution& sol = solutions.solutions[bi];
    for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) {
      out.q[j][l] = valid ? sol.q[static_cast<Eigen::Index>(j)] : 0.0;
    }
    out.wrist[l] = valid ? sol.singularity.wrist : 0.0;
    out.elbow[l] = valid ? sol.singularity.elbow : 0.0;
    if (!valid) continue;
    out.valid |= 1 << l;
    out.shoulder = sol.singularity.shoulder;
  }
}

bool AnalyticIk::solveLanes(const Pose& X_BF, AnalyticIkLanes& out) const {
  return lane_kernel_ != nullptr && solveRegular(g_, lane_kernel_, X_BF, out);
}

void AnalyticIk::solve(const Pose& X_BF, const JointVector& reference, AnalyticIkSolutions& out,
                       int only_branch) const {
  solveWith(lane_kernel_, X_BF, reference, out, only_branch);
}

void AnalyticIk::solveWith(detail::IkLaneKernel kernel, const Pose& X_BF,
                           const JointVector& reference, AnalyticIkSolutions& out,
                           int only_branch) const {
  AnalyticIkLanes lanes;
  if (kernel != nullptr && g_.zxz_wrist && solveRegular(g_, kernel, X_BF, lanes)) {
    // One branch wanted: the lanes solve all four arm solutions at the cost of about one, so
    // keep the two of its shoulder and elbow (the same numbers as the full solve).
    if (only_branch >= 0 && only_branch < kIkBranches) {
      const int arm = only_branch / 2;
      lanes.valid &= 1 << arm | 1 << (4 + arm);
    }
    if (lanes.valid != 0) {
      lanesToSolutions(lanes, out);
      return;
    }
  }
  solveGeneral(X_BF, reference, out, only_branch);
}

void AnalyticIk::solveGeneral(const Pose& X_BF, const JointVector& reference,
                              AnalyticIkSolutions& out, int only_branch) const {
  const bool all = only_branch < 0 || only_branch >= kIkBranches;
  const int only_shoulder = all ? -1 : only_branch / 4,
            only_elbow = all ? -1 : (only_branch / 2) % 2;
  const AnalyticIkGeometry& g = g_;
  for (auto& v : out.valid) v = false;
  out.valid_count = 0;
  out.failure = IkFailure::None;
  out.reach_bound = ReachBound::None;
  out.out_of_reach_by = 0;

  const Rotation R = X_BF.linear();
  const Vector3 c = X_BF.translation() + R * g.c_F;
  const Vector3 r = c - g.o1;
  const double alpha1 = g.u.dot(r), alpha2 = g.f.dot(r), h = g.z1.dot(r);
  const double rho2 = alpha1 * alpha1 + alpha2 * alpha2;
  const double rho = std::sqrt(rho2);
  double S2 = (rho - std::abs(g.beta)) * (rho + std::abs(g.beta));
  if (S2 < 0) {
    const double gap = std::abs(g.beta) - rho;
    if (gap > kReachTolerance) {
      out.failure = IkFailure::OutOfReach;
      out.reach_bound = ReachBound::ShoulderOffset;
      out.out_of_reach_by = gap;
      return;
    }
    S2 = 0;
  }
  const double S = std::sqrt(S2);
  // The ZXZ wrist needs Q = Zt R H; the general one Rp and the tool axes it turns.
  Rotation Q = Rotation::Zero(), Rp = Rotation::Zero();
  Vector3 v0 = Vector3::Zero(), y0 = Vector3::Zero();
  if (g.zxz_wrist) {
    Q.noalias() = g.Zt * (R * g.H);
  } else {
    Rp.noalias() = R * g.R_home.transpose();
    v0 = Rp * g.w6;
    y0 = Rp * g.x6;
  }
  const double L2 = g.upper_arm, L3 = g.forearm;
  const double k3 = L3 / L2, inv_2L2L3 = 1 / (2 * L2 * L3);
  double best_excess = INFINITY;
  ReachBound best_bound = ReachBound::None;
  bool arm_reached = false;

  // Joint 1 of both shoulders at once: cf = -sigma S must be front * forward_sign * S.
  const bool shoulder_singular = rho2 < kShoulderSingularTolerance * kShoulderSingularTolerance;
  std::array<double, 2> c1s{}, s1s{}, q1s{};
  if (!shoulder_singular) {
    const double inv_rho2 = 1 / rho2;
    for (size_t k = 0; k < 2; ++k) {
      const double sigma = (k == 0 ? -1.0 : 1.0) * g.forward_sign;
      c1s[k] = (alpha1 * g.beta - sigma * alpha2 * S) * inv_rho2;
      s1s[k] = (alpha2 * g.beta + sigma * alpha1 * S) * inv_rho2;
    }
    detail::atan2Fast2(s1s[0], c1s[0], s1s[1], c1s[1], q1s[0], q1s[1]);
  }

  for (int shoulder = 0; shoulder < 2; ++shoulder) {
    if (!all && shoulder != only_shoulder) continue;
    const double front = shoulder == 0 ? 1.0 : -1.0;
    double c1, s1, q1;
    if (shoulder_singular) {
      // Wrist centre on axis 1 (and no shoulder offset): joint 1 from the reference.
      q1 = std::remainder(reference[0] + (shoulder == 0 ? 0.0 : kPi), 2 * kPi);
      c1 = std::cos(q1);
      s1 = std::sin(q1);
    } else {
      const auto k = static_cast<size_t>(shoulder);
      c1 = c1s[k];
      s1 = s1s[k];
      q1 = q1s[k];
      const double inv_n = 1 / std::sqrt(c1 * c1 + s1 * s1);
      c1 *= inv_n;
      s1 *= inv_n;
    }
    const double cf = c1 * alpha2 - s1 * alpha1;
    const double tx = cf - g.shoulder_x, ty = h - g.shoulder_y;
    const double D2 = tx * tx + ty * ty;
    const double D = std::sqrt(D2);
    if (D > L2 + L3 + kReachTolerance) {
      if (D - (L2 + L3) < best_excess) {
        best_excess = D - (L2 + L3);
        best_bound = ReachBound::TooFar;
      }
      continue;
    }
    if (D < std::abs(L2 - L3) - kReachTolerance) {
      if (std::abs(L2 - L3) - D < best_excess) {
        best_excess = std::abs(L2 - L3) - D;
        best_bound = ReachBound::TooNear;
      }
      continue;
    }
    arm_reached = true;
    const double cth = std::clamp((D2 - L2 * L2 - L3 * L3) * inv_2L2L3, -1.0, 1.0);
    // |sin| of the elbow angle from the triangle's area (Kahan's form of Heron's formula):
    // sqrt(1 - cos^2) would lose half the digits next to the stretched and folded arm.
    const double sth = std::min(1.0, triangleArea4(L2, L3, D) * inv_2L2L3);
    const double theta0 = detail::atan2Fast(sth, cth);  // the elbow angle, in [0, pi]
    Rotation Q1 = Q;                                    // Rz(-q1) Q
    if (g.zxz_wrist) {
      Q1.row(0) = c1 * Q.row(0) + s1 * Q.row(1);
      Q1.row(1) = c1 * Q.row(1) - s1 * Q.row(0);
    }
    Vector3 v1 = v0, y1 = y0;
    if (!g.zxz_wrist) {
      v1 = rotate(g.z1, c1, -s1, v0);
      y1 = rotate(g.z1, c1, -s1, y0);
    }
    // Elbow up: the elbow above the shoulder-wrist line as seen from the side the arm reaches.
    const double up_sign = -g.forward_sign * front;

    // Joint 2 of both elbows at once: the angle from the elbow-to-wrist direction (ex, ey) to
    // the target direction (tx, ty).
    std::array<double, 2> crs{}, dts{}, q2s{};
    for (size_t e = 0; e < 2; ++e) {
      const double st = (e == 0 ? up_sign : -up_sign) * sth;
      const double ex = g.a_x + k3 * (cth * g.a_x - st * g.a_y);
      const double ey = g.a_y + k3 * (st * g.a_x + cth * g.a_y);
      crs[e] = ex * ty - ey * tx;
      dts[e] = ex * tx + ey * ty;
    }
    detail::atan2Fast2(crs[0], dts[0], crs[1], dts[1], q2s[0], q2s[1]);

    for (int elbow = 0; elbow < 2; ++elbow) {
      if (!all && elbow != only_elbow) continue;
      const auto ei = static_cast<size_t>(elbow);
      const double st = (elbow == 0 ? up_sign : -up_sign) * sth;
      const double cr = crs[ei], dt = dts[ei];
      const double nn = std::sqrt(cr * cr + dt * dt);
      double q2, c2, s2;
      if (nn < 1e-24) {
        // Wrist centre on axis 2 (upper arm = forearm, folded): joint 2 from the reference.
        q2 = std::remainder(reference[1], 2 * kPi);
        c2 = std::cos(q2);
        s2 = std::sin(q2);
      } else {
        q2 = q2s[ei];
        const double inv_nn = 1 / nn;
        c2 = dt * inv_nn;
        s2 = cr * inv_nn;
      }
      // theta - psi: the joint 3 angle (times s3)
      const double c3 = cth * g.cos_psi + st * g.sin_psi;
      const double s3 = st * g.cos_psi - cth * g.sin_psi;
      const double q3 = g.s3 * wrap((elbow == 0 ? up_sign : -up_sign) * theta0 - g.psi);
      const double c23 = c2 * c3 - s2 * s3, s23 = s2 * c3 + c2 * s3;
      if (g.zxz_wrist) {
        Rotation Q2;  // Rx(-(q2 + s3 q3)) Q1
        Q2.row(0) = Q1.row(0);
        Q2.row(1) = c23 * Q1.row(1) + s23 * Q1.row(2);
        Q2.row(2) = c23 * Q1.row(2) - s23 * Q1.row(1);
        Rotation N;
        N.noalias() = g.Ct * Q2;
        const int index = shoulder * 4 + elbow * 2;
        IkSolution& sol = out.solutions[static_cast<size_t>(index)];
        solveWristZxz(N, q1, q2, q3, reference, sol);
        sol.branch = branchFromIndex(index);
        sol.singularity.shoulder = S;
        sol.singularity.elbow = sth;
        out.valid[static_cast<size_t>(index)] = true;
        IkSolution& flip = out.solutions[static_cast<size_t>(index + 1)];
        if (sol.singularity.wrist < kWristSingularTolerance) {
          solveWristZxz(N, q1, q2, q3, reference, flip, /*flip=*/true);
        } else {
          flip = flippedWrist(sol, g.psi5);
        }
        flip.branch = branchFromIndex(index + 1);
        flip.singularity.shoulder = S;
        flip.singularity.elbow = sth;
        out.valid[static_cast<size_t>(index + 1)] = true;
        out.valid_count += 2;
        continue;
      }
      const Vector3 v = rotate(g.u, c23, -s23, v1);  // R_w w6
      const Vector3 y = rotate(g.u, c23, -s23, y1);  // R_w x6
      const auto applyRw = [&](const Vector3& x) {
        return rotate(g.u, c23, -s23, rotate(g.z1, c1, -s1, Vector3(Rp * x)));
      };

      const double x = g.w4.dot(v);
      double cg, sg;
      if (g.perpendicular_wrist) {
        cg = std::clamp(x, -1.0, 1.0);
        sg = g.w4.cross(v).norm();
      } else {
        cg = (x - g.wrist_c) / g.wrist_m;
        if (std::abs(cg) > 1.0 + 1e-12) continue;  // this wrist cannot point the tool so
        cg = std::clamp(cg, -1.0, 1.0);
        sg = std::sqrt(std::max(0.0, 1.0 - cg * cg));
      }

      for (int wrist = 0; wrist < 2; ++wrist) {
        const int index = shoulder * 4 + elbow * 2 + wrist;
        IkSolution& sol = out.solutions[static_cast<size_t>(index)];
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

        sol.q << q1, q2, q3, q4, q5, q6;
        sol.branch = branchFromIndex(index);
        sol.within_limits = false;
        sol.has_branch = true;
        sol.singularity.wrist = wrist_distance;
        sol.singularity.shoulder = S;
        sol.singularity.elbow = sth;
        out.valid[static_cast<size_t>(index)] = true;
        ++out.valid_count;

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
  }
  if (out.valid_count == 0) {
    if (arm_reached) {
      out.failure = IkFailure::OrientationUnreachable;
    } else {
      out.failure = IkFailure::OutOfReach;
      out.reach_bound = best_bound;
      out.out_of_reach_by = best_excess;
    }
  }
}

}  // namespace pickplace
