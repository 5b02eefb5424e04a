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

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pickplace::detail {

inline constexpr double kAtan2Pio4 = 7.85398163397448278999e-01;      // pi/4 rounded down
inline constexpr double kAtan2Pio2 = 1.57079632679489655800e+00;      // pi/2 rounded down
inline constexpr double kAtan2Pi = 3.14159265358979311600e+00;        // pi rounded down
inline constexpr double kAtan2Pio2Low = 6.123233995736765886130e-17;  // pi/2 - kAtan2Pio2

#if defined(__SSE2__)
/// Two atan2 at once, (y0, x0) and (y1, x1): every step on both lanes of an SSE2 register and
/// every selection a bit mask, so no branch depends on the data (the compiler turns a plain ?:
/// into branches, which mispredict half the time here).
inline void atan2Fast2(double y0, double x0, double y1, double x1, double& a0, double& a1) {
  const __m128d y = _mm_set_pd(y1, y0), x = _mm_set_pd(x1, x0);
  const __m128d sign_bit = _mm_set1_pd(-0.0);
  const __m128d ax = _mm_andnot_pd(sign_bit, x), ay = _mm_andnot_pd(sign_bit, y);
  const auto select = [](__m128d m, __m128d a, __m128d b) {
    return _mm_or_pd(_mm_and_pd(m, a), _mm_andnot_pd(m, b));
  };
  const __m128d y_major = _mm_cmpgt_pd(ay, ax);
  const __m128d big = _mm_max_pd(ax, ay), small = _mm_min_pd(ax, ay);
  const __m128d upper = _mm_cmpgt_pd(small, _mm_mul_pd(_mm_set1_pd(0.66), big));
  const __m128d num = select(upper, _mm_sub_pd(small, big), small);
  __m128d den = select(upper, _mm_add_pd(small, big), big);
  den = select(_mm_cmpeq_pd(den, _mm_setzero_pd()), _mm_set1_pd(1.0), den);  // atan2(0, 0) = 0
  const __m128d t = _mm_div_pd(num, den);
  const __m128d z = _mm_mul_pd(t, t);
  const auto madd = [](__m128d a, __m128d b, double c) {
    return _mm_add_pd(_mm_mul_pd(a, b), _mm_set1_pd(c));
  };
  __m128d p = madd(_mm_set1_pd(-8.750608600031904122785e-01), z, -1.615753718733365076637e+01);
  p = madd(p, z, -7.500855792314704667340e+01);
  p = madd(p, z, -1.228866684490136173410e+02);
  p = madd(p, z, -6.485021904942025371773e+01);
  __m128d q = _mm_add_pd(z, _mm_set1_pd(2.485846490142306297962e+01));
  q = madd(q, z, 1.650270098316988542046e+02);
  q = madd(q, z, 4.328810604912902668951e+02);
  q = madd(q, z, 4.853903996359136964868e+02);
  q = madd(q, z, 1.945506571482613964425e+02);
  __m128d a = _mm_add_pd(t, _mm_mul_pd(t, _mm_div_pd(_mm_mul_pd(z, p), q)));  // atan(t)
  // atan(small / big), in [0, pi/4]
  a = select(upper,
             _mm_add_pd(_mm_set1_pd(kAtan2Pio4), _mm_add_pd(a, _mm_set1_pd(0.5 * kAtan2Pio2Low))),
             a);
  // atan(|y| / |x|), in [0, pi/2]
  a = select(y_major,
             _mm_add_pd(_mm_sub_pd(_mm_set1_pd(kAtan2Pio2), a), _mm_set1_pd(kAtan2Pio2Low)), a);
  const __m128d left = _mm_cmplt_pd(_mm_or_pd(_mm_and_pd(sign_bit, x), _mm_set1_pd(1.0)),
                                    _mm_setzero_pd());  // x < 0 or x = -0
  a = select(left, _mm_add_pd(_mm_sub_pd(_mm_set1_pd(kAtan2Pi), a), _mm_set1_pd(2 * kAtan2Pio2Low)),
             a);
  a = _mm_or_pd(a, _mm_and_pd(sign_bit, y));  // a >= 0 here: copysign is an or
  a0 = _mm_cvtsd_f64(a);
  a1 = _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
}

/// One atan2: the first lane of the pair (a packed operation costs what a scalar one does).
inline double atan2Fast(double y, double x) {
  double a = 0, unused = 0;
  atan2Fast2(y, x, y, x, a, unused);
  return a;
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
