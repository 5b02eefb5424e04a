// The four arm solutions of a regular pose in the lanes of one vector (analytic_ik_lanes.hpp).
// Written once as a template on the vector type and compiled twice: for the baseline
// instruction set and, in a function with target("avx2,fma"), for processors that have them.
#include "kinematics/analytic_ik_lanes.hpp"

// Every function taking or giving a vector here is always inlined into the two kernels, so the
// AVX calling convention GCC warns about (-Wpsabi) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "core/atan2.hpp"
#include "core/cpu_features.hpp"
#include "core/lanes.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/ik.hpp"

namespace pickplace::detail {
namespace {

#if defined(PICKPLACE_LANES)
template <class V>
[[gnu::always_inline]] inline V wrapLanes(const V& a) {
  return select<V>(a > kPi, a - 2 * kPi, select<V>(a < -kPi, a + 2 * kPi, a));
}

/// 4 x the area of the triangle with sides x, y, z (Kahan), lane by lane; 0 where they do not
/// close. The sides sorted by min and max: x and y are constants with x >= y.
template <class V>
[[gnu::always_inline]] inline V triangleArea4Lanes(double x0, double y0, const V& z0) {
  const V x = maxLanes(broadcast<V>(x0), z0), m = minLanes(broadcast<V>(x0), z0);
  const V y = maxLanes(broadcast<V>(y0), m), z = minLanes(broadcast<V>(y0), m);
  const V p = (x + (y + z)) * (z - (x - y)) * (z + (x - y)) * (x + (y - z));
  return sqrtLanes(maxLanes(p, V{}));
}

/// A column (n0, n1, n2) of N = Ct Rx(-angle23) Rz(-q1) Q from that column of Q.
template <class V>
[[gnu::always_inline]] inline void wristColumn(const Rotation& C, const V& c1, const V& s1,
                                               const V& c23, const V& s23,
                                               const std::array<double, 3>& Q, V& n0, V& n1,
                                               V& n2) {
  const V r0 = c1 * Q[0] + s1 * Q[1];
  const V r1 = c1 * Q[1] - s1 * Q[0];
  const V u1 = c23 * r1 + s23 * Q[2];
  const V u2 = c23 * Q[2] - s23 * r1;
  n0 = C(0, 0) * r0 + C(0, 1) * u1 + C(0, 2) * u2;
  n1 = C(1, 0) * r0 + C(1, 1) * u1 + C(1, 2) * u2;
  n2 = C(2, 0) * r0 + C(2, 1) * u1 + C(2, 2) * u2;
}

/// Lanes first, first + 1, ... of the four (all four for a Double4, two for a Double2: a
/// Double4 split into SSE2 halves goes through memory lane by lane).
template <class V>
[[gnu::always_inline]] inline bool solveLanes(const AnalyticIkGeometry& g, const IkLaneInput& in,
                                              AnalyticIkLanes& out, size_t first) {
  using Mask = LaneMask<V>;
  const double fs = g.forward_sign;
  // Lane l = 2 shoulder + elbow. Shoulder front (0) / back (1): the sign sigma of the general
  // path; elbow up (0) / down (1): the sign of the elbow angle, -fs front for up.
  constexpr std::array<double, kIkLanes> kShoulderSign{-1, -1, 1, 1}, kElbowSign{-1, 1, 1, -1};
  const V sigma = loadLanes<V>(kShoulderSign, first) * fs;
  const V elbow_sign = loadLanes<V>(kElbowSign, first) * fs;

  // Joint 1.
  const V c1_raw = (in.alpha1 * g.beta - sigma * in.alpha2 * in.S) * in.inv_rho2;
  const V s1_raw = (in.alpha2 * g.beta + sigma * in.alpha1 * in.S) * in.inv_rho2;
  const V q1 = atan2Lanes(s1_raw, c1_raw);
  const V inv_n = 1.0 / sqrtLanes(c1_raw * c1_raw + s1_raw * s1_raw);
  const V c1 = c1_raw * inv_n, s1 = s1_raw * inv_n;

  // Joints 2 and 3: the planar arm.
  const double L2 = g.upper_arm, L3 = g.forearm;
  const double k3 = L3 / L2, inv_2L2L3 = 1 / (2 * L2 * L3);
  const V tx = (c1 * in.alpha2 - s1 * in.alpha1) - g.shoulder_x;
  const double ty = in.h - g.shoulder_y;
  const V D2 = tx * tx + ty * ty;
  const V D = sqrtLanes(D2);
  const Mask reached =
      (D <= L2 + L3 + kReachTolerance) & (D >= std::abs(L2 - L3) - kReachTolerance);
  const V cth = clampLanes<V>((D2 - L2 * L2 - L3 * L3) * inv_2L2L3, -1.0, 1.0);
  const V sth = minLanes(triangleArea4Lanes<V>(std::max(L2, L3), std::min(L2, L3), D) * inv_2L2L3,
                         broadcast<V>(1.0));
  const V theta0 = atan2Lanes(sth, cth);
  const V st = elbow_sign * sth;
  const V ex = g.a_x + k3 * (cth * g.a_x - st * g.a_y);
  const V ey = g.a_y + k3 * (st * g.a_x + cth * g.a_y);
  const V cr = ex * ty - ey * tx, dt = ex * tx + ey * ty;
  const V q2 = atan2Lanes(cr, dt);
  const V nn = sqrtLanes(cr * cr + dt * dt);
  const V inv_nn = 1.0 / nn;
  const V c2 = dt * inv_nn, s2 = cr * inv_nn;
  const V c3 = cth * g.cos_psi + st * g.sin_psi;
  const V s3 = st * g.cos_psi - cth * g.sin_psi;
  const V q3 = g.s3 * wrapLanes<V>(elbow_sign * theta0 - g.psi);
  const V c23 = c2 * c3 - s2 * s3, s23 = s2 * c3 + c2 * s3;

  // The wrist: columns 0 and 2 of N = Ct Rx(-(q2 + s3 q3)) Rz(-q1) Q.
  V N00, N10, N20, N02, N12, N22;
  wristColumn<V>(g.Ct, c1, s1, c23, s23, in.Q_col0, N00, N10, N20);
  wristColumn<V>(g.Ct, c1, s1, c23, s23, in.Q_col2, N02, N12, N22);
  // N = Rz(q4) Rx(q5 - psi5) Rz(q6).
  const V cb = N22;
  const V sb_abs = sqrtLanes(N02 * N02 + N12 * N12);
  const V sb = g.noflip_sign * sb_abs;
  const V inv_sb = 1.0 / sb;
  const V sa = N02 * inv_sb, ca = -N12 * inv_sb;
  const V q4 = atan2Lanes(sa, ca);
  const V b = atan2Lanes(sb, cb);
  const V c_cos = ca * N00 + sa * N10;
  const V c_sin = cb * (ca * N10 - sa * N00) + sb * N20;
  const V q6 = atan2Lanes(c_sin, c_cos);
  const V q5 = wrapLanes<V>(g.psi5 + b);

  // Noflip in lanes first.., flip in 4 + first..; joints 1-3 are the same for both.
  const size_t flip = first + 4;
  storeLanes(q1, out.q[0], first);
  storeLanes(q1, out.q[0], flip);
  storeLanes(q2, out.q[1], first);
  storeLanes(q2, out.q[1], flip);
  storeLanes(q3, out.q[2], first);
  storeLanes(q3, out.q[2], flip);
  storeLanes(q4, out.q[3], first);
  storeLanes(wrapLanes<V>(q4 + kPi), out.q[3], flip);
  storeLanes(q5, out.q[4], first);
  storeLanes(wrapLanes<V>(wrapLanes<V>(broadcast<V>(2 * g.psi5)) - q5), out.q[4], flip);
  storeLanes(q6, out.q[5], first);
  storeLanes(wrapLanes<V>(q6 + kPi), out.q[5], flip);
  storeLanes(sb_abs, out.wrist, first);
  storeLanes(sb_abs, out.wrist, flip);
  storeLanes(sth, out.elbow, first);
  storeLanes(sth, out.elbow, flip);
  const int bits = laneBits<V>(reached) << first;
  out.valid |= bits | bits << 4;
  return !anyLane<V>(reached & ((nn < 1e-24) | (sb_abs < kWristSingularTolerance)));
}
#endif

}  // namespace

#if defined(PICKPLACE_LANES)
bool solveIkLanesBaseline(const AnalyticIkGeometry& g, const IkLaneInput& in,
                          AnalyticIkLanes& out) {
  out.valid = 0;
  out.shoulder = in.S;
  const bool regular = solveLanes<Double2>(g, in, out, 0);
  return solveLanes<Double2>(g, in, out, 2) && regular;
}

#if defined(__x86_64__)
namespace {
__attribute__((target("avx2,fma"))) bool solveIkLanesAvx2Impl(const AnalyticIkGeometry& g,
                                                              const IkLaneInput& in,
                                                              AnalyticIkLanes& out) {
  out.valid = 0;
  out.shoulder = in.S;
  return solveLanes<Double4>(g, in, out, 0);
}
}  // namespace
const IkLaneKernel solveIkLanesAvx2 = &solveIkLanesAvx2Impl;
#else
const IkLaneKernel solveIkLanesAvx2 = nullptr;
#endif

#endif

IkLaneKernel bestIkLaneKernel() {
#if defined(PICKPLACE_LANES)
  if (cpuHasAvx2Fma()) return solveIkLanesAvx2;
  return &solveIkLanesBaseline;
#else
  return nullptr;
#endif
}

}  // namespace pickplace::detail
