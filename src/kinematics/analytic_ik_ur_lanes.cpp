// The UR class's regular poses in the lanes of a vector: lane l = 2 shoulder + wrist carries
// joints 1, 5, 6, the turn theta and the planar arm of one shoulder and wrist, then both elbows
// in two passes. The same steps, in the same order, as solveUr (analytic_ik_ur.cpp: what each
// means); written once as a template on the vector type and compiled twice, for the baseline
// (Double2 pairs) and in a function with target("avx2,fma") (Double4), like the spherical
// wrist's kernel (analytic_ik_lanes.cpp). A pose where a lane is wrist-singular, a lane that
// reaches has axis 4 on axis 2, or the wrist centre is on axis 1 is left to solveUr.
#include "kinematics/analytic_ik_ur.hpp"

// Every function taking or giving a vector here is always inlined into the two kernels, so the
// AVX calling convention GCC warns about (-Wpsabi) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <array>
#include <cmath>

#include "core/atan2.hpp"
#include "core/cpu_features.hpp"
#include "core/lanes.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

#if defined(PICKPLACE_LANES)
using namespace detail;

template <class V>
[[gnu::always_inline]] inline V wrapLanes(const V& a) {
  return select<V>(a > kPi, a - 2 * kPi, select<V>(a < -kPi, a + 2 * kPi, a));
}

/// 4 x the area of the triangle with sides x, y (constants, x >= y) and z (Kahan), per lane.
template <class V>
[[gnu::always_inline]] inline V triangleArea4Lanes(double x0, double y0, const V& z0) {
  const V x = maxLanes(broadcast<V>(x0), z0), m = minLanes(broadcast<V>(x0), z0);
  const V y = maxLanes(broadcast<V>(y0), m), z = minLanes(broadcast<V>(y0), m);
  const V p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return sqrtLanes(maxLanes(p, V{}));
}

/// One pose, as solveUr has it before joint 1.
struct UrLaneInput {
  double alpha1, alpha2, h, S, inv_rho2;
  Rotation P;  ///< Zt R_BF H: axis 6 and the two directions across it, in [u, f, z1]
};

/// Lanes first, first + 1, ... of the four (shoulder, wrist) lanes; the results joint by joint
/// in q[joint][branch] etc. False where a lane that reaches is singular.
template <class V>
[[gnu::always_inline]] inline bool solveUrLanes(const AnalyticIkGeometry& g, const UrLaneInput& in,
                                                AnalyticIkLanes& out, size_t first) {
  using Mask = LaneMask<V>;
  const double fs = g.forward_sign;
  const UrWristGeometry& ur = g.ur;
  // Lane l = 2 shoulder + wrist: shoulder front (0) / back (1) as sigma of the general path;
  // wrist noflip (+1) / flip (-1).
  constexpr std::array<double, 4> kShoulderSign{-1, -1, 1, 1}, kWristSign{1, -1, 1, -1};
  const V sigma = loadLanes<V>(kShoulderSign, first) * fs;
  const V front = -loadLanes<V>(kShoulderSign, first);  // +1 front, -1 back
  const V s = loadLanes<V>(kWristSign, first) * g.noflip_sign;

  // Joint 1.
  const V c1_raw = (in.alpha1 * g.beta - sigma * in.alpha2 * in.S) * in.inv_rho2;
  const V s1_raw = (in.alpha2 * g.beta + sigma * in.alpha1 * in.S) * in.inv_rho2;
  const V q1 = atan2Lanes(s1_raw, c1_raw);
  const V inv_n1 = 1.0 / sqrtLanes(c1_raw * c1_raw + s1_raw * s1_raw);
  const V c1 = c1_raw * inv_n1, s1 = s1_raw * inv_n1;

  // Joints 5 and 6: axis 2 turned by q1 seen from the flange.
  const Rotation& P = in.P;
  const V x = c1 * P(0, 0) + s1 * P(1, 0);
  const V X1 = c1 * P(0, 1) + s1 * P(1, 1);
  const V X2 = c1 * P(0, 2) + s1 * P(1, 2);
  const V sg = sqrtLanes(X1 * X1 + X2 * X2);
  const V gamma = atan2Lanes(sg, x);
  const V q5 = wrapLanes<V>(g.psi5 + s * gamma);
  const V sX1 = s * X1, sX2 = s * X2;
  const V q6 = atan2Lanes(sX1, sX2);
  const V inv_sg = 1.0 / sg;
  const V c6 = sX2 * inv_sg, s6 = sX1 * inv_sg;

  // theta from axis 5.
  const V v0 = c6 * P(0, 1) - s6 * P(0, 2);
  const V v1 = c6 * P(1, 1) - s6 * P(1, 2);
  const V v2 = c6 * P(2, 1) - s6 * P(2, 2);
  const V ty5 = c1 * v1 - s1 * v0;
  const V ct_raw = ur.w5_f * ty5 + ur.w5_z * v2, st_raw = ur.w5_f * v2 - ur.w5_z * ty5;
  const V inv_nt = 1.0 / sqrtLanes(ct_raw * ct_raw + st_raw * st_raw);
  const V ct = ct_raw * inv_nt, st = st_raw * inv_nt;

  // Axis 4 in the arm plane, and the planar arm reaching it.
  const V cf = c1 * in.alpha2 - s1 * in.alpha1;
  const V px = cf - (ct * ur.c_x - st * ur.c_y);
  const V py = in.h - (st * ur.c_x + ct * ur.c_y);
  const double L2 = g.upper_arm, L3 = g.forearm;
  const double k3 = L3 / L2, inv_2L2L3 = 1 / (2 * L2 * L3);
  const V tx = px - g.shoulder_x, ty = py - g.shoulder_y;
  const V D2 = tx * tx + ty * ty;
  const V D = sqrtLanes(D2);
  const Mask reached =
      (D <= L2 + L3 + kReachTolerance) & (D >= std::abs(L2 - L3) - kReachTolerance);
  const V cth = clampLanes<V>((D2 - L2 * L2 - L3 * L3) * inv_2L2L3, -1.0, 1.0);
  const V sth = minLanes(triangleArea4Lanes<V>(std::max(L2, L3), std::min(L2, L3), D) * inv_2L2L3,
                         broadcast<V>(1.0));
  const V theta0 = atan2Lanes(sth, cth);
  const V up_sign = -fs * front;

  // A wrist-singular lane divides by sg ~ 0: its arm comes out NaN and "not reached", so it
  // sends the pose to solveUr whether its arm reaches or not.
  const Mask wrist_singular = sg < kWristSingularTolerance;
  Mask singular = wrist_singular;
  constexpr size_t kLanes = sizeof(V) / sizeof(double);
  for (int elbow = 0; elbow < 2; ++elbow) {
    const V elbow_sign = elbow == 0 ? up_sign : -up_sign;
    const V ste = elbow_sign * sth;
    const V ex = g.a_x + k3 * (cth * g.a_x - ste * g.a_y);
    const V ey = g.a_y + k3 * (ste * g.a_x + cth * g.a_y);
    const V cr = ex * ty - ey * tx, dt = ex * tx + ey * ty;
    const V q2 = atan2Lanes(cr, dt);
    const V nn = sqrtLanes(cr * cr + dt * dt);
    singular = singular | (nn < 1e-24);
    const V inv_nn = 1.0 / nn;
    const V c2 = dt * inv_nn, s2 = cr * inv_nn;
    const V c3 = cth * g.cos_psi + ste * g.sin_psi;
    const V s3 = ste * g.cos_psi - cth * g.sin_psi;
    const V q3 = g.s3 * wrapLanes<V>(elbow_sign * theta0 - g.psi);
    const V c23 = c2 * c3 - s2 * s3, s23 = s2 * c3 + c2 * s3;
    const V q4 = ur.s4 * atan2Lanes(st * c23 - ct * s23, ct * c23 + st * s23);
    // Lane first + i is shoulder (first + i) / 2, wrist (first + i) % 2: branch 4 shoulder +
    // 2 elbow + wrist, stored at laneOfBranch.
    const std::array<V, kDof> q{q1, q2, q3, q4, q5, q6};
    for (size_t i = 0; i < kLanes; ++i) {
      const size_t lane = first + i;
      const int branch = static_cast<int>(lane / 2) * 4 + elbow * 2 + static_cast<int>(lane % 2);
      const auto l = static_cast<size_t>(laneOfBranch(branch));
      for (size_t j = 0; j < static_cast<size_t>(kDof); ++j) out.q[j][l] = q[j][i];
      out.wrist[l] = sg[i];
      out.elbow[l] = sth[i];
      if ((laneBits<V>(reached) >> i & 1) != 0) out.valid |= 1 << l;
    }
  }
  return !anyLane<V>(wrist_singular) && !anyLane<V>(reached & singular);
}

