// The sampled scan of JerkProfile's distance equations: the implementation before the closed
// form (jerk_profile.cpp), kept as its reference for the tests (JerkProfile::minimumTimeByScan,
// withDurationByScan). Same shapes (jerk_shapes.hpp), roots found on grids:
// * peak velocity: candidates are the cruises at +-v_max and every root of
//   distance(vp) = target - start without a cruise, found on a grid through the peak
//   velocities where the shape changes form, refined by regula falsi;
// * bang-bang: one parameter, the acceleration at the last switch, scanned through the values
//   where the shape changes form.
// A longer duration T needs a root of distance(vp) + vp (T - time(vp)) = target - start with
// time(vp) <= T.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "motion/jerk_shapes.hpp"
#include "pickplace/motion/jerk_profile.hpp"
#include "pickplace/motion/profiles.hpp"

namespace pickplace {
namespace jerk {
namespace {

/// A root of the distance equation that the bracket could only put at a kink (|f| there over
/// the tolerance): the overshoot q that solves it (secant steps from q = 0), or -1 when there
/// is none on that side.
double polishAtKink(const Problem& P, double vp, int kink, double dp, double ftol) {
  Shape s;
  auto F = [&](double q) {
    kinkShape(P, vp, kink, q, s);
    return s.distance() - dp;
  };
  double q0 = 0, f0 = F(0);
  double q1 = 1e-9 * P.A, f1 = F(q1);
  for (int it = 0; it < 30; ++it) {
    if (std::abs(f1) <= ftol) return q1;
    if (f1 == f0) return -1;
    const double q2 = std::clamp(q1 - f1 * (q1 - q0) / (f1 - f0), 0.0, P.A);
    q0 = q1, f0 = f1;
    q1 = q2, f1 = F(q1);
  }
  return std::abs(f1) <= 100 * ftol && q1 > 0 ? q1 : -1;
}

/// A root of f in [lo, hi] where f(lo) and f(hi) have opposite signs (or one is zero):
/// regula falsi with the Illinois modification, stopping at |f| <= ftol or a bracket of a few
/// ulps.
template <class F>
double findRoot(F&& f, double lo, double flo, double hi, double fhi, double ftol) {
  // An end that already solves it wins: the root is often exactly a grid point (a velocity
  // change that is a single ramp), where the time is most sensitive to vp.
  if (std::abs(flo) <= ftol && std::abs(flo) <= std::abs(fhi)) return lo;
  if (std::abs(fhi) <= ftol) return hi;
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    double x = (lo * fhi - hi * flo) / (fhi - flo);
    const double width = std::abs(hi - lo);
    if (!(x > std::min(lo, hi) && x < std::max(lo, hi))) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (std::abs(fx) <= ftol || width <= 4e-16 * std::max(std::abs(lo), std::abs(hi))) return x;
    if ((fx < 0) == (flo < 0)) {
      lo = x, flo = fx;
      if (side == -1) fhi /= 2;
      side = -1;
    } else {
      hi = x, fhi = fx;
      if (side == 1) flo /= 2;
      side = 1;
    }
  }
  return std::abs(flo) < std::abs(fhi) ? lo : hi;
}

/// The peak velocities where the shape changes form (a velocity change flips side or reaches
/// the acceleration limit), within [-V, V], each gap split in kSplit: the scan grid for the
/// roots of the distance equations. Between grid points the equations are smooth.
struct Grid {
  static constexpr int kSplit = 3;
  std::array<double, JerkScan::kMaxPoints> x{};  // 9 kSplit + 1 here, at most 29 for the tail
  int count = 0;
};

void scanGrid(const Problem& P, Grid& g) {
  const double V = P.V, A = P.A, J = P.J;
  const double v0 = P.start.velocity, a0 = P.start.acceleration;
  const double v1 = P.target.velocity, a1 = P.target.acceleration;
  const double sat0 = (A * A - a0 * a0 / 2) / J, sat1 = (A * A - a1 * a1 / 2) / J;
  std::array<double, 10> b = {-V,
                              V,
                              0,
                              v0 + a0 * std::abs(a0) / (2 * J),
                              v0 + sat0,
                              v0 - sat0,
                              v1 - a1 * std::abs(a1) / (2 * J),
                              v1 - sat1,
                              v1 + sat1,
                              0};
  for (double& x : b) x = std::clamp(x, -V, V);
  std::sort(b.begin(), b.end());
  g.count = 0;
  g.x[0] = b[0];
  g.count = 1;
  for (size_t i = 1; i < b.size(); ++i) {
    const double lo = g.x[static_cast<size_t>(g.count - 1)], hi = b[i];
    if (!(hi > lo)) continue;
    for (int k = 1; k <= Grid::kSplit; ++k)
      g.x[static_cast<size_t>(g.count++)] =
          k == Grid::kSplit ? hi : lo + (hi - lo) * k / Grid::kSplit;
  }
}

/// Where |f| is smallest on [lo, hi], f of one sign there, and that f: Brent's minimiser
/// (parabolic steps, golden-section steps where they fail) from the grid point x inside, whose
/// |f| is at most that of both ends. Stops at the first f of the other sign, or with the
/// minimum within a few 1e-9 of the bracket (the resolution 40 golden-section steps reach, in
/// a third of their evaluations: most dips hold no root and were run to the end).
template <class F>
std::pair<double, double> closestToZero(F&& f, double lo, double hi, double x, double fx,
                                        double sign) {
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  const double tol = 1e-9 * (hi - lo);
  double a = lo, b = hi, g = sign * fx;
  // First the grid point's neighbours at the resolution: a minimum at the grid point itself is
  // the common case (a breakpoint where the shape changes form, a corner of f), where the
  // minimiser would fall back to golden-section steps all the way. f is taken to be unimodal
  // on the bracket, as the golden section did: the minimum is then on the lower side.
  // Lower on one side, the next step there tells whether the minimum is within the resolution
  // (a corner just off the grid point) or further on.
  for (double side : {-1.0, 1.0}) {
    const double u = x + side * tol, gu = sign * f(u);
    if (gu <= 0) return {u, sign * gu};
    if (gu < g) {
      const double u2 = u + side * tol, gu2 = sign * f(u2);
      if (gu2 <= 0) return {u2, sign * gu2};
      if (gu2 >= gu) return {u, sign * gu};  // lowest within [x, u2]
      (side < 0 ? b : a) = u;
      x = u2, g = gu2;
      break;
    }
    if (side > 0) return {x, sign * g};  // lowest at the grid point
  }
  double w = x, v = x, gw = g, gv = g, d = 0, e = 0;
  for (int it = 0; it < 100 && g > 0; ++it) {
    const double m = 0.5 * (a + b);
    if (std::abs(x - m) <= 2 * tol - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol) {  // a parabola through x, w, v
      const double r = (x - w) * (g - gv);
      double q = (x - v) * (g - gw);
      double p = (x - v) * q - (x - w) * r;
      q = 2 * (q - r);
      if (q > 0) p = -p;
      q = std::abs(q);
      const double last = e;
      e = d;
      if (std::abs(p) < std::abs(0.5 * q * last) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < 2 * tol || b - u < 2 * tol) d = x < m ? tol : -tol;
        golden = false;
      }
    }
    if (golden) {
      e = x >= m ? a - x : b - x;
      d = kGolden * e;
    }
    const double u = std::abs(d) >= tol ? x + d : x + (d > 0 ? tol : -tol);
    const double gu = sign * f(u);
    if (gu <= g) {
      (u >= x ? a : b) = x;
      v = w, gv = gw, w = x, gw = g, x = u, g = gu;
    } else {
      (u < x ? a : b) = u;
      if (gu <= gw || w == x) {
        v = w, gv = gw, w = u, gw = gu;
      } else if (gu <= gv || v == x || v == w) {
        v = u, gv = gu;
      }
    }
  }
  return {x, sign * g};
}

/// Calls found(x) at every root of f on the grid, in ascending order of the grid: sign changes
/// between grid points, refined, and pairs of roots inside a dip towards zero (a sampled local
/// minimum of |f|). f is evaluated on the grid as the scan goes (`grid_f`, when given, holds
/// it already); when found returns true (a caller that wants only the first root it accepts)
/// the scan stops there.
template <class F, class Found>
void scanRoots(const Grid& g, F&& f, double ftol, Found&& found, const double* grid_f = nullptr) {
  std::array<double, Grid{}.x.size()> fx{};
  int evaluated = 0;
  if (grid_f != nullptr) std::copy(grid_f, grid_f + g.count, fx.begin()), evaluated = g.count;
  auto value = [&](int i) {
    for (; evaluated <= i; ++evaluated)
      fx[static_cast<size_t>(evaluated)] = f(g.x[static_cast<size_t>(evaluated)]);
    return fx[static_cast<size_t>(i)];
  };
  auto report = [&](double x) {
    if constexpr (std::is_same_v<decltype(found(x)), bool>)
      return found(x);
    else
      return found(x), false;
  };
  for (int i = 0; i < g.count; ++i) {
    const auto k = static_cast<size_t>(i);
    const double x = g.x[k], y = value(i);
    if (y == 0) {
      if (report(x)) return;
      continue;
    }
    if (i > 0 && fx[k - 1] != 0 && (y < 0) != (fx[k - 1] < 0)) {
      if (report(findRoot(f, g.x[k - 1], fx[k - 1], x, y, ftol))) return;
      continue;
    }
    if (i == 0 || i + 1 == g.count) continue;
    const double yl = fx[k - 1], yr = value(i + 1);
    if ((yl < 0) != (y < 0) || (yr < 0) != (y < 0)) continue;
    if (!(std::abs(y) <= std::abs(yl) && std::abs(y) <= std::abs(yr))) continue;
    const double sign = y > 0 ? 1.0 : -1.0;
    const auto [xm, ym] = closestToZero(f, g.x[k - 1], g.x[k + 1], x, y, sign);
    if ((ym < 0) == (y < 0) && ym != 0) continue;
    if (ym == 0) {
      if (report(xm)) return;
      continue;
    }
    if (report(findRoot(f, g.x[k - 1], yl, xm, ym, ftol))) return;
    if (report(findRoot(f, xm, ym, g.x[k + 1], yr, ftol))) return;
  }
}

/// The tail family's scan grid for one sigma: the holds at the limit up to 2 V / A in
/// kHoldSteps, then the accelerations aq from the limit to a1 through the values where the
/// head changes form (with K = sigma J (v1 - v0) + (a0^2 - a1^2) / 2 the head's
/// ap^2 = aq^2 + K without a hold: aq^2 = a0^2 - K where its first ramp vanishes, -K where
/// ap = 0, A^2 - K where ap reaches A; and aq = 0), each gap split in three.
void tailGrid(const Problem& P, double sigma, Grid& g) {
  constexpr int kHoldSteps = 4, kSplit = 3;
  const double A = P.A, J = P.J, v0 = P.start.velocity, a0 = P.start.acceleration;
  const double v1 = P.target.velocity, a1 = P.target.acceleration;
  const double far = -sigma * (A + J * 2 * P.V / A);  // x at the longest hold
  g.count = 0;
  for (int k = 0; k < kHoldSteps; ++k)
    g.x[static_cast<size_t>(g.count++)] = far + (-sigma * A - far) * k / kHoldSteps;
  const double K = sigma * J * (v1 - v0) + (a0 * a0 - a1 * a1) / 2;
  std::array<double, 9> b{};
  int n = 0;
  b[static_cast<size_t>(n++)] = -sigma * A;
  b[static_cast<size_t>(n++)] = a1;
  b[static_cast<size_t>(n++)] = 0;
  for (double sq : {a0 * a0 - K, -K, A * A - K}) {
    if (!(sq >= 0)) continue;
    b[static_cast<size_t>(n++)] = std::sqrt(sq);
    b[static_cast<size_t>(n++)] = -std::sqrt(sq);
  }
  const double lo = std::min(-sigma * A, a1), hi = std::max(-sigma * A, a1);
  for (int i = 0; i < n; ++i)
    b[static_cast<size_t>(i)] = std::clamp(b[static_cast<size_t>(i)], lo, hi);
  std::sort(b.begin(), b.begin() + n);
  if (sigma < 0) std::reverse(b.begin(), b.begin() + n);  // from -sigma A towards a1
  g.x[static_cast<size_t>(g.count++)] = b[0];
  for (int i = 1; i < n; ++i) {
    const double from = g.x[static_cast<size_t>(g.count - 1)], to = b[static_cast<size_t>(i)];
    if (to == from) continue;
    for (int k = 1; k <= kSplit; ++k)
      g.x[static_cast<size_t>(g.count++)] = k == kSplit ? to : from + (to - from) * k / kSplit;
  }
}

/// Calls found(x) at every root of f between consecutive grid points where f is defined
/// (not NaN) and changes sign.
template <class F, class Found>
void scanSignChanges(const Grid& g, F&& f, double ftol, Found&& found) {
  double xl = 0, fl = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < g.count; ++i) {
    const double x = g.x[static_cast<size_t>(i)], fx = f(x);
    if (fx == 0) found(x);
    if (!std::isnan(fl) && !std::isnan(fx) && fx != 0 && fl != 0 && (fx < 0) != (fl < 0))
      found(findRoot(f, xl, fl, x, fx, ftol));
    xl = x, fl = fx;
  }
}

}  // namespace

