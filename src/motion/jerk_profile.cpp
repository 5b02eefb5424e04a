// Jerk-limited profile between any two states. See include/pickplace/motion/jerk_profile.hpp.
//
// Shapes, the union of two families (together the profile forms of Ruckig's template):
// * peak velocity (Ezair, Tassa & Shiller, IJRR 2014): a minimum-time velocity change from
//   (v0, a0) to a peak velocity (vp, 0), a cruise at vp, and a minimum-time velocity change from
//   (vp, 0) to (v1, a1); each change is at most three phases (jerk +-j, a hold at +-a_max,
//   jerk -+j). Per Pontryagin's principle a minimum-time profile cruises only at +-v_max, so
//   the candidates are the cruises at +-v_max and every root of distance(vp) = target - start
//   without a cruise (found on a grid through the peak velocities where the shape changes form,
//   refined by regula falsi).
// * bang-bang: jerk sigma j, -sigma j, sigma j with holds at the acceleration limit, wherever
//   the acceleration passes zero, if at all (both boundary accelerations of one sign, a zero in
//   the first or last arc: shapes the first family cannot take). One parameter, the
//   acceleration at the last switch, scanned through the values where the shape changes form.
// The fastest candidate wins. A longer duration T needs a root of
// distance(vp) + vp (T - time(vp)) = target - start with time(vp) <= T (the first family
// stretched by its cruise); with non-zero boundary states there may be none ("blocked"
// durations, as in Ruckig): FeasibleDurations says where the feasible intervals start.
//
// Time-optimality: rest to rest the minimum time equals SCurveProfile::minimumTime (closed
// form); from rest to any state and from any state to rest the tests check it against the
// analytic optimum of bang-bang profiles (an extremal from an equilibrium is optimal). A
// bang-bang minimum is an isolated duration for withDuration: the durations after it up to the
// first family's first start count as blocked (feasible profiles exist there, this class does
// not stretch that shape), so a synchronised multi-joint move can be longer than needed.
#include "pickplace/motion/jerk_profile.hpp"

