#pragma once
// atan2, inline and branch-free, for the closed-form IK: it takes about 20 angles per pose, and
// libm's atan2 is an out-of-line call with several branches, so independent angles cannot
// overlap. Two angles per call where the solver has two independent ones (atan2Fast2).
//
// The reduction and rational approximation of Cephes' atan (S. L. Moshier, "Methods and Programs
// for Mathematical Functions", 1989; the same coefficients as Go's math.Atan): atan on
// [-0.21, 0.66] as t + t z P(z)/Q(z), z = t^2, relative error 1.8e-16. The ratio min/max of
// |y|, |x| is in [0, 1]; above 0.66 atan(r) = pi/4 + atan((r - 1)/(r + 1)) is taken straight
// from the inputs as (min - max)/(min + max). Then the octant and quadrant by symmetry.
// Error within 2 ulp of libm for finite inputs, signed zeros as libm (atan2(+-0, -0) = +-pi);
// tests/unit/atan2_test.cpp checks it. Inputs must be finite.
#include <cmath>

#include "core/lanes.hpp"

namespace pickplace::detail {

inline constexpr double kAtan2Pio4 = 7.85398163397448278999e-01;      // pi/4 rounded down
inline constexpr double kAtan2Pio2 = 1.57079632679489655800e+00;      // pi/2 rounded down
inline constexpr double kAtan2Pi = 3.14159265358979311600e+00;        // pi rounded down
inline constexpr double kAtan2Pio2Low = 6.123233995736765886130e-17;  // pi/2 - kAtan2Pio2

#if defined(PICKPLACE_LANES)
/// atan2 of every lane of a vector (Double2, Double4): every step on all lanes and every
/// selection a bit mask, so no branch depends on the data (the compiler turns a plain ?: on
/// doubles into branches, which mispredict half the time here). Always inlined: it takes the
/// instruction set of its caller.
template <class V>
[[gnu::always_inline]] inline V atan2Lanes(const V& y, const V& x) {
  using Mask = LaneMask<V>;
  const V ax = absLanes(x), ay = absLanes(y);
  const Mask y_major = ay > ax;
  const V big = maxLanes(ax, ay), small = minLanes(ax, ay);
  const Mask upper = small > 0.66 * big;
  const V num = select<V>(upper, small - big, small);
  V den = select<V>(upper, small + big, big);
  den = select<V>(den == 0.0, broadcast<V>(1.0), den);  // atan2(0, 0) = 0
  const V t = num / den;
  const V z = t * t;
  V p = -8.750608600031904122785e-01 * z - 1.615753718733365076637e+01;
  p = p * z - 7.500855792314704667340e+01;
  p = p * z - 1.228866684490136173410e+02;
  p = p * z - 6.485021904942025371773e+01;
  V q = z + 2.485846490142306297962e+01;
  q = q * z + 1.650270098316988542046e+02;
  q = q * z + 4.328810604912902668951e+02;
  q = q * z + 4.853903996359136964868e+02;
  q = q * z + 1.945506571482613964425e+02;
  V a = t + t * (z * p / q);  // atan(t)
  // atan(small / big), in [0, pi/4]
  a = select<V>(upper, kAtan2Pio4 + (a + 0.5 * kAtan2Pio2Low), a);
  // atan(|y| / |x|), in [0, pi/2]
  a = select<V>(y_major, (kAtan2Pio2 - a) + kAtan2Pio2Low, a);
  const Mask left = reinterpret_cast<Mask>(x) < 0;  // x < 0 or x = -0: the sign bit
  a = select<V>(left, (kAtan2Pi - a) + 2 * kAtan2Pio2Low, a);
  // a >= 0 here: copysign is an or
  return reinterpret_cast<V>(reinterpret_cast<Mask>(a) |
                             (reinterpret_cast<Mask>(y) & signBits<V>()));
}

/// Two atan2 at once, (y0, x0) and (y1, x1).
inline void atan2Fast2(double y0, double x0, double y1, double x1, double& a0, double& a1) {
  const Double2 a = atan2Lanes<Double2>(Double2{y0, y1}, Double2{x0, x1});
  a0 = a[0];
  a1 = a[1];
}

/// One atan2: the first lane of the pair (a packed operation costs what a scalar one does).
inline double atan2Fast(double y, double x) {
  return atan2Lanes<Double2>(Double2{y, y}, Double2{x, x})[0];
}
#else
/// The same steps in plain C++ where there is no SSE2 (here the selections may branch).
inline double atan2Fast(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const bool y_major = ay > ax;
  const double big = y_major ? ay : ax, small = y_major ? ax : ay;
  const bool upper = small > 0.66 * big;
  const double num = upper ? small - big : small;
  double den = upper ? small + big : big;
  if (den == 0) den = 1.0;
  const double t = num / den, z = t * t;
  const double p = (((-8.750608600031904122785e-01 * z - 1.615753718733365076637e+01) * z -
                     7.500855792314704667340e+01) *
                        z -
                    1.228866684490136173410e+02) *
                       z -
                   6.485021904942025371773e+01;
  const double q = ((((z + 2.485846490142306297962e+01) * z + 1.650270098316988542046e+02) * z +
                     4.328810604912902668951e+02) *
                        z +
                    4.853903996359136964868e+02) *
                       z +
                   1.945506571482613964425e+02;
  double a = t + t * (z * p / q);
  if (upper) a = kAtan2Pio4 + (a + 0.5 * kAtan2Pio2Low);
  if (y_major) a = kAtan2Pio2 - a + kAtan2Pio2Low;
  if (std::signbit(x)) a = kAtan2Pi - a + 2 * kAtan2Pio2Low;
  return std::copysign(a, y);
}
inline void atan2Fast2(double y0, double x0, double y1, double x1, double& a0, double& a1) {
  a0 = atan2Fast(y0, x0);
  a1 = atan2Fast(y1, x1);
}
#endif

}  // namespace pickplace::detail
