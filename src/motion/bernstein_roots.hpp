#pragma once
// Real roots of a polynomial of degree <= 8 in an interval, by Bernstein subdivision: the
// polynomial in the Bernstein basis of the interval has at least as many sign changes among
// its coefficients as roots there (Descartes), none means no root and one exactly one, so
// most intervals are settled by one conversion and a root by a bracketed solve. Internal to
// src/motion.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace pickplace::detail {

constexpr int kMaxBernsteinDegree = 8;

/// c[0] + c[1] x + ... + c[n] x^n (Horner).
inline double hornerEval(const double* c, int n, double x) {
  double r = c[n];
  for (int k = n - 1; k >= 0; --k) r = r * x + c[k];
  return r;
}

namespace bernstein_detail {

inline int signChanges(const double* b, int n) {
  int changes = 0, last = 0;
  for (int i = 0; i <= n; ++i) {
    const int s = b[i] > 0 ? 1 : (b[i] < 0 ? -1 : 0);
    if (s != 0) {
      if (last != 0 && s != last) ++changes;
      last = s;
    }
  }
  return changes;
}

/// The root of f in [lo, hi] where f(lo) and f(hi) differ in sign: regula falsi (Illinois)
/// in x to a bracket of a few ulps.
inline double solveBracket(const double* c, int n, double lo, double hi) {
  double flo = hornerEval(c, n, lo), fhi = hornerEval(c, n, hi);
  // An end that is a root itself (of a root there, the one sign change is inside): halve
  // towards the other end until the sign is the other one's opposite.
  for (int it = 0; it < 60 && flo == 0 && fhi != 0; ++it) {
    const double m = 0.5 * (lo + hi), fm = hornerEval(c, n, m);
    if (fm == 0 || (fm < 0) != (fhi < 0)) {
      lo = m, flo = fm;
    } else {
      hi = m, fhi = fm;
    }
  }
  for (int it = 0; it < 60 && fhi == 0 && flo != 0; ++it) {
    const double m = 0.5 * (lo + hi), fm = hornerEval(c, n, m);
    if (fm == 0 || (fm < 0) != (flo < 0)) {
      hi = m, fhi = fm;
    } else {
      lo = m, flo = fm;
    }
  }
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  if ((flo < 0) == (fhi < 0)) return std::abs(flo) < std::abs(fhi) ? lo : hi;  // rounding
  int side = 0;
  for (int it = 0; it < 100; ++it) {
    double x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    if (!(x > lo && x < hi)) break;  // no double between them
    const double fx = hornerEval(c, n, x);
    if (fx == 0) return x;
    if ((fx < 0) == (flo < 0)) {
      lo = x, flo = fx;
      if (side == -1) fhi /= 2;
      side = -1;
    } else {
      hi = x, fhi = fx;
      if (side == 1) flo /= 2;
      side = 1;
    }
    if (hi - lo <= 4e-16 * std::max(std::abs(lo), std::abs(hi))) break;
  }
  return std::abs(flo) < std::abs(fhi) ? lo : hi;
}

using RatioTable =
    std::array<std::array<std::array<double, kMaxBernsteinDegree + 1>, kMaxBernsteinDegree + 1>,
               kMaxBernsteinDegree + 1>;
/// C(i, k) / C(n, k) for k <= i <= n <= kMaxBernsteinDegree: [n][i][k].
constexpr RatioTable ratios() {
  RatioTable t{};
  auto binomial = [](int n, int k) {
    double r = 1;
    for (int m = 1; m <= k; ++m) r = r * (n - k + m) / m;
    return r;
  };
  for (int n = 0; n <= kMaxBernsteinDegree; ++n)
    for (int i = 0; i <= n; ++i)
      for (int k = 0; k <= i; ++k)
        t[static_cast<size_t>(n)][static_cast<size_t>(i)][static_cast<size_t>(k)] =
            binomial(i, k) / binomial(n, k);
  return t;
}

struct Search {
  const double* c;  // power basis in x
  int n;
  double x0, w;  // x = x0 + w t
  double* out;
  int count = 0, capacity = 0;
  void add(double x) {
    if (count < capacity) out[count++] = x;
  }
  /// b: the Bernstein coefficients on [t0, t1].
  void isolate(const double* b, double t0, double t1, int depth) {
    const int changes = signChanges(b, n);
    if (changes == 0) return;
    if (changes == 1) {
      add(solveBracket(c, n, x0 + w * t0, x0 + w * t1));
      return;
    }
    const double tm = 0.5 * (t0 + t1);
    if (depth >= 60 || !(tm > t0 && tm < t1)) {  // a multiple root (or a cluster): its place
      add(x0 + w * tm);
      return;
    }
    // de Casteljau at the midpoint: the left half's coefficients and the right half's.
    std::array<double, kMaxBernsteinDegree + 1> left{}, right{}, work{};
    std::copy(b, b + n + 1, work.begin());
    for (int k = 0; k <= n; ++k) {
      left[static_cast<size_t>(k)] = work[0];
      right[static_cast<size_t>(n - k)] = work[static_cast<size_t>(n - k)];
      for (int i = 0; i < n - k; ++i)
        work[static_cast<size_t>(i)] =
            0.5 * (work[static_cast<size_t>(i)] + work[static_cast<size_t>(i + 1)]);
    }
    isolate(left.data(), t0, tm, depth + 1);
    isolate(right.data(), tm, t1, depth + 1);
  }
};

}  // namespace bernstein_detail

