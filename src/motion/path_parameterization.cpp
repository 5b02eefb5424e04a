// Time-optimal path parameterisation by reachability analysis (TOPP-RA). See
// include/pickplace/motion/path_parameterization.hpp.
//
// Per interval i (grid points i and i + 1, length D), the unknowns are u = sddot over the
// interval and x = sdot^2 at point i; x at point i + 1 is x + 2 D u. Every limit of both points
// is a half-plane in (u, x), and so is the next controllable set. The backward pass projects
// that polygon onto x (xRangeOf: exact, a few passes over the ~30 half-planes); the forward pass,
// with x known, only needs the range of u.
#include "pickplace/motion/path_parameterization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motion/hermite.hpp"

namespace pickplace {

// --- the 2-variable linear program ------------------------------------------------------------

namespace {

/// The bounds of x from the half-planes without u; empty when one of those holds for no x.
Interval xOnlyRange(std::span<const HalfPlane> planes) {
  Interval x{-INFINITY, INFINITY};
  for (const HalfPlane& p : planes) {
    if (p.a != 0) continue;
    if (p.b > 0) {
      x.hi = std::min(x.hi, p.c / p.b);
    } else if (p.b < 0) {
      x.lo = std::max(x.lo, p.c / p.b);
    } else if (p.c < 0) {
      return {INFINITY, -INFINITY};
    }
  }
  return x;
}

/// The pair of a lower bound of u (l: a_l < 0, u >= (c_l - b_l x) / a_l) and an upper bound
/// (h: a_h > 0, u <= (c_h - b_h x) / a_h) holds for some u iff D x >= R, with D = a_l b_h -
/// a_h b_l and R = a_l c_h - a_h c_l (multiplied out: no division before the last).
struct PairBound {
  double D, R;
};
PairBound pairBound(const HalfPlane& l, const HalfPlane& h) {
  return {l.a * h.b - h.a * l.b, l.a * h.c - h.a * l.c};
}

/// Fourier-Motzkin: every pair of a lower and an upper bound of u bounds x. The reference, and
/// the fallback of xRangeOf.
Interval xRangeByPairs(std::span<const HalfPlane> planes) {
  Interval x = xOnlyRange(planes);
  if (x.empty()) return x;
  for (const HalfPlane& l : planes) {
    if (!(l.a < 0)) continue;
    for (const HalfPlane& h : planes) {
      if (!(h.a > 0)) continue;
      const PairBound p = pairBound(l, h);
      if (p.D > 0) {
        x.lo = std::max(x.lo, p.R / p.D);
      } else if (p.D < 0) {
        x.hi = std::min(x.hi, p.R / p.D);
      } else if (p.R > 0) {  // parallel and apart: no u for any x
        return {INFINITY, -INFINITY};
      }
    }
  }
  return x;
}

/// At x: whether some u satisfies every half-plane, and if not the tightest lower and upper
/// bound of u (indices into planes).
bool uExistsAt(std::span<const HalfPlane> planes, double x, size_t& lower, size_t& upper) {
  double L = -INFINITY, U = INFINITY;
  for (size_t i = 0; i < planes.size(); ++i) {
    const HalfPlane& p = planes[i];
    if (p.a > 0) {
      const double v = (p.c - p.b * x) / p.a;
      if (v < U) U = v, upper = i;
    } else if (p.a < 0) {
      const double v = (p.c - p.b * x) / p.a;
      if (v > L) L = v, lower = i;
    }
  }
  return L <= U;
}

/// One end of the range, from the x-only bound `start` inwards (direction +1 from the lower
/// end, -1 from the upper): at x, the tightest pair of bounds of u that do not meet is a valid
/// bound of x (every feasible x keeps every pair), so x moves to it, until u exists: the exact
/// end (the range is convex). A pair that would move x outwards means no x works. NaN when the
/// iteration does not settle (left to the pairs).
double walkToFeasible(std::span<const HalfPlane> planes, double start, double other_end,
                      int direction, bool& empty) {
  double x = start;
  for (size_t it = 0; it < planes.size() + 8; ++it) {
    size_t l = 0, h = 0;
    if (uExistsAt(planes, x, l, h)) return x;
    const PairBound p = pairBound(planes[l], planes[h]);
    // The pair is D x >= R, violated at x: a bound on x's far side only if D points that way.
    if (direction > 0 ? !(p.D > 0) : !(p.D < 0)) {
      empty = true;
      return x;
    }
    const double next = p.R / p.D;
    if (direction > 0 ? !(next > x) : !(next < x)) return x;  // rounding: x is the bound
    x = next;
    if (direction > 0 ? x > other_end : x < other_end) {
      empty = true;
      return x;
    }
  }
  return NAN;
}

}  // namespace

Interval xRangeOf(std::span<const HalfPlane> planes) {
  const Interval bounds = xOnlyRange(planes);
  if (bounds.empty()) return bounds;
  if (!std::isfinite(bounds.lo) || !std::isfinite(bounds.hi)) return xRangeByPairs(planes);
  bool empty = false;
  const double hi = walkToFeasible(planes, bounds.hi, bounds.lo, -1, empty);
  if (empty) return {INFINITY, -INFINITY};
  const double lo = walkToFeasible(planes, bounds.lo, bounds.hi, +1, empty);
  if (empty) return {INFINITY, -INFINITY};
  if (std::isnan(hi) || std::isnan(lo)) return xRangeByPairs(planes);
  return {lo, hi};
}

Interval uRangeAt(std::span<const HalfPlane> planes, double x) {
  Interval u{-INFINITY, INFINITY};
  for (const HalfPlane& p : planes) {
    const double rhs = p.c - p.b * x;
    if (p.a > 0) {
      u.hi = std::min(u.hi, rhs / p.a);
    } else if (p.a < 0) {
      u.lo = std::max(u.lo, rhs / p.a);
    } else if (rhs < -1e-12 * (std::abs(p.c) + std::abs(p.b * x))) {
      // A bound of x alone, violated beyond rounding (x at that bound, as xRangeOf returns
      // it, is inside).
      return {INFINITY, -INFINITY};
    }
  }
  return u;
}

// --- bindings ------------------------------------------------------------------------------------

std::string PathBinding::label() const {
  switch (kind) {
    case Kind::JointVelocity:
      return fmt::format("joint {} velocity", joint + 1);
    case Kind::JointAcceleration:
      return fmt::format("joint {} acceleration", joint + 1);
    case Kind::PathVelocity:
      return "path velocity";
    case Kind::PathAcceleration:
      return "path acceleration";
    case Kind::Cap:
      return "speed cap";
    case Kind::Boundary:
      return "boundary";
    case Kind::None:
      break;
  }
  return "none";
}

std::vector<PathBindingSpan> PathTiming::bindingSpans() const {
  std::vector<PathBindingSpan> spans;
  for (size_t i = 0; i < binding_.size(); ++i) {
    if (!spans.empty() && spans.back().binding == binding_[i]) {
      spans.back().s_to = path_.s[i];
    } else {
      spans.push_back({path_.s[i], path_.s[i], binding_[i]});
    }
  }
  return spans;
}

namespace {

constexpr double kBindingTolerance = 1e-6;  ///< of a limit: "binds"

/// The half-planes of interval i: the limits of points i and i + 1 in (u, x = x_i), and the
/// controllable set `next` of point i + 1.
void intervalPlanes(const GridPath& p, const PathLimits& L, const std::vector<double>& x_cap,
                    size_t i, Interval next, std::vector<HalfPlane>& out) {
  out.clear();
  const double D = p.s[i + 1] - p.s[i];
  const auto add = [&](double a, double b, double c) {
    if (std::isfinite(c)) out.push_back({a, b, c});
  };
  // Point i: x itself.
  add(0, 1, x_cap[i]);
  add(0, -1, 0);
  // Point i + 1: x + 2 D u.
  add(2 * D, 1, x_cap[i + 1]);
  add(-2 * D, -1, 0);
  add(2 * D, 1, next.hi);
  add(-2 * D, -1, -next.lo);
  add(1, 0, L.max_path_acceleration);
  add(-1, 0, L.max_path_acceleration);
  for (int j = 0; j < kDof; ++j) {
    const double A = L.max_acceleration[j];
    // q'_j u + q''_j x at point i, and q'_j u + q''_j (x + 2 D u) at point i + 1.
    const double a0 = p.dq[i][j], b0 = p.ddq[i][j];
    const double a1 = p.dq[i + 1][j] + 2 * D * p.ddq[i + 1][j], b1 = p.ddq[i + 1][j];
    add(a0, b0, A);
    add(-a0, -b0, A);
    add(a1, b1, A);
    add(-a1, -b1, A);
  }
}

Result<void> checkInput(const GridPath& p, const PathLimits& L) {
  const size_t n = p.s.size();
  if (n < 2) return fail("path parameterisation: the path needs at least 2 grid points");
  if (p.q.size() != n || p.dq.size() != n || p.ddq.size() != n)
    return fail(fmt::format(
        "path parameterisation: {} grid points but {} q, {} dq/ds and {} d2q/ds2 vectors", n,
        p.q.size(), p.dq.size(), p.ddq.size()));
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.s[i]) || (i > 0 && !(p.s[i] > p.s[i - 1])))
      return fail(fmt::format(
          "path parameterisation: s must be finite and strictly increasing (grid point {}: {})", i,
          p.s[i]));
    if (!p.q[i].allFinite() || !p.dq[i].allFinite() || !p.ddq[i].allFinite())
      return fail(
          fmt::format("path parameterisation: grid point {} (s = {}) is not finite", i, p.s[i]));
  }
  for (int j = 0; j < kDof; ++j)
    if (!(L.max_velocity[j] > 0) || !(L.max_acceleration[j] > 0))
      return fail(
          fmt::format("path parameterisation: joint {}'s velocity and acceleration "
                      "limits must be > 0 (got {} rad/s, {} rad/s^2)",
                      j + 1, L.max_velocity[j], L.max_acceleration[j]));
  if (!(L.max_path_velocity > 0) || !(L.max_path_acceleration > 0))
    return fail("path parameterisation: the path velocity and acceleration limits must be > 0");
  if (!L.max_x.empty() && L.max_x.size() != n)
    return fail(fmt::format("path parameterisation: max_x has {} values for {} grid points",
                            L.max_x.size(), n));
  for (double c : L.max_x)
    if (!(c >= 0)) return fail("path parameterisation: max_x must be >= 0");
  if (!(L.start_rate >= 0) || !(L.end_rate >= 0) || !std::isfinite(L.start_rate) ||
      !std::isfinite(L.end_rate))
    return fail("path parameterisation: the start and end rates must be finite and >= 0");
  return {};
}