UrLaneInput laneInput(const AnalyticIkGeometry& g, const Pose& X_BF, bool& regular) {
  const Rotation R = X_BF.linear();
  const Vector3 r = X_BF.translation() + R * g.c_F - g.o1;
  UrLaneInput in;
  in.alpha1 = g.u.dot(r);
  in.alpha2 = g.f.dot(r);
  in.h = g.z1.dot(r);
  const double rho2 = in.alpha1 * in.alpha1 + in.alpha2 * in.alpha2;
  // As locateWristCentre: (rho - b)(rho + b) keeps the digits next to the shoulder singularity.
  const double rho = std::sqrt(rho2), b = std::abs(g.beta);
  const double S2 = (rho - b) * (rho + b);
  regular = rho2 >= kShoulderSingularTolerance * kShoulderSingularTolerance && S2 >= 0;
  in.S = regular ? std::sqrt(S2) : 0.0;
  in.inv_rho2 = regular ? 1 / rho2 : 0.0;
  in.P.noalias() = g.Zt * (R * g.ur.H);
  return in;
}

bool solveUrLanesBaseline(const AnalyticIkGeometry& g, const Pose& X_BF, AnalyticIkLanes& out) {
  bool regular = false;
  const UrLaneInput in = laneInput(g, X_BF, regular);
  if (!regular) return false;
  out.valid = 0;
  out.shoulder = in.S;
  const bool a = solveUrLanes<Double2>(g, in, out, 0);
  return solveUrLanes<Double2>(g, in, out, 2) && a && out.valid != 0;
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) bool solveUrLanesAvx2(const AnalyticIkGeometry& g,
                                                          const Pose& X_BF, AnalyticIkLanes& out) {
  bool regular = false;
  const UrLaneInput in = laneInput(g, X_BF, regular);
  if (!regular) return false;
  out.valid = 0;
  out.shoulder = in.S;
  return solveUrLanes<Double4>(g, in, out, 0) && out.valid != 0;
}
#endif
#endif

}  // namespace

UrLaneKernel bestUrLaneKernel() {
#if defined(PICKPLACE_LANES)
#if defined(__x86_64__)
  if (detail::cpuHasAvx2Fma()) return &solveUrLanesAvx2;
#endif
  return &solveUrLanesBaseline;
#else
  return nullptr;
#endif
}

UrLaneKernel baselineUrLaneKernel() {
#if defined(PICKPLACE_LANES)
  return &solveUrLanesBaseline;
#else
  return nullptr;
#endif
}

}  // namespace pickplace
