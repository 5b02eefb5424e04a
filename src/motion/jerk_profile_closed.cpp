// The peak-velocity shape of JerkProfile (jerk_shapes.hpp) in closed form: the minimum-time
// roots of its distance equation and the fixed-duration stretch, per form.
//
// Between the peak velocities where the shape changes form (a velocity change flips side or
// reaches the acceleration limit: the breakpoints of the scan's grid) the distance equation is
// one of four forms (jerk_forms.hpp, generated): a polynomial of degree 2 or 4 in the form's
// unknown, or P(X) + Q(X) r = 0 on the conic r^2 = S(X) where neither change reaches the limit
// (r the second change's peak; rationally parametrised, a polynomial of degree 6: see
// conicRoots). Each form's roots in its interval come from Bernstein subdivision
// (bernstein_roots.hpp), are polished by Newton steps, and are kept only when the phases they
// give are valid (durations >= 0, |vp| <= V) and reach the target when integrated. The unknowns are
// the peak accelerations, not the peak velocity, so a root next to a single-ramp change (where the
// time varies as the square root of vp) is exact.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "motion/bernstein_roots.hpp"
#include "motion/jerk_forms.hpp"
#include "motion/jerk_shapes.hpp"

namespace pickplace::jerk {
namespace {

enum class Form { UU, UH, HU, HH };

/// One interval of peak velocities [vlo, vhi] with one form, the sides of its two changes,
/// and its unknown's range [xlo, xhi].
struct Piece {
  Form form = Form::HH;
  double su = 1, sd = 1;
  double vlo = 0, vhi = 0, xlo = 0, xhi = 0;
  double ends[2] = {0, 0};  ///< the unknown at the breakpoints themselves (xlo, xhi: past them)
};

/// The pieces of [-V, V], ascending in vp (at most 7 from the 8 breakpoints).
int pieces(const Problem& P, std::array<Piece, 8>& out) {
  const double V = P.V, A = P.A, J = P.J;
  const double v0 = P.start.velocity, a0 = P.start.acceleration;
  const double v1 = P.target.velocity, a1 = P.target.acceleration;
  const double sat0 = (A * A - a0 * a0 / 2) / J, sat1 = (A * A - a1 * a1 / 2) / J;
  const double kink0 = a0 * std::abs(a0) / (2 * J), kink1 = a1 * std::abs(a1) / (2 * J);
  std::array<double, 8> b = {-V,        V,          v0 + kink0, v0 + sat0,
                             v0 - sat0, v1 - kink1, v1 - sat1,  v1 + sat1};
  for (double& x : b) x = std::clamp(x, -V, V);
  std::sort(b.begin(), b.end());
  int n = 0;
  for (size_t i = 0; i + 1 < b.size(); ++i) {
    const double lo = b[i], hi = b[i + 1];
    if (!(hi > lo)) continue;
    Piece& pc = out[static_cast<size_t>(n++)];
    const double vm = 0.5 * (lo + hi);
    // The sides and holds as velocityChange() decides them.
    pc.su = vm - v0 >= kink0 ? 1.0 : -1.0;
    pc.sd = v1 - vm >= kink1 ? 1.0 : -1.0;
    const bool hold_up = pc.su * (vm - v0) > sat0, hold_down = pc.sd * (v1 - vm) > sat1;
    pc.form = hold_up ? (hold_down ? Form::HH : Form::HU) : (hold_down ? Form::UH : Form::UU);
    pc.vlo = lo, pc.vhi = hi;
    auto unknown = [&](double vp) {
      switch (pc.form) {
        case Form::UU:
        case Form::UH:
          return std::sqrt(std::max(J * pc.su * (vp - v0) + a0 * a0 / 2, 0.0));
        case Form::HU:
          return std::sqrt(std::max(J * pc.sd * (v1 - vp) + a1 * a1 / 2, 0.0));
        case Form::HH:
          break;
      }
      return vp;
    };
    const double x1 = unknown(lo), x2 = unknown(hi);
    // A little past both ends, so that a root at a breakpoint is inside at least one piece.
    const double margin =
        1e-12 * (std::max(std::abs(x1), std::abs(x2)) + (pc.form == Form::HH ? V : A));
    pc.xlo = std::min(x1, x2) - margin, pc.xhi = std::max(x1, x2) + margin;
    pc.ends[0] = x1, pc.ends[1] = x2;
  }
  return n;
}

/// The form's equation at X: P(X) + Q(X) sqrt(S(X)) (Q = 0 but for UU), and its derivative.
struct Equation {
  std::array<double, 5> p{}, q{}, s{};
  int np = 0, nq = -1, ns = -1;
  double value(double x, double* derivative = nullptr) const {
    double v = detail::hornerEval(p.data(), np, x), d = 0;
    if (derivative) {
      for (int k = np; k >= 1; --k) d = d * x + k * p[static_cast<size_t>(k)];
    }
    if (nq >= 0) {
      const double S = std::max(detail::hornerEval(s.data(), ns, x), 0.0), r = std::sqrt(S);
      const double Q = detail::hornerEval(q.data(), nq, x);
      v += Q * r;
      if (derivative) {
        double dq = 0, ds = 0;
        for (int k = nq; k >= 1; --k) dq = dq * x + k * q[static_cast<size_t>(k)];
        for (int k = ns; k >= 1; --k) ds = ds * x + k * s[static_cast<size_t>(k)];
        d += dq * r + (r > 0 ? Q * ds / (2 * r) : 0.0);
      }
    }
    if (derivative) *derivative = d;
    return v;
  }
};

Equation equation(const Problem& P, const Piece& pc, bool stretch, double T) {
  const forms::FormInput in{P.start.velocity,
                            P.start.acceleration,
                            P.target.velocity,
                            P.target.acceleration,
                            P.A,
                            P.J,
                            pc.su,
                            pc.sd,
                            P.target.position - P.start.position,
                            T};
  Equation e;
  switch (pc.form) {
    case Form::UU:
      e.np = 3, e.nq = 2, e.ns = 2;
      (stretch ? forms::coeffsUUStretch : forms::coeffsUU)(in, e.p.data(), e.q.data(), e.s.data());
      break;
    case Form::UH:
      e.np = 4;
      (stretch ? forms::coeffsUHStretch : forms::coeffsUH)(in, e.p.data());
      break;
    case Form::HU:
      e.np = 4;
      (stretch ? forms::coeffsHUStretch : forms::coeffsHU)(in, e.p.data());
      break;
    case Form::HH:
      e.np = 2;
      (stretch ? forms::coeffsHHStretch : forms::coeffsHH)(in, e.p.data());
      break;
  }
  return e;
}

/// A root: the form's unknown x and, for UU, the second change's peak r = sqrt(S(x)).
struct Root {
  double x = 0, r = 0;
};

using Poly7 = std::array<double, 7>;  // degree <= 6

Poly7 times(const Poly7& a, int na, const Poly7& b, int nb) {
  Poly7 out{};
  for (int i = 0; i <= na; ++i)
    for (int j = 0; j <= nb && i + j <= 6; ++j)
      out[static_cast<size_t>(i + j)] += a[static_cast<size_t>(i)] * b[static_cast<size_t>(j)];
  return out;
}

/// Polishes a root of the polynomial c (degree n) by Newton steps kept while they improve (a
/// multiple root comes from the subdivision only to its resolution), within [lo, hi].
double polish(const double* c, int n, double x, double lo, double hi) {
  auto value = [&](double t, double& d) {
    double v = c[n];
    d = 0;
    for (int k = n - 1; k >= 0; --k) d = d * t + v, v = v * t + c[k];
    return v;
  };
  double d = 0, v = value(x, d);
  for (int it = 0; it < 20 && v != 0 && d != 0; ++it) {
    const double xn = std::clamp(x - v / d, lo, hi);
    if (xn == x) break;
    double dn = 0;
    const double vn = value(xn, dn);
    if (!(std::abs(vn) < std::abs(v))) break;
    x = xn, v = vn, d = dn;
  }
  return x;
}

/// UU's roots: P(x) + Q(x) r = 0 on the conic r^2 = s0 + s2 x^2 (s2 = +-1), rationally
/// parametrised so that no square root and no squaring is needed (squaring would merge the
/// root with that of P - Q r, a double root where r vanishes at a single-ramp kink): for
/// s2 = 1 u = x + r, x = (u^2 - s0) / 2u, r = (u^2 + s0) / 2u; for s2 = -1 (s0 = c^2)
/// u = r / (c + x), x = c (1 - u^2) / (1 + u^2), r = 2 c u / (1 + u^2). With x = X(u) / D(u)
/// and r = R(u) / D(u), D^3 (P + Q r) = sum p_k X^k D^(3-k) + R sum q_k X^k D^(2-k), degree 6.
int conicRoots(const Equation& e, const Piece& pc, std::array<Root, 8>& out) {
  const double s0 = e.s[0], s2 = e.s[2];
  if (s2 > 0 && std::abs(s0) <= 1e-300) {
    // r = |x| (equal velocities at both ends, no accelerations): P + Q x, a polynomial; the
    // parametrisation would degenerate (x = r = u / 2, a spurious triple root at u = 0).
    Poly7 h{};
    for (size_t k = 0; k < 4; ++k) h[k] += e.p[k];
    for (size_t k = 0; k < 3; ++k) h[k + 1] += e.q[k];
    std::array<double, 8> xs{};
    const double lo = std::max(pc.xlo, 0.0);
    const int count = detail::bernsteinRoots(h.data(), 3, lo, pc.xhi, xs.data(), 6);
    for (int i = 0; i < count; ++i) {
      const double x = polish(h.data(), 3, xs[static_cast<size_t>(i)], lo, pc.xhi);
      out[static_cast<size_t>(i)] = {x, x};
    }
    return count;
  }
  Poly7 X{}, D{}, R{};
  double c = 0;
  if (s2 > 0) {
    X[0] = -s0, X[2] = 1, D[1] = 2, R[0] = s0, R[2] = 1;
  } else {
    if (!(s0 > 0)) return 0;  // no real point of the circle
    c = std::sqrt(s0);
    X[0] = c, X[2] = -c, D[0] = 1, D[2] = 1, R[1] = 2 * c;
  }
  const int nd = s2 > 0 ? 1 : 2;
  auto toU = [&](double x) {
    const double r = std::sqrt(std::max(s0 + s2 * x * x, 0.0));
    return s2 > 0 ? x + r : r / std::max(c + x, std::numeric_limits<double>::min());
  };
  const double u1 = toU(pc.xlo), u2 = toU(pc.xhi);
  double ulo = std::min(u1, u2), uhi = std::max(u1, u2);
  const double margin = 1e-12 * (ulo + uhi);
  ulo -= margin, uhi += margin;
  if (s2 > 0) ulo = std::max(ulo, 0.5 * std::min(u1, u2));  // u > 0: D = 2u
  // Powers of X and D.
  std::array<Poly7, 4> Xk{}, Dk{};
  Xk[0][0] = 1, Dk[0][0] = 1;
  for (int k = 1; k <= 3; ++k) {
    Xk[static_cast<size_t>(k)] = times(Xk[static_cast<size_t>(k - 1)], 2 * (k - 1), X, 2);
    Dk[static_cast<size_t>(k)] = times(Dk[static_cast<size_t>(k - 1)], nd * (k - 1), D, nd);
  }
  Poly7 H{}, G{};
  for (int k = 0; k <= 3; ++k) {
    const Poly7 t =
        times(Xk[static_cast<size_t>(k)], 2 * k, Dk[static_cast<size_t>(3 - k)], nd * (3 - k));
    for (size_t i = 0; i < 7; ++i) H[i] += e.p[static_cast<size_t>(k)] * t[i];
  }
  for (int k = 0; k <= 2; ++k) {
    const Poly7 t =
        times(Xk[static_cast<size_t>(k)], 2 * k, Dk[static_cast<size_t>(2 - k)], nd * (2 - k));
    for (size_t i = 0; i < 7; ++i) G[i] += e.q[static_cast<size_t>(k)] * t[i];
  }
  const Poly7 RG = times(R, 2, G, 5);
  for (size_t i = 0; i < 7; ++i) H[i] += RG[i];
  std::array<double, 8> us{};
  const int count = detail::bernsteinRoots(H.data(), 6, ulo, uhi, us.data(), 6);
  for (int i = 0; i < count; ++i) {
    const double u = polish(H.data(), 6, us[static_cast<size_t>(i)], ulo, uhi);
    const double d = detail::hornerEval(D.data(), nd, u);
    out[static_cast<size_t>(i)] = {detail::hornerEval(X.data(), 2, u) / d,
                                   detail::hornerEval(R.data(), 2, u) / d};
  }
  return count;
}

/// Whether UU's P + Q r can come within `slack` of zero on the piece: bounds of P and Q
/// (Bernstein) and of r (monotone in x^2), before the polynomial of its roots is built.
bool mayVanish(const Equation& e, const Piece& pc, double slack) {
  const auto [pmin, pmax] = detail::polynomialBounds(e.p.data(), e.np, pc.xlo, pc.xhi);
  const auto [qmin, qmax] = detail::polynomialBounds(e.q.data(), e.nq, pc.xlo, pc.xhi);
  auto r = [&](double x) { return std::sqrt(std::max(e.s[0] + e.s[2] * x * x, 0.0)); };
  double rmin = std::min(r(pc.xlo), r(pc.xhi)), rmax = std::max(r(pc.xlo), r(pc.xhi));
  if (pc.xlo < 0 && pc.xhi > 0) rmin = std::min(rmin, r(0)), rmax = std::max(rmax, r(0));
  const double qr[4] = {qmin * rmin, qmin * rmax, qmax * rmin, qmax * rmax};
  const double lo = pmin + *std::min_element(qr, qr + 4);
  const double hi = pmax + *std::max_element(qr, qr + 4);
  return lo <= slack && hi >= -slack;
}

/// The roots of the form's equation in its piece (at most 8); an end of the piece counts
/// when the equation is within end_tol of zero there.
int roots(const Equation& e, const Piece& pc, double end_tol, std::array<Root, 8>& out) {
  int count = 0;
  if (e.nq >= 0) {
    if (!mayVanish(e, pc, end_tol)) return 0;
    count = conicRoots(e, pc, out);
  } else {
    std::array<double, 8> xs{};
    count = detail::bernsteinRoots(e.p.data(), e.np, pc.xlo, pc.xhi, xs.data(), 6);
    for (int i = 0; i < count; ++i)
      out[static_cast<size_t>(i)] = {
          polish(e.p.data(), e.np, xs[static_cast<size_t>(i)], pc.xlo, pc.xhi), 0};
  }
  // A root at a breakpoint of even multiplicity (no sign change), such as vp = 0 of a move
  // of zero distance between states at rest: the ends themselves when they solve it.
  for (double x : pc.ends)
    if (std::abs(e.value(x)) <= end_tol)
      out[static_cast<size_t>(count++)] = {
          x, e.nq >= 0 ? std::sqrt(std::max(detail::hornerEval(e.s.data(), e.ns, x), 0.0)) : 0};
  return count;
}

/// The phases of the shape of the piece's form at its unknown X, with a cruise `cruise`
/// between the two changes, and its peak velocity; false when a duration is negative past the
/// rounding of the margins.
bool phases(const Problem& P, const Piece& pc, const Root& root, double cruise, Candidate& c) {
  const double x = root.x;
  const double A = P.A, J = P.J, a0 = P.start.acceleration, a1 = P.target.acceleration;
  const double v0 = P.start.velocity, v1 = P.target.velocity;
  const double su = pc.su, sd = pc.sd;
  double vp = x, up = 0, down = 0;  // the peaks of the two changes when not held
  switch (pc.form) {
    case Form::UU:
    case Form::UH:
      up = x, vp = v0 + su * (x * x - a0 * a0 / 2) / J;
      if (pc.form == Form::UU) down = root.r;
      break;
    case Form::HU:
      down = x, vp = v1 - sd * (x * x - a1 * a1 / 2) / J;
      break;
    case Form::HH:
      break;
  }
  const bool hold_up = pc.form == Form::HU || pc.form == Form::HH;
  const bool hold_down = pc.form == Form::UH || pc.form == Form::HH;
  auto& r = c.ramps;
  if (hold_up) {
    r[0] = {(A - su * a0) / J, su * J};
    r[1] = {(su * (vp - v0) - (2 * A * A - a0 * a0) / (2 * J)) / A, 0};
    r[2] = {A / J, -su * J};
  } else {
    r[0] = {(up - su * a0) / J, su * J};
    r[1] = {0, 0};
    r[2] = {up / J, -su * J};
  }
  r[3] = {cruise, 0};
  if (hold_down) {
    r[4] = {A / J, sd * J};
    r[5] = {(sd * (v1 - vp) - (2 * A * A - a1 * a1) / (2 * J)) / A, 0};
    r[6] = {(A - sd * a1) / J, -sd * J};
  } else {
    r[4] = {down / J, sd * J};
    r[5] = {0, 0};
    r[6] = {(down - sd * a1) / J, -sd * J};
  }
  // The margins put a root at a breakpoint up to 1e-12 past it: a duration that small below
  // zero is the rounding of a phase that vanishes there.
  const double slack = 1e-9 * (A / J + std::abs(cruise));
  for (Ramp& k : r) {
    if (k.duration < -slack) return false;
    k.duration = std::max(k.duration, 0.0);
  }
  if (!(std::abs(vp) <= P.V * (1 + 1e-12))) return false;
  c.family = 0, c.x = vp, c.cruise = cruise, c.exact = true;
  c.time = 0;
  for (const Ramp& k : r) c.time += k.duration;
  return true;
}

/// Whether the phases reach the target: integrated, the end state within `tol` of it (the
/// position relative to the start: `tol` can be below the rounding of the positions).
bool reaches(const Problem& P, const Candidate& c, double tol) {
  double p = 0, v = P.start.velocity, a = P.start.acceleration;
  for (const Ramp& k : c.ramps) integrate(p, v, a, k.jerk, k.duration);
  return std::abs(p - (P.target.position - P.start.position)) <= tol &&
         std::abs(v - P.target.velocity) <= 1e-9 * P.V &&
         std::abs(a - P.target.acceleration) <= 1e-9 * P.A;
}

/// The tolerance of a root's end position [u]: 1e-11 of the distances the move involves.
double acceptTolerance(const Problem& P) {
  const double v0 = P.start.velocity, v1 = P.target.velocity;
  const double a0 = std::abs(P.start.acceleration), a1 = std::abs(P.target.acceleration);
  const double dp = std::abs(P.target.position - P.start.position);
  return 1e-11 * (dp + (v0 * v0 + v1 * v1) / P.A + (a0 * a0 * a0 + a1 * a1 * a1) / (P.J * P.J) +
                  std::numeric_limits<double>::min());
}

/// A cruise at vp = +-V (the shape through it, then the cruise that covers the rest).
bool cruiseCandidate(const Problem& P, double vp, Candidate& c) {
  Shape shape;
  const double cruise = P.cruiseThrough(vp, shape);
  if (!(cruise >= 0)) return false;
  for (int k = 0; k < 3; ++k) {
    c.ramps[static_cast<size_t>(k)] = shape.up.ramps[static_cast<size_t>(k)];
    c.ramps[static_cast<size_t>(k + 4)] = shape.down.ramps[static_cast<size_t>(k)];
  }
  c.ramps[3] = {cruise, 0};
  c.family = 0, c.x = vp, c.cruise = cruise, c.exact = true;
  c.time = shape.time() + cruise;
  return true;
}

}  // namespace

int closedCandidates(const Problem& P, std::array<Candidate, JerkProfile::kMaxCandidates>& out,
                     bool tail) {
  int n = 0;
  auto add = [&](const Candidate& c) {
    if (n < JerkProfile::kMaxCandidates) out[static_cast<size_t>(n++)] = c;
  };
  Candidate c;
  for (double vp : {P.V, -P.V})
    if (cruiseCandidate(P, vp, c)) add(c);
  std::array<Piece, 8> pcs{};
  const int np = pieces(P, pcs);
  const double tol = acceptTolerance(P);
  std::array<Root, 8> xs{};
  for (int i = 0; i < np; ++i) {
    const Piece& pc = pcs[static_cast<size_t>(i)];
    const Equation e = equation(P, pc, false, 0);
    const int nr = roots(e, pc, 1e-3 * tol, xs);
    for (int k = 0; k < nr; ++k)
      if (phases(P, pc, xs[static_cast<size_t>(k)], 0, c) && reaches(P, c, tol)) add(c);
  }
  std::sort(out.begin(), out.begin() + n,
            [](const Candidate& a, const Candidate& b) { return a.time < b.time; });
  // A root at a breakpoint is found in both pieces: once.
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (m > 0 && out[k].time - out[static_cast<size_t>(m - 1)].time <= 1e-13 * out[k].time)
      continue;
    out[static_cast<size_t>(m++)] = out[k];
  }
  n = m;
  if (!tail || (P.start.acceleration == 0 && P.target.acceleration == 0)) return n;
  Candidate best{0, 0, 0, n > 0 ? out[0].time : std::numeric_limits<double>::infinity()};
  scanTail(P, best);
  return prependTail(out, n, best);
}

bool closedStretch(const Problem& P, double T, Candidate& out) {
  std::array<Piece, 8> pcs{};
  const int np = pieces(P, pcs);
  const double tol = acceptTolerance(P);
  std::array<Root, 8> xs{};
  Candidate c;
  bool found = false;
  for (int i = 0; i < np && !found; ++i) {  // ascending in vp: the first piece with one wins
    const Piece& pc = pcs[static_cast<size_t>(i)];
    const Equation e = equation(P, pc, true, T);
    const int nr = roots(e, pc, 1e-3 * tol, xs);
    for (int k = 0; k < nr; ++k) {
      if (!phases(P, pc, xs[static_cast<size_t>(k)], 0, c)) continue;
      const double cruise = T - c.time;  // the time without a cruise
      if (cruise < -1e-12 * T) continue;
      if (!phases(P, pc, xs[static_cast<size_t>(k)], std::max(cruise, 0.0), c) ||
          !reaches(P, c, tol))
        continue;
      if (!found || c.x < out.x) out = c;
      found = true;
    }
  }
  return found;
}

}  // namespace pickplace::jerk
