// Jerk-limited profile between any two states. See include/pickplace/motion/jerk_profile.hpp.
//
// Shapes, the union of two families (together the profile forms of Ruckig's template):
// * peak velocity (Ezair, Tassa & Shiller, IJRR 2014): a minimum-time velocity change from
//   (v0, a0) to a peak velocity (vp, 0), a cruise at vp, and a minimum-time velocity change from
//   (vp, 0) to (v1, a1); each change is at most three phases (jerk +-j, a hold at +-a_max,
//   jerk -+j). Per Pontryagin's principle a minimum-time profile cruises only at +-v_max, so
//   the candidates are the cruises at +-v_max and every root of distance(vp) = target - start
//   without a cruise, solved in closed form per form of the shape (jerk_profile_closed.cpp).
// * bang-bang: jerk sigma j, -sigma j, sigma j with holds at the acceleration limit, wherever
//   the acceleration passes zero, if at all (both boundary accelerations of one sign, a zero in
//   the first or last arc: shapes the first family cannot take). One parameter, the
//   acceleration at the last switch, scanned through the values where the shape changes form
//   (the scan of jerk_profile_scan.cpp, not yet in closed form).
// The fastest candidate wins. A longer duration T needs a root of
// distance(vp) + vp (T - time(vp)) = target - start with time(vp) <= T (the first family
// stretched by its cruise, in closed form too); with non-zero boundary states there may be none
// ("blocked" durations, as in Ruckig): FeasibleDurations says where the feasible intervals start.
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

#include "motion/jerk_shapes.hpp"

namespace pickplace {

using namespace jerk;  // NOLINT: this file is the shapes' own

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

JerkProfile JerkProfile::fromCandidate(const KinematicState& start, const KinematicState& target,
                                       const ProfileLimits& limits, const Candidate& c,
                                       double duration) {
  if (!c.exact)
    return build(start, target, limits, c.x, cruiseArgument(c), duration, c.kink, c.peak);
  JerkProfile out;
  out.start_ = start, out.target_ = target;
  out.peak_velocity_ = c.x;
  for (const Ramp& r : c.ramps) out.append(r.duration, r.jerk);
  out.finish(duration);
  return out;
}

Result<JerkProfile> JerkProfile::minimumTime(const KinematicState& start,
                                             const KinematicState& target,
                                             const ProfileLimits& limits,
                                             FeasibleDurations* durations, JerkScan* scan,
                                             bool tail) {
  if (scan) scan->count = 0;
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  if (atRest(start) && atRest(target)) {  // the closed-form double S
    PICKPLACE_TRY(const auto s,
                  SCurveProfile::minimumTime(start.position, target.position, limits));
    if (durations) *durations = {{s.duration()}, 1};
    return fromSCurve(s);
  }
  std::array<Candidate, kMaxCandidates> c{};
  int n = closedCandidates(problem, c, tail);
  if (n == 0 && !tail) n = closedCandidates(problem, c);  // the bang-bang family's alone
  if (n == 0)  // cannot happen: distance(vp) - dp changes sign on [-V, V] or a cruise works
    return fail(ErrorKind::Limit, "jerk profile: no profile found between these states");
  if (durations) {
    durations->count = n;
    for (int i = 0; i < n; ++i)
      durations->start[static_cast<size_t>(i)] = c[static_cast<size_t>(i)].time;
  }
  if (scan) {  // the closed form needs no scan: only which problem was solved
    scan->start = start, scan->target = target, scan->limits = limits;
    scan->count = 1;
  }
  return fromCandidate(start, target, limits, c[0], c[0].time);
}

Result<double> JerkProfile::durationBound(const KinematicState& start, const KinematicState& target,
                                          const ProfileLimits& limits) {
  PICKPLACE_TRY(const auto P, validate(start, target, limits));
  const double dp = target.position - start.position;
  double bound = std::numeric_limits<double>::infinity();
  Shape shape;
  for (const double vp : {P.V, -P.V}) {  // minimumTime's cruise candidates
    const double cruise = P.cruiseThrough(vp, shape);
    if (cruise >= 0) bound = std::min(bound, shape.time() + cruise);
  }
  VelocityChange stop, go;
  velocityChange(start.velocity, start.acceleration, 0, 0, P.A, P.J, stop);
  velocityChange(0, 0, target.velocity, target.acceleration, P.A, P.J, go);
  const auto middle = SCurveProfile::minimumTime(0, dp - stop.distance - go.distance, limits);
  if (middle) bound = std::min(bound, stop.time + middle->duration() + go.time);
  return bound;
}

bool JerkProfile::fasterTail(const KinematicState& start, const KinematicState& target,
                             const ProfileLimits& limits, JerkProfile& profile,
                             FeasibleDurations* durations) {
  if (start.acceleration == 0 && target.acceleration == 0) return false;
  const Problem P{start, target, limits.max_velocity, limits.max_acceleration, limits.max_jerk};
  Candidate best{0, 0, 0, profile.duration()};
  scanTail(P, best);
  if (best.family == 0) return false;
  profile = fromCandidate(start, target, limits, best, best.time);
  if (durations) durations->count = pushFront(durations->start, durations->count, best.time);
  return true;
}

Result<JerkProfile> JerkProfile::withDuration(const KinematicState& start,
                                              const KinematicState& target, double duration,
                                              const ProfileLimits& limits, const JerkScan*) {
  if (!(std::isfinite(duration) && duration >= 0))
    return fail(fmt::format("jerk profile: duration must be >= 0 s, got {} s", duration));
  PICKPLACE_TRY(const auto problem, validate(start, target, limits));
  const double T = duration;
  Candidate stretched;
  if (closedStretch(problem, T, stretched))
    return fromCandidate(start, target, limits, stretched, T);
  // Not a stretch: a duration where a feasible interval starts, or none.
  std::array<Candidate, kMaxCandidates> c{};
  const int n = closedCandidates(problem, c);
  for (int i = 0; i < n; ++i) {
    const Candidate& k = c[static_cast<size_t>(i)];
    if (std::abs(k.time - T) <= 1e-12 * T) return fromCandidate(start, target, limits, k, T);
  }
  return jerk::noProfileOfDuration(duration, c.data(), n);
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
