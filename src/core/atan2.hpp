#pragma once
// atan2, inline and branch-free, for the closed-form IK: it takes 22 angles per pose, and libm's
// atan2 is an out-of-line call with several branches, so independent angles cannot overlap.
//
// The reduction and rational approximation of Cephes' atan (S. L. Moshier, "Methods and Programs
// for Mathematical Functions", 1989; the same coefficients as Go's math.Atan): atan on
// [-0.21, 0.66] as t + t z P(z)/Q(z), z = t^2, relative error 1.8e-16. The ratio min/max of
// |y|, |x| is in [0, 1]; above 0.66 atan(r) = pi/4 + atan((r - 1)/(r + 1)) is taken straight
// from the inputs as (min - max)/(min + max). Then the octant and quadrant by symmetry.
// Error within 2 ulp of libm for finite inputs, signed zeros as libm (atan2(+-0, -0) = +-pi);
// tests/unit/atan2_test.cpp checks it. Inputs must be finite.
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pickplace::detail {

/// c ? a : b without a branch. The compiler turns a plain ?: (and even flag arithmetic) into
/// branches, and branches on the data mispredict half the time here.
#if defined(__SSE2__)
struct Mask {
  __m128d bits;
};
inline Mask greater(double a, double b) {
  return {_mm_cmpgt_sd(_mm_set_sd(a), _mm_set_sd(b))};
}
inline Mask equal(double a, double b) {
  return {_mm_cmpeq_sd(_mm_set_sd(a), _mm_set_sd(b))};
}
inline double pick(Mask m, double a, double b) {
  return _mm_cvtsd_f64(
      _mm_or_pd(_mm_and_pd(m.bits, _mm_set_sd(a)), _mm_andnot_pd(m.bits, _mm_set_sd(b))));
}
#else
struct Mask {
  bool on;
};
inline Mask greater(double a, double b) {
  return {a > b};
}
inline Mask equal(double a, double b) {
  return {a == b};
}
inline double pick(Mask m, double a, double b) {
  return m.on ? a : b;
}
#endif

inline double atan2Fast(double y, double x) {
  constexpr double kPio4 = 7.85398163397448278999e-01;      // pi/4 rounded down
  constexpr double kPio2 = 1.57079632679489655800e+00;      // pi/2 rounded down
  constexpr double kPi = 3.14159265358979311600e+00;        // pi rounded down
  constexpr double kPio2Low = 6.123233995736765886130e-17;  // pi/2 - kPio2
  const double ax = std::abs(x), ay = std::abs(y);
  const Mask y_major = greater(ay, ax);
  const double big = pick(y_major, ay, ax);
  const double small = pick(y_major, ax, ay);
  const Mask upper = greater(small, 0.66 * big);
  const double num = pick(upper, small - big, small);
  const double den = pick(upper, small + big, big);
  const double t = num / pick(equal(den, 0.0), 1.0, den);  // 0 for atan2(0, 0)
  const double z = t * t;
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
  double a = t + t * (z * p / q);                    // atan(t)
  a = pick(upper, kPio4 + (a + 0.5 * kPio2Low), a);  // atan(small / big), in [0, pi/4]
  a = pick(y_major, kPio2 - a + kPio2Low, a);        // atan(|y| / |x|), in [0, pi/2]
  a = pick(greater(0.0, std::copysign(1.0, x)), kPi - a + 2 * kPio2Low, a);  // x < 0 or -0
  return std::copysign(a, y);
}

}  // namespace pickplace::detail
