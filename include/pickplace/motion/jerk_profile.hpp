#pragma once
// Jerk-limited 1-D profile from any state (position, velocity, acceleration) to any state:
// at most seven constant-jerk phases. SI units (rad for a joint).
//
// Shapes (src/motion/jerk_profile.cpp has the details): the peak-velocity shape of Ezair,
// Tassa & Shiller (IJRR 2014) -- a minimum-time velocity change from (v0, a0) to a peak
// velocity (vp, 0), a cruise at vp, one from (vp, 0) to (v1, a1), each at most three phases
// (jerk +-j, a hold at +-a_max, jerk -+j) -- and the bang-bang shape jerk s j, -s j, s j with
// holds at +-a_max, wherever its acceleration passes zero, if at all (both boundary
// accelerations of one sign; a zero in the first or last arc), which the first cannot take.
// Candidates: the cruises at +-v_max and every root of the distance equation of either
// family without a cruise (the first family's in closed form: polynomial roots per form of the
// shape, src/motion/jerk_profile_closed.cpp); the fastest wins. A longer duration T stretches the
// first family by its cruise (a root of distance(vp) + vp (T - time(vp)) = target - start); with
// non-zero boundary states there may be none ("blocked" durations, as in Ruckig): FeasibleDurations
// says where the feasible intervals start.
//
// Limits: |v| <= v_max, |a| <= a_max, |jerk| <= j_max on the whole profile. The start and the
// target must be within them and must not force the velocity past v_max (a start at v close to
// v_max still accelerating towards it cannot stop accelerating in time): refused with the
// reason. Position limits are the caller's: positionRange() gives the exact extremes.
//
// Time-optimality: rest to rest the minimum time equals SCurveProfile::minimumTime; from rest
// to any state and from any state to rest the tests check it against the analytic optimum of
// bang-bang profiles. A bang-bang minimum is an isolated duration for withDuration: longer
// durations up to the first family's own minimum count as blocked (profiles exist there, this
// class does not build them), so a synchronised move can end later than it needs to.
#include <array>
#include <cstdint>
#include <utility>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/profile_types.hpp"

namespace pickplace {

class SCurveProfile;
namespace jerk {
struct Candidate;
}

/// Position, velocity and acceleration of one axis at one instant (the jerk is free).
struct KinematicState {
  double position = 0;      ///< [u]
  double velocity = 0;      ///< [u/s]
  double acceleration = 0;  ///< [u/s^2]
};

/// Where the intervals of feasible durations of one move start (ascending; the first is the
/// minimum time). A duration between two starts may be blocked (no profile takes exactly that
/// long); from the last start on, every duration up to the scan's resolution is feasible.
struct FeasibleDurations {
  std::array<double, 16> start{};  ///< s
  int count = 0;
};

/// minimumTimeByScan's scan of the distance equation: the peak velocities of its grid and the
/// distance and time of the shape through each. withDurationByScan for the same start, target
/// and limits reads the shapes from here instead of building them again (a synchronised move
/// times most joints twice); for any other problem it is ignored. The closed form
/// (minimumTime, withDuration) needs none: it only records the problem, with count 1.
struct JerkScan {
  static constexpr int kMaxPoints = 32;
  KinematicState start{}, target{};
  ProfileLimits limits{};
  // Not zeroed on construction (a planner keeps one per joint on the stack): only the first
  // `count` are set, and read.
  std::array<double, kMaxPoints> peak_velocity;  ///< u/s
  std::array<double, kMaxPoints> distance;       ///< u
  std::array<double, kMaxPoints> time;           ///< s
  int count = 0;                                 ///< 0: nothing scanned (rest to rest)
  bool matches(const KinematicState& s, const KinematicState& g, const ProfileLimits& l) const;
};

class JerkProfile {
 public:
  static constexpr int kMaxPhases = 7;
  static constexpr int kMaxCandidates = 16;

  JerkProfile() = default;  ///< at rest at 0, duration 0

