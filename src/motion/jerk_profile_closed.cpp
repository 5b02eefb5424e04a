// The peak-velocity shape of JerkProfile (jerk_shapes.hpp) in closed form: the minimum-time
// roots of its distance equation and the fixed-duration stretch, per form.
//
// Between the peak velocities where the shape changes form (a velocity change flips side or
// reaches the acceleration limit: the breakpoints of the scan's grid) the distance equation is
// one of four forms (jerk_forms.hpp, generated): a polynomial of degree 2 or 4 in the form's
// unknown, or P(X) + Q(X) sqrt(S(X)) = 0 where neither change reaches the limit (degree 6 after
// squaring, P^2 - Q^2 S = 0). Each form's roots in its interval come from Bernstein
// subdivision (bernstein_roots.hpp), are polished by Newton steps on the unsquared equation,
// and are kept only when the phases they give are valid (durations >= 0) and reach the target
// when integrated. The unknowns are the peak accelerations, not the peak velocity, so a root
// next to a single-ramp change (where the time varies as the square root of vp) is exact.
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

/// The roots of the form's equation in its piece, polished (at most 8); an end of the piece
/// counts when the equation is within end_tol of zero there.
int roots(const Equation& e, const Piece& pc, double end_tol, std::array<double, 8>& out) {
  std::array<double, 7> f{};  // the polynomial whose roots include the equation's
  int n = e.np;
  std::copy(e.p.begin(), e.p.begin() + e.np + 1, f.begin());
  if (e.nq >= 0) {  // P^2 - Q^2 S
    f.fill(0);
    for (int i = 0; i <= e.np; ++i)
      for (int j = 0; j <= e.np; ++j)
        f[static_cast<size_t>(i + j)] += e.p[static_cast<size_t>(i)] * e.p[static_cast<size_t>(j)];
    std::array<double, 5> q2{};
    for (int i = 0; i <= e.nq; ++i)
      for (int j = 0; j <= e.nq; ++j)
        q2[static_cast<size_t>(i + j)] += e.q[static_cast<size_t>(i)] * e.q[static_cast<size_t>(j)];
    for (int i = 0; i <= 2 * e.nq; ++i)
      for (int j = 0; j <= e.ns; ++j)
        f[static_cast<size_t>(i + j)] -= q2[static_cast<size_t>(i)] * e.s[static_cast<size_t>(j)];
    n = std::max(2 * e.np, 2 * e.nq + e.ns);
  }
  int count = detail::bernsteinRoots(f.data(), n, pc.xlo, pc.xhi, out.data(), 6);
  // A root at a breakpoint of even multiplicity (no sign change), such as vp = 0 of a move
  // of zero distance between states at rest: the ends themselves when they solve it.
  for (double x : pc.ends)
    if (std::abs(e.value(x)) <= end_tol) out[static_cast<size_t>(count++)] = x;
  // Newton steps on the unsquared equation, kept only while they improve (a multiple root
  // comes from the subdivision only to its resolution).
  for (int i = 0; i < count; ++i) {
    double x = out[static_cast<size_t>(i)], d = 0, v = e.value(x, &d);
    for (int it = 0; it < 20 && v != 0 && d != 0; ++it) {
      const double xn = std::clamp(x - v / d, pc.xlo, pc.xhi);
      if (xn == x) break;
      double dn = 0;
      const double vn = e.value(xn, &dn);
      if (!(std::abs(vn) < std::abs(v))) break;
      x = xn, v = vn, d = dn;
    }
    out[static_cast<size_t>(i)] = x;
  }
  return count;
}

/// The phases of the shape of the piece's form at its unknown X, with a cruise `cruise`
/// between the two changes, and its peak velocity; false when a duration is negative past the
/// rounding of the margins.
bool phases(const Problem& P, const Piece& pc, const Equation& e, double x, double cruise,
            Candidate& c) {
  const double A = P.A, J = P.J, a0 = P.start.acceleration, a1 = P.target.acceleration;
  const double v0 = P.start.velocity, v1 = P.target.velocity;
  const double su = pc.su, sd = pc.sd;
  double vp = x, up = 0, down = 0;  // the peaks of the two changes when not held
  switch (pc.form) {
    case Form::UU:
    case Form::UH:
      up = x, vp = v0 + su * (x * x - a0 * a0 / 2) / J;
      if (pc.form == Form::UU)
        down = std::sqrt(std::max(detail::hornerEval(e.s.data(), e.ns, x), 0.0));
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
  const double dp = P.target.position - P.start.position;
  Shape shape;
  P.shape(vp, shape);
  const double cruise = (dp - shape.distance()) / vp;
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

int closedCandidates(const Problem& P, std::array<Candidate, JerkProfile::kMaxCandidates>& out) {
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
  std::array<double, 8> xs{};
  for (int i = 0; i < np; ++i) {
    const Piece& pc = pcs[static_cast<size_t>(i)];
    const Equation e = equation(P, pc, false, 0);
    const int nr = roots(e, pc, 1e-5 * tol, xs);
    for (int k = 0; k < nr; ++k)
      if (phases(P, pc, e, xs[static_cast<size_t>(k)], 0, c) && reaches(P, c, tol)) add(c);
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
  if (P.start.acceleration == 0 && P.target.acceleration == 0) return n;
  Candidate best{0, 0, 0, n > 0 ? out[0].time : std::numeric_limits<double>::infinity()};
  scanTail(P, best);
  return prependTail(out, n, best);
}

bool closedStretch(const Problem& P, double T, Candidate& out) {
  std::array<Piece, 8> pcs{};
  const int np = pieces(P, pcs);
  const double tol = acceptTolerance(P);
  std::array<double, 8> xs{};
  Candidate c;
  bool found = false;
  for (int i = 0; i < np && !found; ++i) {  // ascending in vp: the first piece with one wins
    const Piece& pc = pcs[static_cast<size_t>(i)];
    const Equation e = equation(P, pc, true, T);
    const int nr = roots(e, pc, 1e-5 * tol, xs);
    for (int k = 0; k < nr; ++k) {
      if (!phases(P, pc, e, xs[static_cast<size_t>(k)], 0, c)) continue;
      const double cruise = T - c.time;  // the time without a cruise
      if (cruise < -1e-12 * T) continue;
      if (!phases(P, pc, e, xs[static_cast<size_t>(k)], std::max(cruise, 0.0), c) ||
          !reaches(P, c, tol))
        continue;
      if (!found || c.x < out.x) out = c;
      found = true;
    }
  }
  return found;
}

}  // namespace pickplace::jerk