/// The Bernstein coefficients b[0..n] of c[0] + ... + c[n] x^n on [lo, hi]
/// (n <= kMaxBernsteinDegree): between their smallest and largest is every value there.
inline void bernsteinCoefficients(const double* c, int n, double lo, double hi, double* b) {
  // g(t) = f(lo + w t) in the power basis of t: a Taylor shift by lo, then the scaling by w.
  const double w = hi - lo;
  std::array<double, kMaxBernsteinDegree + 1> g{};
  std::copy(c, c + n + 1, g.begin());
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k)
      g[static_cast<size_t>(k)] += lo * g[static_cast<size_t>(k + 1)];
  double wk = 1;
  for (int k = 0; k <= n; ++k) g[static_cast<size_t>(k)] *= wk, wk *= w;
  // b_i = sum_{k <= i} C(i, k) / C(n, k) g_k.
  static constexpr auto kRatio = bernstein_detail::ratios();
  const auto& ratio = kRatio[static_cast<size_t>(n)];
  for (int i = 0; i <= n; ++i) {
    double sum = 0;
    for (int k = 0; k <= i; ++k)
      sum += ratio[static_cast<size_t>(i)][static_cast<size_t>(k)] * g[static_cast<size_t>(k)];
    b[i] = sum;
  }
}

/// Bounds of c[0] + ... + c[n] x^n over [lo, hi]: {smallest, largest} Bernstein coefficient.
inline std::pair<double, double> polynomialBounds(const double* c, int n, double lo, double hi) {
  std::array<double, kMaxBernsteinDegree + 1> b{};
  bernsteinCoefficients(c, n, lo, hi, b.data());
  const auto [mn, mx] = std::minmax_element(b.begin(), b.begin() + n + 1);
  return {*mn, *mx};
}

/// The real roots of c[0] + ... + c[n] x^n (n <= kMaxBernsteinDegree) in [lo, hi], ascending,
/// at most `capacity` into out; returns their count. A multiple root is reported once or twice
/// (at the place where the subdivision stopped); the caller polishes and checks each.
inline int bernsteinRoots(const double* c, int n, double lo, double hi, double* out, int capacity) {
  while (n > 0 && c[n] == 0) --n;
  if (n <= 0 || !(hi > lo)) return 0;
  const double w = hi - lo;
  std::array<double, kMaxBernsteinDegree + 1> b{};
  bernsteinCoefficients(c, n, lo, hi, b.data());
  bernstein_detail::Search s{c, n, lo, w, out, 0, capacity};
  s.isolate(b.data(), 0, 1, 0);  // left halves first: ascending
  return s.count;
}

}  // namespace pickplace::detail
