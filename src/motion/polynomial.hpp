#pragma once
// Small dense polynomials (degree <= 5) for the profile code: evaluation, roots in an interval,
// and the largest magnitude over an interval. Internal to src/motion.
#include <algorithm>
#include <array>
#include <cmath>

namespace pickplace::detail {

/// c[0] + c[1] t + ... + c[n] t^n (Horner).
inline double polyEval(const double* c, int n, double t) {
  double r = c[n];
  for (int k = n - 1; k >= 0; --k) r = r * t + c[k];
  return r;
}

/// Coefficients of the derivative into d (degree n - 1).
inline void polyDerivative(const double* c, int n, double* d) {
  for (int k = 1; k <= n; ++k) d[k - 1] = static_cast<double>(k) * c[k];
}

/// Roots of the degree-n polynomial in [lo, hi], ascending, into out (at most n); returns the
/// count. Each monotone piece between the derivative's roots is bisected to machine precision.
inline int polyRoots(const double* c, int n, double lo, double hi, double* out) {
  while (n > 0 && c[n] == 0.0) --n;
  if (n <= 0) return 0;
  if (n == 1) {
    const double r = -c[0] / c[1];
    if (r >= lo && r <= hi) {
      out[0] = r;
      return 1;
    }
    return 0;
  }
  std::array<double, 6> d{};
  polyDerivative(c, n, d.data());
  std::array<double, 7> edges{};
  int m = 0;
  edges[static_cast<size_t>(m++)] = lo;
  std::array<double, 5> crit{};
  const int nc = polyRoots(d.data(), n - 1, lo, hi, crit.data());
  for (int k = 0; k < nc; ++k) edges[static_cast<size_t>(m++)] = crit[static_cast<size_t>(k)];
  edges[static_cast<size_t>(m++)] = hi;
  int count = 0;
  for (int k = 0; k + 1 < m; ++k) {
    double a = edges[static_cast<size_t>(k)], b = edges[static_cast<size_t>(k + 1)];
    double fa = polyEval(c, n, a), fb = polyEval(c, n, b);
    if (fa == 0.0) {
      if (count == 0 || out[count - 1] != a) out[count++] = a;
      continue;
    }
    if (fb == 0.0) continue;  // picked up as the next piece's left end (or at hi below)
    if ((fa < 0) == (fb < 0)) continue;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (a + b);
      if (mid <= a || mid >= b) break;
      const double fm = polyEval(c, n, mid);
      if (fm == 0.0) {
        a = b = mid;
        break;
      }
      if ((fm < 0) == (fa < 0)) {
        a = mid;
        fa = fm;
      } else {
        b = mid;
      }
    }
    out[count++] = 0.5 * (a + b);
  }
  if (polyEval(c, n, hi) == 0.0 && (count == 0 || out[count - 1] != hi) && count < n)
    out[count++] = hi;
  return count;
}

/// max |p(t)| over [lo, hi]: the ends and the stationary points.
inline double polyMaxAbs(const double* c, int n, double lo, double hi) {
  double best = std::max(std::abs(polyEval(c, n, lo)), std::abs(polyEval(c, n, hi)));
  if (n >= 2) {
    std::array<double, 6> d{};
    polyDerivative(c, n, d.data());
    std::array<double, 5> r{};
    const int nr = polyRoots(d.data(), n - 1, lo, hi, r.data());
    for (int k = 0; k < nr; ++k)
      best = std::max(best, std::abs(polyEval(c, n, r[static_cast<size_t>(k)])));
  }
  return best;
}

/// The smallest duration >= lower for which feasible(T) holds: a geometric scan in 2 % steps,
/// then bisection of the first bracket to 1e-13 relative. NaN when none below 1e7 s.
template <class Feasible>
double smallestFeasibleDuration(double lower, Feasible feasible) {
  double T = std::max(lower, 1e-9);
  if (feasible(T)) return T;
  for (int k = 0; k < 4000 && T < 1e7; ++k) {
    const double prev = T;
    T *= 1.02;
    if (feasible(T)) {
      double lo = prev, hi = T;
      for (int it = 0; it < 100 && hi - lo > 1e-13 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (feasible(mid) ? hi : lo) = mid;
      }
      return hi;
    }
  }
  return std::nan("");
}

}  // namespace pickplace::detail