  /// The minimum-time profile (in the family above) from `start` to `target`.
  /// Errors: non-finite input or limits, limits <= 0 or infinite, a boundary state outside the
  /// limits or one whose velocity must pass v_max.
  /// `durations`, when given, receives the starts of the feasible duration intervals; `scan`
  /// the scan, for withDuration.
  /// `tail` false: the peak-velocity shape's fastest only (its feasible starts in
  /// `durations`), the bang-bang family left to fasterTail() (a synchronised move needs it only
  /// for the joints that can set the common duration; it is half of the minimum's cost).
  static Result<JerkProfile> minimumTime(const KinematicState& start, const KinematicState& target,
                                         const ProfileLimits& limits,
                                         FeasibleDurations* durations = nullptr,
                                         JerkScan* scan = nullptr, bool tail = true);
  /// The second step of minimumTime(..., tail = false) for the same states and limits: when a
  /// bang-bang (or single-ramp) profile is faster than `profile`, it replaces it and its
  /// duration goes first in `durations` (the last dropped when full), which then hold what
  /// minimumTime(..., tail = true) gives; returns whether it did. The states must be valid.
  static bool fasterTail(const KinematicState& start, const KinematicState& target,
                         const ProfileLimits& limits, JerkProfile& profile,
                         FeasibleDurations* durations = nullptr);
  /// A duration no shorter than minimumTime's, without its roots (a few hundred instructions
  /// against thousands): the faster of a cruise at +-v_max (one of minimumTime's candidates,
  /// where it goes the right way) and stopping, a rest-to-rest double S, then reaching the
  /// target state from rest (a profile outside the family, never faster than its optimum:
  /// tested). Errors: minimumTime's for invalid states or limits.
  static Result<double> durationBound(const KinematicState& start, const KinematicState& target,
                                      const ProfileLimits& limits);
  /// The same boundary states over exactly `duration`. Refused (ErrorKind::Limit) when shorter
  /// than the minimum time or inside a blocked interval (with non-zero boundary states a
  /// longer duration is not always possible).
  /// `scan`: minimumTime's for the same problem (the same result, faster), or null.
  static Result<JerkProfile> withDuration(const KinematicState& start, const KinematicState& target,
                                          double duration, const ProfileLimits& limits,
                                          const JerkScan* scan = nullptr);
  /// The same two, by the sampled scan of the distance equations that minimumTime and
  /// withDuration used before their closed form (src/motion/jerk_profile_scan.cpp): the
  /// reference the tests compare them with, about ten times slower.
  static Result<JerkProfile> minimumTimeByScan(const KinematicState& start,
                                               const KinematicState& target,
                                               const ProfileLimits& limits,
                                               FeasibleDurations* durations = nullptr,
                                               JerkScan* scan = nullptr);
  static Result<JerkProfile> withDurationByScan(const KinematicState& start,
                                                const KinematicState& target, double duration,
                                                const ProfileLimits& limits,
                                                const JerkScan* scan = nullptr);
  /// A rest-to-rest SCurveProfile as phases (same duration, same motion).
  static JerkProfile fromSCurve(const SCurveProfile& s);

  double duration() const { return duration_; }
  /// State at t; before 0 the start state, from the duration on the target state (position
  /// exactly the target's), jerk 0 outside (0, duration). No allocation.
  ProfileState at(double t) const;
  /// Largest |v|, |a|, |jerk| over [0, duration] (exact).
  ProfilePeaks peaks() const;
  /// Smallest and largest position over [0, duration] (exact: at the velocity's zeros).
  std::pair<double, double> positionRange() const;

  double startPosition() const { return start_.position; }
  double endPosition() const { return target_.position; }
  const KinematicState& start() const { return start_; }
  const KinematicState& target() const { return target_; }
  /// The peak (cruise) velocity vp of the shape [u/s].
  double peakVelocity() const { return peak_velocity_; }
  int phaseCount() const { return count_; }
  double phaseDuration(int k) const {
    return time_[static_cast<size_t>(k + 1)] - time_[static_cast<size_t>(k)];
  }
  double phaseJerk(int k) const { return jerk_[static_cast<size_t>(k)]; }

 private:
  /// `kink`, `kink_peak`: the velocity change carried past its single-ramp kink (1 the first,
  /// 2 the second, 0 none) and by how much [u/s^2] (src/motion/jerk_profile.cpp).
  static JerkProfile build(const KinematicState& start, const KinematicState& target,
                           const ProfileLimits& limits, double vp, double cruise, double duration,
                           int kink = 0, double kink_peak = 0);
  /// The profile of a candidate of the solvers (src/motion/jerk_shapes.hpp) over `duration`.
  static JerkProfile fromCandidate(const KinematicState& start, const KinematicState& target,
                                   const ProfileLimits& limits, const jerk::Candidate& c,
                                   double duration);
  void append(double duration, double jerk);
  void finish(double duration);

  KinematicState start_{}, target_{};
  double duration_ = 0, peak_velocity_ = 0;
  int count_ = 0;
  // Phase k runs from time_[k] to time_[k + 1] with jerk_[k], starting at (p_, v_, a_)[k].
  std::array<double, kMaxPhases + 1> time_{};
  std::array<double, kMaxPhases> jerk_{}, p_{}, v_{}, a_{};
};

}  // namespace pickplace