#include "pickplace/motion/profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace pickplace {
namespace {

/// Relative distance accuracy of the roots [u per u moved].
constexpr double kDistanceTolerance = 1e-15;
/// The distance error [u per u moved] below which a bracketed root is a root, not a jump.
constexpr double kRootCheck = 1.5e-10;

struct Ramp {
  double duration = 0, jerk = 0;
};

/// A minimum-time velocity change: three constant-jerk ramps, its time, and the distance it
/// covers from the velocity it starts at.
struct VelocityChange {
  std::array<Ramp, 3> ramps{};
  double time = 0, distance = 0;
};

/// Integrates one constant-jerk phase of length t.
inline void integrate(double& p, double& v, double& a, double j, double t) {
  p += t * (v + t * (a / 2 + t * j / 6));
  v += t * (a + t * j / 2);
  a += t * j;
}

/// Minimum-time change from (v0, a0) to (v1, a1) under |a| <= A and jerk J: jerk s J up to
/// the peak s ap, a hold at it when it is the limit, jerk -s J down to a1, with s the side of
/// the direct ramp a0 -> a1, for a0 == 0 or a1 == 0 (then the acceleration peak is never on
/// the wrong side of zero, and the time and the distance are continuous in v0 and v1).
inline void velocityChange(double v0, double a0, double v1, double a1, double A, double J,
                           VelocityChange& out) {
  const double dv = v1 - v0;
  const double direct = std::abs(a1 - a0) * (a0 + a1) / (2 * J);
  const double s = dv >= direct ? 1.0 : -1.0;
  const double b0 = s * a0, b1 = s * a1, w = s * dv;
  double peak = std::sqrt(std::max(J * w + 0.5 * (b0 * b0 + b1 * b1), 0.0));
  double hold = 0;
  if (peak > A) {
    hold = std::max((w - (2 * A * A - b0 * b0 - b1 * b1) / (2 * J)) / A, 0.0);
    peak = A;
  }
  peak = std::max({peak, b0, b1});
  out.ramps[0] = {(peak - b0) / J, s * J};
  out.ramps[1] = {hold, 0};
  out.ramps[2] = {(peak - b1) / J, -s * J};
  out.time = out.ramps[0].duration + hold + out.ramps[2].duration;
  double p = 0, v = v0, a = a0;
  integrate(p, v, a, out.ramps[0].jerk, out.ramps[0].duration);
  if (hold > 0) {  // integrate() with jerk 0, without its terms that vanish
    p += hold * (v + hold * (a / 2));
    v += hold * a;
  }
  integrate(p, v, a, out.ramps[2].jerk, out.ramps[2].duration);
  out.distance = p;
}

/// The two velocity changes through the peak velocity vp.
struct Shape {
  VelocityChange up, down;
  double distance() const { return up.distance + down.distance; }
  double time() const { return up.time + down.time; }
};

struct Problem {
  KinematicState start, target;
  double V, A, J;
  void shape(double vp, Shape& s) const {
    velocityChange(start.velocity, start.acceleration, vp, 0, A, J, s.up);
    velocityChange(vp, 0, target.velocity, target.acceleration, A, J, s.down);
  }
  /// The root tolerance of the distance equations [u]: relative to the distances the move
  /// involves (the distance to go, and what the boundary states cover while they stop), not
  /// to 1 u: a move of a micrometre needs its roots to 1e-15 of a micrometre, or its time is
  /// only known to 1e-10 of itself (the distance grows as the cube of a short move's time).
  /// Never looser than 1e-15 (1 + |dp|): where a root sits at a vanishing arc the time varies
  /// as the square root of the residual.
  double rootTolerance() const {
    const double v0 = start.velocity, v1 = target.velocity;
    const double a0 = std::abs(start.acceleration), a1 = std::abs(target.acceleration);
    const double dp = std::abs(target.position - start.position);
    const double scale = dp + (v0 * v0 + v1 * v1) / A + (a0 * a0 * a0 + a1 * a1 * a1) / (J * J);
    return kDistanceTolerance * std::min(scale, 1 + dp);
  }
};

/// A velocity change through its kink on the other side: from (va, aa) to (vb, ab), one of
/// the accelerations 0, the ramp of the single-ramp change (aa -> ab) carried on past zero by
/// q >= 0 and back (side s: the direction the acceleration first moves). Next to the single
/// ramp the distance of the regular form varies as the square root of its peak velocity's
/// distance from the kink, so that a root there is not resolved by vp (its distance can be
/// off by 1e-9 between two neighbouring doubles); in q it is smooth. The velocity it reaches
/// is off from vb by q^2 / J, below the rounding of vb where this is used.
void overshootChange(double va, double aa, double ab, double s, double q, double J,
                     VelocityChange& out) {
  const double b0 = s * aa, b1 = s * ab;
  out.ramps[0] = {(q - b0) / J, s * J};
  out.ramps[1] = {0, 0};
  out.ramps[2] = {(q - b1) / J, -s * J};
  out.time = out.ramps[0].duration + out.ramps[2].duration;
  double p = 0, v = va, a = aa;
  for (const Ramp& r : out.ramps) integrate(p, v, a, r.jerk, r.duration);
  out.distance = p;
}

/// Which velocity change of the shape through vp is at its single-ramp kink (1 the first, 2
/// the second, 0 neither): vp within a few ulps of where it is.
int kinkAt(const Problem& P, double vp) {
  const double a0 = P.start.acceleration, a1 = P.target.acceleration;
  const double near = 8 * std::numeric_limits<double>::epsilon() * (std::abs(vp) + P.V);
  if (a0 != 0 && std::abs(vp - (P.start.velocity + a0 * std::abs(a0) / (2 * P.J))) <= near)
    return 1;
  if (a1 != 0 && std::abs(vp - (P.target.velocity - a1 * std::abs(a1) / (2 * P.J))) <= near)
    return 2;
  return 0;
}

/// The shape through vp with the change at `kink` carried past zero acceleration by q.
void kinkShape(const Problem& P, double vp, int kink, double q, Shape& s) {
  P.shape(vp, s);
  const double a0 = P.start.acceleration, a1 = P.target.acceleration;
  if (kink == 1)
    overshootChange(P.start.velocity, a0, 0, a0 > 0 ? -1.0 : 1.0, q, P.J, s.up);
  else if (kink == 2)
    overshootChange(vp, 0, a1, a1 > 0 ? -1.0 : 1.0, q, P.J, s.down);
}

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

Result<Problem> validate(const KinematicState& s, const KinematicState& g, const ProfileLimits& l) {
  for (double x : {s.position, s.velocity, s.acceleration, g.position, g.velocity, g.acceleration})
    if (!std::isfinite(x))
      return fail(fmt::format("jerk profile: every boundary value must be finite, got {}", x));
  const std::pair<const char*, double> limits[] = {{"max_velocity", l.max_velocity},
                                                   {"max_acceleration", l.max_acceleration},
                                                   {"max_jerk", l.max_jerk}};
  for (const auto& [name, value] : limits)
    if (!(std::isfinite(value) && value > 0))
      return fail(fmt::format("jerk profile: {} must be finite and > 0, got {}", name, value));
  const double V = l.max_velocity, A = l.max_acceleration, J = l.max_jerk;
  constexpr double tol = 1 + 1e-12;
  const std::pair<const char*, const KinematicState*> ends[] = {{"start", &s}, {"target", &g}};
  for (const auto& [name, st] : ends) {
    if (std::abs(st->velocity) > V * tol)
      return fail(ErrorKind::Limit, fmt::format("jerk profile: the {} velocity {} exceeds the "
                                                "velocity limit {}",
                                                name, st->velocity, V));
    if (std::abs(st->acceleration) > A * tol)
      return fail(ErrorKind::Limit, fmt::format("jerk profile: the {} acceleration {} exceeds "
                                                "the acceleration limit {}",
                                                name, st->acceleration, A));
  }
  // The velocity where the acceleration first (last) reaches zero, at full jerk.
  const double a0 = s.acceleration, a1 = g.acceleration;
  const double v_settle = s.velocity + a0 * std::abs(a0) / (2 * J);
  const double v_arrive = g.velocity - a1 * std::abs(a1) / (2 * J);
  if (std::abs(v_settle) > V * tol)
    return fail(ErrorKind::Limit,
                fmt::format("jerk profile: from the start (velocity {}, acceleration {}) the "
                            "velocity reaches {} before the jerk limit {} can bring the "
                            "acceleration to zero, over the velocity limit {}",
                            s.velocity, a0, v_settle, J, V));
  if (std::abs(v_arrive) > V * tol)
    return fail(ErrorKind::Limit,
                fmt::format("jerk profile: the target (velocity {}, acceleration {}) can only "
                            "be reached from velocity {} at the jerk limit {}, over the "
                            "velocity limit {}",
                            g.velocity, a1, v_arrive, J, V));
  return Problem{s, g, V, A, J};
}

bool atRest(const KinematicState& s) {
  return s.velocity == 0 && s.acceleration == 0;
}

}  // namespace