void scanTail(const Problem& P, Candidate& best) {
  const double dp = P.target.position - P.start.position;
  Grid grid;
  {
    // A single ramp from a0 to a1: exact here, where the scans' time is least well resolved
    // (it varies as the square root of their parameter's distance from it).
    const double a0 = P.start.acceleration, a1 = P.target.acceleration;
    const double sigma = a1 >= a0 ? 1.0 : -1.0, t = std::abs(a1 - a0) / P.J;
    double p = 0, v = P.start.velocity, a = a0;
    integrate(p, v, a, sigma * P.J, t);
    if (std::abs(v - P.target.velocity) <= 1e-12 * P.V &&
        std::abs(p - dp) <= kRootCheck * (1 + std::abs(dp)) && t < best.time)
      best = {static_cast<int>(sigma) * 3, a0, 0, t};
  }
  // The bang-bang roots keep the tolerance in u: a tighter one lets the bracket close on the
  // edge of a branch (where the distance jumps) instead of the root next to it.
  const double tail_ftol = kDistanceTolerance * (1 + std::abs(dp));
  Tail tail;
  for (double sigma : {1.0, -1.0}) {
    tailGrid(P, sigma, grid);
    for (double branch : {1.0, -1.0}) {
      // The other side's peak is <= 0: never at or above a start acceleration on sigma's side.
      if (branch < 0 && sigma * P.start.acceleration - 1e-12 * P.A > 0) continue;
      auto g = [&](double x) {
        tailShape(P, sigma, branch, x, tail);
        return tail.valid ? tail.distance() - dp : std::numeric_limits<double>::quiet_NaN();
      };
      scanSignChanges(grid, g, tail_ftol, [&](double x) {
        tailShape(P, sigma, branch, x, tail);
        // A root of a bracket can be the edge of the branch (the distance jumps there).
        if (tail.valid && std::abs(tail.distance() - dp) <= kRootCheck * (1 + std::abs(dp)) &&
            tail.time() < best.time && withinVelocity(P, sigma, tail))
          best = {static_cast<int>(sigma) * (branch > 0 ? 1 : 2), x, 0, tail.time()};
      });
    }
  }
}

