// Jerk-limited profile between any two states. See include/pickplace/motion/jerk_profile.hpp.
#include "pickplace/motion/jerk_profile.hpp"

#include "pickplace/motion/profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace pickplace {
namespace {

/// Relative distance accuracy of the roots [u per u moved].
constexpr double kDistanceTolerance = 1e-15;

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

/// Minimum-time change from (v0, a0) to (v1, a1) under |a| <= A and jerk J, for a0 == 0 or
/// a1 == 0 (then the acceleration peak is never on the wrong side of zero, and the time and
/// the distance are continuous in v0 and v1): jerk s J up to the peak s ap, a hold at it when
/// it is the limit, jerk -s J down to a1, with s the side of the direct ramp a0 -> a1.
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
  for (const Ramp& r : out.ramps) integrate(p, v, a, r.jerk, r.duration);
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
};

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
  std::array<double, 9 * kSplit + 1> x{};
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

/// Where |f| is smallest on [lo, hi] (golden section, f of one sign there), and that f.
template <class F>
std::pair<double, double> closestToZero(F&& f, double lo, double hi, double sign) {
  constexpr double r = 0.6180339887498949;
  double a = lo, b = hi, c = b - r * (b - a), d = a + r * (b - a);
  double fc = sign * f(c), fd = sign * f(d);
  for (int it = 0; it < 40 && fc > 0 && fd > 0; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - r * (b - a), fc = sign * f(c);
    } else {
      a = c, c = d, fc = fd, d = a + r * (b - a), fd = sign * f(d);
    }
  }
  return fc < fd ? std::pair{c, sign * fc} : std::pair{d, sign * fd};
}

/// Calls found(x) at every root of f on the grid: sign changes between grid points, refined,
/// and pairs of roots inside a dip towards zero (a sampled local minimum of |f|).
template <class F, class Found>
void scanRoots(const Grid& g, F&& f, double ftol, Found&& found) {
  std::array<double, Grid{}.x.size()> fx{};
  for (int i = 0; i < g.count; ++i) fx[static_cast<size_t>(i)] = f(g.x[static_cast<size_t>(i)]);
  for (int i = 0; i < g.count; ++i) {
    const auto k = static_cast<size_t>(i);
    const double x = g.x[k], y = fx[k];
    if (y == 0) {
      found(x);
      continue;
    }
    if (i > 0 && fx[k - 1] != 0 && (y < 0) != (fx[k - 1] < 0)) {
      found(findRoot(f, g.x[k - 1], fx[k - 1], x, y, ftol));
      continue;
    }
    if (i == 0 || i + 1 == g.count) continue;
    const double yl = fx[k - 1], yr = fx[k + 1];
    if ((yl < 0) != (y < 0) || (yr < 0) != (y < 0)) continue;
    if (!(std::abs(y) <= std::abs(yl) && std::abs(y) <= std::abs(yr))) continue;
    const double sign = y > 0 ? 1.0 : -1.0;
    const auto [xm, ym] = closestToZero(f, g.x[k - 1], g.x[k + 1], sign);
    if ((ym < 0) == (y < 0) && ym != 0) continue;
    if (ym == 0) {
      found(xm);
      continue;
    }
    found(findRoot(f, g.x[k - 1], yl, xm, ym, ftol));
    found(findRoot(f, xm, ym, g.x[k + 1], yr, ftol));
  }
}

struct Candidate {
  double vp = 0, cruise = 0, time = 0;
};