bool JerkScan::matches(const KinematicState& s, const KinematicState& g,
                       const ProfileLimits& l) const {
  auto same = [](const KinematicState& a, const KinematicState& b) {
    return a.position == b.position && a.velocity == b.velocity && a.acceleration == b.acceleration;
  };
  return count > 0 && same(s, start) && same(g, target) && l.max_velocity == limits.max_velocity &&
         l.max_acceleration == limits.max_acceleration && l.max_jerk == limits.max_jerk;
}

void JerkProfile::append(double duration, double jerk) {
  if (!(duration > 0)) return;
  const auto k = static_cast<size_t>(count_);
  double p = start_.position, v = start_.velocity, a = start_.acceleration;
  if (k > 0) {
    p = p_[k - 1], v = v_[k - 1], a = a_[k - 1];
    integrate(p, v, a, jerk_[k - 1], time_[k] - time_[k - 1]);
  }
  p_[k] = p, v_[k] = v, a_[k] = a, jerk_[k] = jerk;
  time_[k + 1] = time_[k] + duration;
  ++count_;
}

void JerkProfile::finish(double duration) {
  duration_ = duration;
  time_[static_cast<size_t>(count_)] = duration;  // the last phase ends at the duration exactly
}

JerkProfile JerkProfile::fromSCurve(const SCurveProfile& s) {
  JerkProfile out;
  out.start_ = {s.startPosition(), 0, 0};
  out.target_ = {s.endPosition(), 0, 0};
  if (s.duration() == 0) return out;
  const double sign = s.endPosition() >= s.startPosition() ? 1.0 : -1.0;
  const double tj = s.jerkTime(), ta = s.accelerationTime(), tv = s.cruiseTime(), j = s.jerk();
  const double ramps[7][2] = {{tj, 1},  {ta - 2 * tj, 0}, {tj, -1}, {tv, 0},
                              {tj, -1}, {ta - 2 * tj, 0}, {tj, 1}};
  for (const auto& r : ramps) out.append(r[0], sign * j * r[1]);
  out.peak_velocity_ = sign * s.peakVelocity();
  out.finish(s.duration());
  return out;
}