namespace {

/// The profiles that start an interval of feasible durations, ascending by time: every root
/// of distance(vp) = dp without a cruise, and the cruises at +-V when they go the right way;
/// then any tail-family profile faster than all of them (an isolated duration, first).
/// `scan`, when given, receives the grid and its shapes.
int candidates(const Problem& P, std::array<Candidate, JerkProfile::kMaxCandidates>& out,
               JerkScan* scan = nullptr) {
  const double dp = P.target.position - P.start.position;
  const double ftol = P.rootTolerance();
  Shape shape;
  int n = 0;
  auto add = [&](double vp, double cruise, double time, int kink = 0, double peak = 0) {
    if (n < JerkProfile::kMaxCandidates)
      out[static_cast<size_t>(n++)] = {0, vp, cruise, time, kink, peak};
  };
  // The shapes on the grid, which runs from -V to V: its ends are the cruises' shapes.
  Grid grid;
  scanGrid(P, grid);
  std::array<double, JerkScan::kMaxPoints> distance{}, time{}, fx{};
  for (int i = 0; i < grid.count; ++i) {
    const auto k = static_cast<size_t>(i);
    P.shape(grid.x[k], shape);
    distance[k] = shape.distance(), time[k] = shape.time(), fx[k] = distance[k] - dp;
  }
  for (int end : {grid.count - 1, 0}) {  // +V, then -V
    const auto k = static_cast<size_t>(end);
    const double vp = grid.x[k], cruise = (dp - distance[k]) / vp;
    if (cruise >= 0) add(vp, cruise, time[k] + cruise);
  }
  if (scan != nullptr) {
    scan->start = P.start, scan->target = P.target, scan->limits = {P.V, P.A, P.J};
    scan->peak_velocity = grid.x, scan->distance = distance, scan->time = time;
    scan->count = grid.count;
  }
  auto f = [&](double vp) {
    P.shape(vp, shape);
    return shape.distance() - dp;
  };
  scanRoots(
      grid, f, ftol,
      [&](double vp) {
        P.shape(vp, shape);
        if (std::abs(shape.distance() - dp) <= ftol) {
          add(vp, 0, shape.time());
          return;
        }
        // The bracket closed on a kink, the root within an ulp of vp on its square-root side.
        const int kink = kinkAt(P, vp);
        const double q = kink != 0 ? polishAtKink(P, vp, kink, dp, ftol) : -1;
        if (q >= 0) {
          kinkShape(P, vp, kink, q, shape);
          add(vp, 0, shape.time(), kink, q);
        } else if (std::abs(shape.distance() - dp) <= kRootCheck * (1 + std::abs(dp))) {
          add(vp, 0, shape.time());  // as before: the best the bracket has
        }
      },
      fx.data());
  std::sort(out.begin(), out.begin() + n,
            [](const Candidate& a, const Candidate& b) { return a.time < b.time; });
  if (P.start.acceleration == 0 && P.target.acceleration == 0) return n;
  Candidate best{0, 0, 0, n > 0 ? out[0].time : std::numeric_limits<double>::infinity()};
  scanTail(P, best);
  return prependTail(out, n, best);
}

}  // namespace
}  // namespace jerk

