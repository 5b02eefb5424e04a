// Time-optimal path parameterisation by reachability analysis (TOPP-RA). See
// include/pickplace/motion/path_parameterization.hpp.
//
// Per interval i (grid points i and i + 1, length D), the unknowns are u = sddot over the
// interval and x = sdot^2 at point i; x at point i + 1 is x + 2 D u. Every limit of both points
// is a half-plane in (u, x), and so is the next controllable set. The backward pass projects
// that polygon onto x (xRangeOf); the forward pass, with x known, only needs the range of u.
#include "pickplace/motion/path_parameterization.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "motion/hermite.hpp"

namespace pickplace {

// --- the 2-variable linear program ------------------------------------------------------------

Interval xRangeOf(std::span<const HalfPlane> planes) {
  Interval x{-INFINITY, INFINITY};
  // u's lower bounds (a < 0) against its upper bounds (a > 0): l: a_l u + b_l x <= c_l gives
  // u >= (c_l - b_l x) / a_l, u: u <= (c_u - b_u x) / a_u; both hold for some u iff
  // (a_l b_u - a_u b_l) x >= a_l c_u - a_u c_l (multiplied out: no division before the last).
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
  for (const HalfPlane& l : planes) {
    if (!(l.a < 0)) continue;
    for (const HalfPlane& u : planes) {
      if (!(u.a > 0)) continue;
      const double D = l.a * u.b - u.a * l.b;
      const double R = l.a * u.c - u.a * l.c;
      if (D > 0) {
        x.lo = std::max(x.lo, R / D);
      } else if (D < 0) {
        x.hi = std::min(x.hi, R / D);
      } else if (R > 0) {  // parallel and apart: no u for any x
        return {INFINITY, -INFINITY};
      }
    }
  }
  return x;
}

Interval uRangeAt(std::span<const HalfPlane> planes, double x) {
  Interval u{-INFINITY, INFINITY};
  for (const HalfPlane& p : planes) {
    const double rhs = p.c - p.b * x;
    if (p.a > 0) {
      u.hi = std::min(u.hi, rhs / p.a);
    } else if (p.a < 0) {
      u.lo = std::max(u.lo, rhs / p.a);
    } else if (rhs < 0) {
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

PathBinding bindingAt(const GridPath& p, const PathLimits& L, size_t i, double x, double u) {
  PathBinding best;
  double worst = 1 - kBindingTolerance;
  const auto consider = [&](double ratio, PathBinding::Kind kind, int joint) {
    if (ratio >= worst) worst = ratio, best = {kind, joint};
  };
  const double r = std::sqrt(x);
  consider(r / L.max_path_velocity, PathBinding::Kind::PathVelocity, -1);
  consider(std::abs(u) / L.max_path_acceleration, PathBinding::Kind::PathAcceleration, -1);
  for (int j = 0; j < kDof; ++j) {
    consider(std::abs(p.dq[i][j]) * r / L.max_velocity[j], PathBinding::Kind::JointVelocity, j);
    consider(std::abs(p.dq[i][j] * u + p.ddq[i][j] * x) / L.max_acceleration[j],
             PathBinding::Kind::JointAcceleration, j);
  }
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
    out.binding_[i] = bindingAt(path, L, i, x[i], out.u_[std::min(i, n - 2)]);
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