/// The largest x at each grid point its velocity limits and the cap allow.
std::vector<double> velocityCaps(const GridPath& p, const PathLimits& L) {
  const size_t n = p.s.size();
  std::vector<double> cap(n);
  for (size_t i = 0; i < n; ++i) {
    double x = L.max_path_velocity * L.max_path_velocity;
    for (int j = 0; j < kDof; ++j) {
      const double d = std::abs(p.dq[i][j]);
      if (d > 0) x = std::min(x, (L.max_velocity[j] / d) * (L.max_velocity[j] / d));
    }
    if (!L.max_x.empty()) x = std::min(x, L.max_x[i]);
    cap[i] = x;
  }
  return cap;
}

/// The limit nearest to binding at grid point i, at its x under the path acceleration of the
/// interval leaving it (u_out) and the one arriving (u_in): accelerating, a limit binds at the
/// start of an interval; braking into the controllable set, at its end.
PathBinding bindingAt(const GridPath& p, const PathLimits& L, size_t i, double x, double u_in,
                      double u_out) {
  PathBinding best;
  double worst = 1 - kBindingTolerance;
  const auto consider = [&](double ratio, PathBinding::Kind kind, int joint) {
    if (ratio >= worst) worst = ratio, best = {kind, joint};
  };
  const double r = std::sqrt(x);
  consider(r / L.max_path_velocity, PathBinding::Kind::PathVelocity, -1);
  for (double u : {u_out, u_in}) {
    consider(std::abs(u) / L.max_path_acceleration, PathBinding::Kind::PathAcceleration, -1);
    for (int j = 0; j < kDof; ++j)
      consider(std::abs(p.dq[i][j] * u + p.ddq[i][j] * x) / L.max_acceleration[j],
               PathBinding::Kind::JointAcceleration, j);
  }
  for (int j = 0; j < kDof; ++j)
    consider(std::abs(p.dq[i][j]) * r / L.max_velocity[j], PathBinding::Kind::JointVelocity, j);
  if (!L.max_x.empty() && L.max_x[i] > 0 && best.kind == PathBinding::Kind::None)
    consider(x / L.max_x[i], PathBinding::Kind::Cap, -1);
  if (best.kind == PathBinding::Kind::None && (i == 0 || i + 1 == p.s.size()))
    best = {PathBinding::Kind::Boundary, -1};
  return best;
}

}  // namespace