/// The profiles that start an interval of feasible durations, ascending by time: every root
/// of distance(vp) = dp without a cruise, and the cruises at +-V when they go the right way.
int candidates(const Problem& P, std::array<Candidate, JerkProfile::kMaxCandidates>& out) {
  const double dp = P.target.position - P.start.position, V = P.V;
  const double ftol = kDistanceTolerance * (1 + std::abs(dp));
  Shape shape;
  int n = 0;
  auto add = [&](double vp, double cruise, double time) {
    if (n < JerkProfile::kMaxCandidates) out[static_cast<size_t>(n++)] = {vp, cruise, time};
  };
  for (double vp : {V, -V}) {
    P.shape(vp, shape);
    const double cruise = (dp - shape.distance()) / vp;
    if (cruise >= 0) add(vp, cruise, shape.time() + cruise);
  }
  Grid grid;
  scanGrid(P, grid);
  auto f = [&](double vp) {
    P.shape(vp, shape);
    return shape.distance() - dp;
  };
  scanRoots(grid, f, ftol, [&](double vp) {
    P.shape(vp, shape);
    add(vp, 0, shape.time());
  });
  std::sort(out.begin(), out.begin() + n,
            [](const Candidate& a, const Candidate& b) { return a.time < b.time; });
  return n;
}

}  // namespace

JerkProfile JerkProfile::build(const KinematicState& start, const KinematicState& target,
                               const ProfileLimits& limits, double vp, double cruise,
                               double duration) {
  const Problem P{start, target, limits.max_velocity, limits.max_acceleration, limits.max_jerk};
  Shape shape;
  P.shape(vp, shape);
  JerkProfile out;
  out.start_ = start, out.target_ = target, out.peak_velocity_ = vp;
  for (const Ramp& r : shape.up.ramps) out.append(r.duration, r.jerk);
  out.append(cruise, 0);
  for (const Ramp& r : shape.down.ramps) out.append(r.duration, r.jerk);
  out.finish(duration);
  return out;
}

Result<JerkProfile> JerkProfile::minimumTime(const KinematicState& start,
                                             const KinematicState& target,
                                             const ProfileLimits& limits,
                                             FeasibleDurations* durations) {
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  if (atRest(start) && atRest(target)) {  // the closed-form double S
    PICKPLACE_TRY(const auto s,
                  SCurveProfile::minimumTime(start.position, target.position, limits));
    if (durations) *durations = {{s.duration()}, 1};
    return fromSCurve(s);
  }
  std::array<Candidate, kMaxCandidates> c{};
  const int n = candidates(problem, c);
  if (n == 0)  // cannot happen: distance(vp) - dp changes sign on [-V, V] or a cruise works
    return fail(ErrorKind::Limit, "jerk profile: no profile found between these states");
  if (durations) {
    durations->count = n;
    for (int i = 0; i < n; ++i)
      durations->start[static_cast<size_t>(i)] = c[static_cast<size_t>(i)].time;
  }
  return build(start, target, limits, c[0].vp, c[0].cruise, c[0].time);
}

Result<JerkProfile> JerkProfile::withDuration(const KinematicState& start,
                                              const KinematicState& target, double duration,
                                              const ProfileLimits& limits) {
  if (!(std::isfinite(duration) && duration >= 0))
    return fail(fmt::format("jerk profile: duration must be >= 0 s, got {} s", duration));
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  const double dp = target.position - start.position, T = duration;
  const double ftol = kDistanceTolerance * (1 + std::abs(dp));
  // A shape through vp plus a cruise at vp fills T when
  // G(vp) = distance(vp) + vp max(0, T - time(vp)) - dp = 0 with time(vp) <= T.
  Shape shape;
  auto g = [&](double vp) {
    problem.shape(vp, shape);
    return shape.distance() - dp + vp * std::max(0.0, T - shape.time());
  };
  Grid grid;
  scanGrid(problem, grid);
  double best = std::numeric_limits<double>::quiet_NaN();
  scanRoots(grid, g, ftol, [&](double vp) {
    problem.shape(vp, shape);
    if (std::isnan(best) && shape.time() <= T * (1 + 1e-12)) best = vp;
  });
  if (!std::isnan(best)) {
    problem.shape(best, shape);
    return build(start, target, limits, best, std::max(0.0, T - shape.time()), T);
  }
  // Not on the scan: a duration where a feasible interval starts, or none.
  std::array<Candidate, kMaxCandidates> c{};
  const int n = candidates(problem, c);
  for (int i = 0; i < n; ++i) {
    const Candidate& k = c[static_cast<size_t>(i)];
    if (std::abs(k.time - T) <= 1e-12 * T) return build(start, target, limits, k.vp, k.cruise, T);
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
