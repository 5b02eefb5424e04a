#pragma once
// The shapes of JerkProfile (include/pickplace/motion/jerk_profile.hpp), shared by its
// closed-form solver (jerk_profile.cpp) and the sampled scan kept as its reference
// (jerk_profile_scan.cpp). Internal to src/motion.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/jerk_profile.hpp"

namespace pickplace::jerk {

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
  /// The shape through vp into s, and the cruise at vp [s] that covers the rest of the
  /// distance (negative or NaN: none goes the right way).
  double cruiseThrough(double vp, Shape& s) const {
    shape(vp, s);
    return (target.position - start.position - s.distance()) / vp;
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
inline void overshootChange(double va, double aa, double ab, double s, double q, double J,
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
inline int kinkAt(const Problem& P, double vp) {
  const double a0 = P.start.acceleration, a1 = P.target.acceleration;
  const double near = 8 * std::numeric_limits<double>::epsilon() * (std::abs(vp) + P.V);
  if (a0 != 0 && std::abs(vp - (P.start.velocity + a0 * std::abs(a0) / (2 * P.J))) <= near)
    return 1;
  if (a1 != 0 && std::abs(vp - (P.target.velocity - a1 * std::abs(a1) / (2 * P.J))) <= near)
    return 2;
  return 0;
}

/// The shape through vp with the change at `kink` carried past zero acceleration by q.
inline void kinkShape(const Problem& P, double vp, int kink, double q, Shape& s) {
  P.shape(vp, s);
  const double a0 = P.start.acceleration, a1 = P.target.acceleration;
  if (kink == 1)
    overshootChange(P.start.velocity, a0, 0, a0 > 0 ? -1.0 : 1.0, q, P.J, s.up);
  else if (kink == 2)
    overshootChange(vp, 0, a1, a1 > 0 ? -1.0 : 1.0, q, P.J, s.down);
}

inline Result<Problem> validate(const KinematicState& s, const KinematicState& g,
                                const ProfileLimits& l) {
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

inline bool atRest(const KinematicState& s) {
  return s.velocity == 0 && s.acceleration == 0;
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
  /// Found in closed form (jerk_profile_closed.cpp): the phases themselves (up to 7, a zero
  /// duration where a phase is absent), built as they are.
  bool exact = false;
  std::array<Ramp, 7> ramps{};
};

/// Why no candidate takes exactly `duration` s: shorter than the least of the n candidates
/// (sorted by time), or a blocked duration between them.
inline tl::unexpected<Error> noProfileOfDuration(double duration, const Candidate* c, int n) {
  if (n > 0 && duration < c[0].time)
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

/// JerkProfile::build(start, target, limits, vp, cruise, duration) takes the peak-velocity
/// shape through vp with a cruise >= 0; a negative cruise -(family + 4) names a bang-bang
/// family instead (-1 .. -7 without -4), vp then being its parameter x.
inline double cruiseArgument(const Candidate& c) {
  return c.family == 0 ? c.cruise : -static_cast<double>(c.family + 4);
}
inline int familyOfCruise(double cruise) {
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

inline void tailShape(const Problem& P, double sigma, double branch, double x, Tail& out) {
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

/// Whether a tail-family profile keeps the velocity limit: unlike the peak-velocity shape, its
/// zeros of the acceleration are not where the scan looks, so the velocity can pass V there.
inline bool withinVelocity(const Problem& P, double sigma, const Tail& tail) {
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

/// Puts x before the n first elements of out (the last dropped when full); returns the new
/// count.
template <class T, size_t N>
int pushFront(std::array<T, N>& out, int n, const T& x) {
  if (n == static_cast<int>(N)) --n;
  std::copy_backward(out.begin(), out.begin() + n, out.begin() + n + 1);
  out[0] = x;
  return n + 1;
}

/// Puts `best` (a tail-family candidate, family != 0) before the n candidates of out (the last
/// dropped when full); returns the new count.
inline int prependTail(std::array<Candidate, JerkProfile::kMaxCandidates>& out, int n,
                       const Candidate& best) {
  return best.family == 0 ? n : pushFront(out, n, best);
}

/// Every profile that starts an interval of feasible durations, ascending by time, as the
/// scan's candidates() finds them, in closed form (jerk_profile_closed.cpp); returns the count.
/// `tail` false: the peak-velocity shape's only (scanTail left to the caller).
int closedCandidates(const Problem& P, std::array<Candidate, JerkProfile::kMaxCandidates>& out,
                     bool tail = true);

/// The peak-velocity shape with a cruise that takes exactly T (the lowest peak velocity of
/// those that do, as the scan picks it), in closed form, into out; false when there is none.
bool closedStretch(const Problem& P, double T, Candidate& out);

/// The fastest bang-bang or single-ramp profile (the tail family, Candidate families +-1 ..
/// +-3) if faster than `best`, into best: the scan of jerk_profile_scan.cpp.
void scanTail(const Problem& P, Candidate& best);

}  // namespace pickplace::jerk