Result<PathTiming> parameterizePath(const GridPath& path, const PathLimits& L) {
  PICKPLACE_CHECK(checkInput(path, L));
  const size_t n = path.s.size();
  const std::vector<double> cap = velocityCaps(path, L);
  const auto where = [&](size_t i) {
    return fmt::format("s = {:.6g} (grid point {} of {})", path.s[i], i, n);
  };

  // Backward pass: the controllable sets.
  std::vector<Interval> K(n);
  const double x_end = L.end_rate * L.end_rate;
  if (x_end > cap[n - 1] * (1 + 1e-12))
    return fail(ErrorKind::Limit,
                fmt::format("path parameterisation: the end rate {} is over the limits at {}",
                            L.end_rate, where(n - 1)));
  K[n - 1] = {x_end, x_end};
  std::vector<HalfPlane> planes;
  planes.reserve(4 * kDof + 8);
  for (size_t i = n - 1; i-- > 0;) {
    intervalPlanes(path, L, cap, i, K[i + 1], planes);
    Interval k = xRangeOf(planes);
    k.lo = std::max(k.lo, 0.0);
    if (k.empty())
      return fail(ErrorKind::Limit,
                  fmt::format("path parameterisation: the limits cannot take the path from {} "
                              "to its end",
                              where(i)));
    K[i] = k;
  }

  // Forward pass: the largest u that stays controllable.
  PathTiming out;
  out.path_ = path;
  std::vector<double> x(n);
  x[0] = L.start_rate * L.start_rate;
  const double slack0 = 1e-12 * std::max(1.0, K[0].hi);
  if (x[0] > K[0].hi + slack0 || x[0] < K[0].lo - slack0)
    return fail(ErrorKind::Limit,
                fmt::format("path parameterisation: from the start rate {} the path cannot be "
                            "followed to its end within the limits (sdot^2 must be in [{:.6g}, "
                            "{:.6g}] at s = {:.6g})",
                            L.start_rate, K[0].lo, K[0].hi, path.s[0]));
  x[0] = std::clamp(x[0], K[0].lo, K[0].hi);
  out.u_.resize(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double D = path.s[i + 1] - path.s[i];
    intervalPlanes(path, L, cap, i, K[i + 1], planes);
    const Interval u = uRangeAt(planes, x[i]);
    // x[i] is in K[i] up to rounding, so the range is not empty up to rounding: the largest u
    // kept, the next x clamped into its controllable set.
    if (!std::isfinite(u.hi))
      return fail(ErrorKind::Limit,
                  fmt::format("path parameterisation: no limit bounds the path acceleration at "
                              "{}",
                              where(i)));
    x[i + 1] = std::clamp(x[i] + 2 * D * u.hi, K[i + 1].lo, K[i + 1].hi);
    out.u_[i] = (x[i + 1] - x[i]) / (2 * D);
  }

  out.t_.assign(n, 0.0);
  out.rate_.resize(n);
  for (size_t i = 0; i < n; ++i) out.rate_[i] = std::sqrt(x[i]);
  for (size_t i = 1; i < n; ++i) {
    const double r_sum = out.rate_[i - 1] + out.rate_[i];
    if (!(r_sum > 0))
      return fail(ErrorKind::Limit,
                  fmt::format("path parameterisation: the limits allow no motion at {}", where(i)));
    out.t_[i] = out.t_[i - 1] + 2 * (path.s[i] - path.s[i - 1]) / r_sum;
  }
  out.binding_.resize(n);
  for (size_t i = 0; i < n; ++i)
    out.binding_[i] =
        bindingAt(path, L, i, x[i], out.u_[i == 0 ? 0 : i - 1], out.u_[std::min(i, n - 2)]);
  return out;
}

