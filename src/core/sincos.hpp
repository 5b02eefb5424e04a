#pragma once
// sin and cos of a few angles at once, inline and branch-free, for the FK hot path: libm's
// sin and cos each check for huge arguments and cost more than the polynomial itself.
//
// Cody-Waite reduction by pi/2 in three parts (exact for |x| < 2^19 rad), then the classic
// minimax polynomials on [-pi/4, pi/4] (the coefficients every libm descended from fdlibm
// uses). Error below 2 ulp; tests/unit/sincos_test.cpp checks it against std::sin/std::cos.
// Angles beyond kMaxReducible fall back to libm.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/lanes.hpp"

namespace pickplace::detail {

inline constexpr double kMaxReducible = 1e5;

/// The same operations on a double or on a GCC vector of doubles (two angles per SSE2
/// register): every step is plain arithmetic, so the lanes give bit-for-bit the scalar result.
template <class T>
inline void sincosReducedT(T x, T& s, T& c) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;  // first 33 bits of pi/2
  constexpr double kPio2_2 = 6.07710050630396597660e-11;  // next 33 bits
  constexpr double kPio2_3 = 2.02226624879595063154e-21;  // the rest
  const T kd = roundToInteger<T>(x * kTwoOverPi);
  const T r = ((x - kd * kPio2_1) - kd * kPio2_2) - kd * kPio2_3;
  const T z = r * r;
  const T sin_r =
      r + r * z *
              (-1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
                    z * (-1.98412698298579493134e-04 +
                         z * (2.75573137070700676789e-06 + z * (-2.50507602534068634195e-08 +
                                                                z * 1.58969099521155010221e-10)))));
  const T cos_r =
      1.0 - 0.5 * z +
      z * z *
          (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  // Quadrant m = kd mod 4 without branches or integer conversion, so that a loop over several
  // angles vectorises: floor(kd / 4) by the same rounding trick (kd / 4 - 0.375 is never within
  // 0.125 of a half-integer). Then (A, B) = (cos, sin)(m pi / 2), each in {-1, 0, 1}, from the
  // cubic through the four quadrants; the numerators are multiples of 3, so the division is exact.
  const T m = kd - 4.0 * roundToInteger<T>(kd * 0.25 - 0.375);
  const T m1 = m - 1.0;
  const T A = (3.0 - m - 3.0 * m * m + m * m * m) / 3.0;
  const T B = (3.0 - m1 - 3.0 * m1 * m1 + m1 * m1 * m1) / 3.0;
  s = sin_r * A + cos_r * B;
  c = cos_r * A - sin_r * B;
}

inline void sincosReduced(double x, double& s, double& c) {
  sincosReducedT<double>(x, s, c);
}

#if defined(PICKPLACE_LANES)
/// sin and cos of two angles at once (|x| < kMaxReducible).
inline void sincosReduced2(double x0, double x1, double& s0, double& c0, double& s1, double& c1) {
  const Double2 x = {x0, x1};
  Double2 s, c;
  sincosReducedT<Double2>(x, s, c);
  s0 = s[0];
  s1 = s[1];
  c0 = c[0];
  c1 = c[1];
}
#else
inline void sincosReduced2(double x0, double x1, double& s0, double& c0, double& s1, double& c1) {
  sincosReduced(x0, s0, c0);
  sincosReduced(x1, s1, c1);
}
#endif

inline void sincos(double x, double& s, double& c) {
  if (std::abs(x) < kMaxReducible) {
    sincosReduced(x, s, c);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

}  // namespace pickplace::detail