namespace {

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

/// A profile that starts an interval of feasible durations.
/// Family 0 (the peak-velocity shape): x is the peak velocity vp, `cruise` the time at it.
/// Family +-1, +-2 (the bang-bang shape sigma, -sigma, sigma with sigma = sign(family), the
/// head's peak on sigma's side for 1, on the other for 2): x as in tailShape. Family +-3: a
/// single ramp of jerk +-J.
struct Candidate {
  int family = 0;
  double x = 0, cruise = 0, time = 0;
  int kink = 0;     ///< family 0: the velocity change carried past its kink (kinkShape), or 0
  double peak = 0;  ///< its overshoot q [u/s^2]
};

/// JerkProfile::build(start, target, limits, vp, cruise, duration) takes the peak-velocity
/// shape through vp with a cruise >= 0; a negative cruise -(family + 4) names a bang-bang
/// family instead (-1 .. -7 without -4), vp then being its parameter x.
double cruiseArgument(const Candidate& c) {
  return c.family == 0 ? c.cruise : -static_cast<double>(c.family + 4);
}
int familyOfCruise(double cruise) {
  return cruise >= 0 ? 0 : -static_cast<int>(cruise) - 4;
}

/// The bang-bang shapes jerk sigma J, -sigma J, sigma J (holds at the acceleration limit
/// where reached), wherever the acceleration passes zero, if at all: the peak-velocity shape
/// needs a zero with a minimum-time velocity change on either side, which these need not
/// have (both boundary accelerations of one sign; a zero in the first or last arc). A head of
/// two ramps from (v0, a0) to (vh, aq), a hold at aq when it is the limit, and a last ramp of
/// jerk sigma J from aq to a1. With sigma = +1, x runs over [-A - Xh, a1]: aq = x above -A;
/// below it aq = -A and the hold lasts (-A - x) / J (mirrored for sigma = -1). The head's
/// peak ap (in sigma's direction, sigma ap >= sigma a0, sigma aq) solves
/// ap^2 = sigma J (vh - v0) + (a0^2 + aq^2) / 2: `branch` +1 takes the root on sigma's side,
/// -1 the other one (both can exist and are different profiles).
struct Tail {
  VelocityChange head;
  double hold = 0, hold_distance = 0, ramp = 0, ramp_distance = 0;
  bool valid = false;
  double distance() const { return head.distance + hold_distance + ramp_distance; }
  double time() const { return head.time + hold + ramp; }
};

void tailShape(const Problem& P, double sigma, double branch, double x, Tail& out) {
  const double A = P.A, J = P.J, a1 = P.target.acceleration, v1 = P.target.velocity;
  const double v0 = P.start.velocity, a0 = P.start.acceleration;
  const double aq = std::clamp(x, -A, A);
  // The head in sigma's direction: b = sigma a.
  const double b0 = sigma * a0, bq = sigma * aq;
  const double floor = std::max(b0, bq);
  out.valid = false;
  if (branch < 0 && floor - 1e-12 * A > 0) return;  // a peak -sqrt(R) <= 0 cannot reach it
  out.hold = std::abs(x - aq) / J;
  out.ramp = std::max(sigma * (a1 - aq) / J, 0.0);
  const double j = sigma * J, t = out.ramp;
  const double vq = v1 - t * (aq + t * j / 2);  // the velocity where the last ramp starts
  const double vh = vq - aq * out.hold;         // where the hold starts
  const double R = sigma * J * (vh - v0) + (a0 * a0 + aq * aq) / 2;
  if (R < -1e-15 * (A * A)) return;
  double peak = branch * std::sqrt(std::max(R, 0.0));
  if (peak < floor - 1e-12 * A) return;
  out.ramp_distance = t * (vq + t * (aq / 2 + t * j / 6));
  out.hold_distance = out.hold * (vh + out.hold * aq / 2);
  peak = std::max(peak, floor);
  double hold = 0;
  if (peak > A) hold = (R - A * A) / (J * A), peak = A;
  VelocityChange& h = out.head;
  h.ramps[0] = {(peak - b0) / J, j};
  h.ramps[1] = {hold, 0};
  h.ramps[2] = {(peak - bq) / J, -j};
  h.time = h.ramps[0].duration + hold + h.ramps[2].duration;
  double p = 0, v = v0, a = a0;
  for (const Ramp& r : h.ramps) integrate(p, v, a, r.jerk, r.duration);
  h.distance = p;
  out.valid = true;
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

/// Whether a tail-family profile keeps the velocity limit: unlike the peak-velocity shape, its
/// zeros of the acceleration are not where the scan looks, so the velocity can pass V there.
bool withinVelocity(const Problem& P, double sigma, const Tail& tail) {
  const std::array<Ramp, 5> ramps = {tail.head.ramps[0], tail.head.ramps[1], tail.head.ramps[2],
                                     Ramp{tail.hold, 0}, Ramp{tail.ramp, sigma * P.J}};
  double p = 0, v = P.start.velocity, a = P.start.acceleration;
  const double limit = P.V * (1 + 1e-12);
  for (const Ramp& r : ramps) {
    if (r.jerk != 0) {
      const double tz = -a / r.jerk;
      if (tz > 0 && tz < r.duration && std::abs(v + a * tz / 2) > limit) return false;
    }
    integrate(p, v, a, r.jerk, r.duration);
    if (std::abs(v) > limit) return false;
  }
  return true;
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
  if (best.family != 0) {
    if (n == JerkProfile::kMaxCandidates) --n;
    std::copy_backward(out.begin(), out.begin() + n, out.begin() + n + 1);
    out[0] = best;
    ++n;
  }
  return n;
}

}  // namespace

JerkProfile JerkProfile::build(const KinematicState& start, const KinematicState& target,
                               const ProfileLimits& limits, double vp, double cruise,
                               double duration, int kink, double kink_peak) {
  const int family = familyOfCruise(cruise);
  const double x = vp;
  const Problem P{start, target, limits.max_velocity, limits.max_acceleration, limits.max_jerk};
  JerkProfile out;
  out.start_ = start, out.target_ = target;
  if (family == 0) {
    Shape shape;
    kinkShape(P, x, kink, kink_peak, shape);
    out.peak_velocity_ = x;
    for (const Ramp& r : shape.up.ramps) out.append(r.duration, r.jerk);
    out.append(cruise, 0);
    for (const Ramp& r : shape.down.ramps) out.append(r.duration, r.jerk);
  } else if (std::abs(family) == 3) {  // the single ramp
    out.append(duration, family > 0 ? P.J : -P.J);
    out.peak_velocity_ =
        std::abs(target.velocity) > std::abs(start.velocity) ? target.velocity : start.velocity;
  } else {
    Tail tail;
    const double sigma = family > 0 ? 1.0 : -1.0;
    tailShape(P, sigma, std::abs(family) == 1 ? 1.0 : -1.0, x, tail);
    for (const Ramp& r : tail.head.ramps) out.append(r.duration, r.jerk);
    out.append(tail.hold, 0);
    out.append(tail.ramp, sigma * P.J);
    // No cruise of its own: report the larger boundary velocity.
    out.peak_velocity_ =
        std::abs(target.velocity) > std::abs(start.velocity) ? target.velocity : start.velocity;
  }
  out.finish(duration);
  return out;
}

Result<JerkProfile> JerkProfile::minimumTime(const KinematicState& start,
                                             const KinematicState& target,
                                             const ProfileLimits& limits,
                                             FeasibleDurations* durations, JerkScan* scan) {
  if (scan) scan->count = 0;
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

Result<JerkProfile> JerkProfile::withDuration(const KinematicState& start,
                                              const KinematicState& target, double duration,
                                              const ProfileLimits& limits, const JerkScan* scan) {
  if (!(std::isfinite(duration) && duration >= 0))
    return fail(fmt::format("jerk profile: duration must be >= 0 s, got {} s", duration));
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
  if (n > 0 && T < c[0].time)
    return fail(ErrorKind::Limit,
                fmt::format("jerk profile: duration {} s is shorter than the minimum time {} s "
                            "under the limits",
                            duration, c[0].time));
  return fail(ErrorKind::Limit,
              fmt::format("jerk profile: no profile between these states takes exactly {} s "
                          "(a blocked duration: the boundary velocities and accelerations do "
                          "not allow it)",
                          duration));
}

ProfileState JerkProfile::at(double t) const {
  if (!(t > 0)) return {start_.position, start_.velocity, start_.acceleration, 0};
  if (t >= duration_) return {target_.position, target_.velocity, target_.acceleration, 0};
  size_t k = 0;
  while (k + 1 < static_cast<size_t>(count_) && t >= time_[k + 1]) ++k;
  double p = p_[k], v = v_[k], a = a_[k];
  const double j = jerk_[k];
  integrate(p, v, a, j, t - time_[k]);
  return {p, v, a, j};
}

ProfilePeaks JerkProfile::peaks() const {
  ProfilePeaks out;
  out.velocity = std::max(std::abs(start_.velocity), std::abs(target_.velocity));
  out.acceleration = std::max(std::abs(start_.acceleration), std::abs(target_.acceleration));
  for (size_t k = 0; k < static_cast<size_t>(count_); ++k) {
    const double dt = time_[k + 1] - time_[k], j = jerk_[k];
    out.velocity = std::max(out.velocity, std::abs(v_[k]));
    out.acceleration = std::max(out.acceleration, std::abs(a_[k]));
    out.jerk = std::max(out.jerk, std::abs(j));
    if (j != 0) {  // the velocity's extremum where the acceleration crosses zero
      const double tz = -a_[k] / j;
      if (tz > 0 && tz < dt)
        out.velocity = std::max(out.velocity, std::abs(v_[k] + a_[k] * tz / 2));
    }
  }
  return out;
}

std::pair<double, double> JerkProfile::positionRange() const {
  double lo = std::min(start_.position, target_.position);
  double hi = std::max(start_.position, target_.position);
  for (size_t k = 0; k < static_cast<size_t>(count_); ++k) {
    const double dt = time_[k + 1] - time_[k], v = v_[k], a = a_[k], j = jerk_[k];
    auto consider = [&](double t) {
      if (!(t > 0 && t < dt)) return;
      double p = p_[k], vv = v, aa = a;
      integrate(p, vv, aa, j, t);
      lo = std::min(lo, p), hi = std::max(hi, p);
    };
    lo = std::min(lo, p_[k]), hi = std::max(hi, p_[k]);
    // v + a t + j t^2 / 2 = 0
    if (j == 0) {
      if (a != 0) consider(-v / a);
    } else {
      const double disc = a * a - 2 * j * v;
      if (disc >= 0) {
        const double r = std::sqrt(disc);
        consider((-a + r) / j);
        consider((-a - r) / j);
      }
    }
  }
  return {lo, hi};
}

}  // namespace pickplace