// --- the sampler ---------------------------------------------------------------------------------

namespace {
/// The interval of t: k with t_k <= t < t_{k+1}, clamped to the intervals.
size_t intervalOf(const std::vector<double>& t, double time) {
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  const size_t k = static_cast<size_t>(std::distance(t.begin(), it));
  return std::clamp<size_t>(k, 1, t.size() - 1) - 1;
}
}  // namespace

ProfileState PathTiming::pathAt(double t) const {
  if (!(t > 0)) return {path_.s.front(), t_.empty() ? 0 : rate_.front(), 0, 0};
  if (t >= duration()) return {path_.s.back(), rate_.back(), 0, 0};
  const size_t k = intervalOf(t_, t);
  const double tau = t - t_[k];
  ProfileState s;
  s.position =
      std::clamp(path_.s[k] + rate_[k] * tau + 0.5 * u_[k] * tau * tau, path_.s[k], path_.s[k + 1]);
  s.velocity = std::max(0.0, rate_[k] + u_[k] * tau);
  s.acceleration = u_[k];
  return s;
}

JointState PathTiming::at(double t) const {
  JointState out;
  const size_t n = path_.s.size();
  if (!(t > 0) || t >= duration()) {
    const size_t i = t > 0 ? n - 1 : 0;
    const double r = rate_[i];
    out.q = path_.q[i];
    out.qd = path_.dq[i] * r;
    out.qdd = path_.ddq[i] * r * r;
    return out;
  }
  const size_t k = intervalOf(t_, t);
  const ProfileState s = pathAt(t);
  const double h = path_.s[k + 1] - path_.s[k];
  const double w = std::clamp((s.position - path_.s[k]) / h, 0.0, 1.0);
  const detail::Hermite H =
      detail::hermite(w, path_.q[k], path_.dq[k] * h, path_.ddq[k] * h * h, path_.q[k + 1],
                      path_.dq[k + 1] * h, path_.ddq[k + 1] * h * h);
  const JointVector q1 = H.dp / h, q2 = H.ddp / (h * h), q3 = H.dddp / (h * h * h);
  const double v = s.velocity, a = s.acceleration;
  out.q = H.p;
  out.qd = q1 * v;
  out.qdd = q1 * a + q2 * v * v;
  out.qddd = 3 * q2 * v * a + q3 * v * v * v;
  return out;
}

}  // namespace pickplace
