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

/// Two atan2 at once (y0, x0) and (y1, x1), the same operations on both lanes of an SSE2
/// register: two independent angles for the price of about one.
inline void atan2Fast2(double y0, double x0, double y1, double x1, double& a0, double& a1) {
#if defined(__SSE2__)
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
  den = select(_mm_cmpeq_pd(den, _mm_setzero_pd()), _mm_set1_pd(1.0), den);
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
  constexpr double kPio4 = 7.85398163397448278999e-01, kPio2 = 1.57079632679489655800e+00,
                   kPi = 3.14159265358979311600e+00, kPio2Low = 6.123233995736765886130e-17;
  __m128d a = _mm_add_pd(t, _mm_mul_pd(t, _mm_div_pd(_mm_mul_pd(z, p), q)));
  a = select(upper, _mm_add_pd(_mm_set1_pd(kPio4), _mm_add_pd(a, _mm_set1_pd(0.5 * kPio2Low))), a);
  a = select(y_major, _mm_add_pd(_mm_sub_pd(_mm_set1_pd(kPio2), a), _mm_set1_pd(kPio2Low)), a);
  const __m128d left = _mm_cmplt_pd(_mm_or_pd(_mm_and_pd(sign_bit, x), _mm_set1_pd(1.0)),
                                    _mm_setzero_pd());  // x < 0 or x = -0
  a = select(left, _mm_add_pd(_mm_sub_pd(_mm_set1_pd(kPi), a), _mm_set1_pd(2 * kPio2Low)), a);
  a = _mm_or_pd(a, _mm_and_pd(sign_bit, y));  // a >= 0 here: copysign is an or
  a0 = _mm_cvtsd_f64(a);
  a1 = _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
#else
  a0 = atan2Fast(y0, x0);
  a1 = atan2Fast(y1, x1);
#endif
}

}  // namespace pickplace::detail