Result<JerkProfile> JerkProfile::minimumTimeByScan(const KinematicState& start,
                                                   const KinematicState& target,
                                                   const ProfileLimits& limits,
                                                   FeasibleDurations* durations, JerkScan* scan) {
  if (scan) scan->count = 0;
  using namespace jerk;
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  if (atRest(start) && atRest(target)) {  // the closed-form double S
    PICKPLACE_TRY(const auto s,
                  SCurveProfile::minimumTime(start.position, target.position, limits));
    if (durations) *durations = {{s.duration()}, 1};
    return fromSCurve(s);
  }
  std::array<Candidate, kMaxCandidates> c{};
  const int n = candidates(problem, c, scan);
  if (n == 0)  // cannot happen: distance(vp) - dp changes sign on [-V, V] or a cruise works
    return fail(ErrorKind::Limit, "jerk profile: no profile found between these states");
  if (durations) {
    durations->count = n;
    for (int i = 0; i < n; ++i)
      durations->start[static_cast<size_t>(i)] = c[static_cast<size_t>(i)].time;
  }
  return build(start, target, limits, c[0].x, cruiseArgument(c[0]), c[0].time, c[0].kink,
               c[0].peak);
}

Result<JerkProfile> JerkProfile::withDurationByScan(const KinematicState& start,
                                                    const KinematicState& target, double duration,
                                                    const ProfileLimits& limits,
                                                    const JerkScan* scan) {
  if (!(std::isfinite(duration) && duration >= 0))
    return fail(fmt::format("jerk profile: duration must be >= 0 s, got {} s", duration));
  using namespace jerk;
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  const double dp = target.position - start.position, T = duration;
  const double ftol = problem.rootTolerance();
  // A shape through vp plus a cruise at vp fills T when
  // G(vp) = distance(vp) + vp max(0, T - time(vp)) - dp = 0 with time(vp) <= T.
  Shape shape;
  auto g = [&](double vp) {
    problem.shape(vp, shape);
    return shape.distance() - dp + vp * std::max(0.0, T - shape.time());
  };
  Grid grid;
  std::array<double, JerkScan::kMaxPoints> gx{};
  const bool scanned = scan != nullptr && scan->matches(start, target, limits);
  if (scanned) {  // G on the grid from minimumTime's shapes
    grid.x = scan->peak_velocity, grid.count = scan->count;
    for (size_t k = 0; k < static_cast<size_t>(grid.count); ++k)
      gx[k] = scan->distance[k] - dp + grid.x[k] * std::max(0.0, T - scan->time[k]);
  } else {
    scanGrid(problem, grid);
  }
  double best = std::numeric_limits<double>::quiet_NaN();
  scanRoots(
      grid, g, ftol,
      [&](double vp) {  // the first root that fits in T
        problem.shape(vp, shape);
        if (shape.time() <= T * (1 + 1e-12)) best = vp;
        return !std::isnan(best);
      },
      scanned ? gx.data() : nullptr);
  if (!std::isnan(best)) {
    problem.shape(best, shape);
    return build(start, target, limits, best, std::max(0.0, T - shape.time()), T);
  }
  // Not on the scan: a duration where a feasible interval starts, or none.
  std::array<Candidate, kMaxCandidates> c{};
  const int n = candidates(problem, c);
  for (int i = 0; i < n; ++i) {
    const Candidate& k = c[static_cast<size_t>(i)];
    if (std::abs(k.time - T) <= 1e-12 * T)
      return build(start, target, limits, k.x, cruiseArgument(k), T, k.kink, k.peak);
  }
  return jerk::noProfileOfDuration(duration, c.data(), n);
}

}  // namespace pickplace
