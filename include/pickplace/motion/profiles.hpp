#pragma once
// One-dimensional motion profiles: value types with duration() and at(t) giving position,
// velocity, acceleration and jerk. SI units (the position is whatever the caller moves: rad for
// a joint, a path parameter for a line).
//
// Every profile is exact at its boundaries (at(0) and at(duration()) return the boundary state
// bit for bit in position) and holds the end state outside [0, duration()]: before 0 it is at
// rest at the start, after the end at rest at the end (the boundary velocity of a cubic or
// quintic with non-zero end velocity is reported only at t = duration() exactly).
//
// Which limits each profile honours in its minimum-time form:
//   cubic    velocity, acceleration (its acceleration jumps at the ends, so jerk is unbounded)
//   quintic  velocity, acceleration, jerk
//   lspb     velocity, acceleration (trapezoidal velocity; triangular when the cruise is short)
//   scurve   velocity, acceleration, jerk (double S, seven phases, rest to rest)
//   jerk     velocity, acceleration, jerk, from any state to any state (jerk_profile.hpp)
#include <array>
#include <variant>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/jerk_profile.hpp"
#include "pickplace/motion/profile_types.hpp"

namespace pickplace {

/// The report's default LSPB blend: 0.2 of the duration.
inline constexpr double kDefaultBlendFraction = 0.2;

/// p(t) = c0 + c1 t + c2 t^2 + c3 t^3 from (p0, v0) at t = 0 to (p1, v1) at t = T.
class CubicProfile {
 public:
  CubicProfile() = default;  ///< at rest at 0, duration 0
  /// @pre duration > 0 and everything finite (else an error). duration 0 is allowed only when
  /// p0 == p1 and v0 == v1 == 0.
  static Result<CubicProfile> create(double p0, double p1, double duration, double v0 = 0,
                                     double v1 = 0);
  /// The shortest duration within the velocity and acceleration limits (the jerk limit is not
  /// used). Rest to rest: T = max(1.5 |dp| / v, sqrt(6 |dp| / a)). With boundary velocities the
  /// smallest feasible duration is found numerically (to 1e-12 relative); |v0| or |v1| above the
  /// velocity limit is refused.
  static Result<CubicProfile> minimumTime(double p0, double p1, const ProfileLimits& limits,
                                          double v0 = 0, double v1 = 0);

  double duration() const { return duration_; }
  ProfileState at(double t) const;
  ProfilePeaks peaks() const;
  double startPosition() const { return p0_; }
  double endPosition() const { return p1_; }
  double startVelocity() const { return v0_; }
  double endVelocity() const { return v1_; }
  const std::array<double, 4>& coefficients() const { return c_; }

 private:
  double p0_ = 0, p1_ = 0, v0_ = 0, v1_ = 0, duration_ = 0;
  std::array<double, 4> c_{};
};

/// p(t) = sum c_k t^k, k = 0..5, from (p0, v0, a0) to (p1, v1, a1): the Robotics Toolbox's
/// quintic/jtraj (which uses a0 = a1 = 0).
class QuinticProfile {
 public:
  QuinticProfile() = default;
  static Result<QuinticProfile> create(double p0, double p1, double duration, double v0 = 0,
                                       double v1 = 0, double a0 = 0, double a1 = 0);
  /// Shortest duration within velocity, acceleration and jerk limits. Rest to rest:
  /// T = max(1.875 |dp| / v, sqrt(5.7735 |dp| / a), cbrt(60 |dp| / j)); numerically otherwise.
  static Result<QuinticProfile> minimumTime(double p0, double p1, const ProfileLimits& limits,
                                            double v0 = 0, double v1 = 0, double a0 = 0,
                                            double a1 = 0);

  double duration() const { return duration_; }
  ProfileState at(double t) const;
  ProfilePeaks peaks() const;
  double startPosition() const { return p0_; }
  double endPosition() const { return p1_; }
  double startVelocity() const { return v0_; }
  double endVelocity() const { return v1_; }
  double startAcceleration() const { return a0_; }
  double endAcceleration() const { return a1_; }
  const std::array<double, 6>& coefficients() const { return c_; }

 private:
  double p0_ = 0, p1_ = 0, v0_ = 0, v1_ = 0, a0_ = 0, a1_ = 0, duration_ = 0;
  std::array<double, 6> c_{};
};

/// Linear segment with parabolic blends (trapezoidal velocity), rest to rest: constant
/// acceleration for the blend time tb, cruise at V, constant deceleration for tb.
/// V = dp / (T - tb), a = V / tb. tb = T / 2 is the triangular profile.
class LspbProfile {
 public:
  LspbProfile() = default;
  /// The report's LSPBTrajectory: a given duration and blend time. Refused with the reason when
  /// the blend cannot work: tb <= 0, or tb > T / 2 (the blends would overlap).
  static Result<LspbProfile> withBlend(double p0, double p1, double duration, double blend);
  /// Minimum time under |v| <= max_velocity, |a| <= max_acceleration: trapezoidal when
  /// |dp| >= v^2 / a (T = |dp| / v + v / a), otherwise triangular (T = 2 sqrt(|dp| / a)).
  static Result<LspbProfile> minimumTime(double p0, double p1, const ProfileLimits& limits);

  /// The same shape stretched (or compressed) in time to `duration` > 0: the blend scales with
  /// it, the velocity by T / T', the acceleration by (T / T')^2.
  LspbProfile timeScaled(double duration) const;

  double duration() const { return duration_; }
  double blendTime() const { return blend_; }          ///< s
  double cruiseVelocity() const { return velocity_; }  ///< signed
  double blendAcceleration() const { return accel_; }  ///< signed
  bool triangular() const { return 2 * blend_ >= duration_; }
  ProfileState at(double t) const;
  ProfilePeaks peaks() const;
  double startPosition() const { return p0_; }
  double endPosition() const { return p1_; }

 private:
  double p0_ = 0, p1_ = 0, duration_ = 0, blend_ = 0, velocity_ = 0, accel_ = 0;
};

/// Jerk-limited double-S profile, rest to rest, seven phases (Biagiotti & Melchiorri,
/// "Trajectory Planning for Automatic Machines and Robots", section 3.4): jerk +j, 0, -j,
/// cruise, -j, 0, +j. Phases of zero length drop out (no cruise when the distance is short, no
/// constant-acceleration phase when the acceleration limit is not reached).
class SCurveProfile {
 public:
  SCurveProfile() = default;
  /// Minimum time under velocity, acceleration and jerk limits (all finite and > 0).
  static Result<SCurveProfile> minimumTime(double p0, double p1, const ProfileLimits& limits);
  /// The minimum-time profile stretched uniformly in time to a longer duration (phase
  /// proportions kept; v, a, j scale by k, k^2, k^3 with k = Tmin / T). Refused when duration
  /// is shorter than the minimum time.
  static Result<SCurveProfile> withDuration(double p0, double p1, double duration,
                                            const ProfileLimits& limits);
  /// Uniform time scaling to any duration > 0 (shorter than the minimum exceeds the limits).
  SCurveProfile timeScaled(double duration) const;
  /// The same shape in time (phases, duration) moving from p0 to p1 instead: velocity,
  /// acceleration and jerk scale by |p1 - p0| / |endPosition() - startPosition()|. The phase
  /// synchronisation of a PTP move: every joint follows one normalised shape. @pre this
  /// profile moves (start != end).
  SCurveProfile withEnds(double p0, double p1) const;

  double duration() const { return duration_; }
  /// Phase lengths of the unscaled profile's halves [s]: jerk phase Tj, acceleration phase Ta
  /// (including its two jerk phases), cruise Tv, times the current time scale.
  double jerkTime() const { return tj_ / scale_; }
  double accelerationTime() const { return ta_ / scale_; }
  double cruiseTime() const { return tv_ / scale_; }
  double peakVelocity() const { return vlim_ * scale_; }               ///< magnitude
  double peakAcceleration() const { return alim_ * scale_ * scale_; }  ///< magnitude
  double jerk() const { return jmax_ * scale_ * scale_ * scale_; }     ///< magnitude
  ProfileState at(double t) const;
  ProfilePeaks peaks() const;
  double startPosition() const { return p0_; }
  double endPosition() const { return p1_; }

 private:
  ProfileState atUnscaled(double t) const;
  double p0_ = 0, p1_ = 0, sign_ = 1;
  double tj_ = 0, ta_ = 0, tv_ = 0, jmax_ = 0, alim_ = 0, vlim_ = 0;
  double base_duration_ = 0, duration_ = 0, scale_ = 1;  // scale_ = base / duration
};

/// Any of them, as a value. A JerkProfile reports its type as SCurve (it is the S-curve with
/// boundary states).
class Profile {
 public:
  Profile() = default;                  ///< a cubic at rest at 0, duration 0
  Profile(CubicProfile p) : v_(p) {}    // NOLINT(google-explicit-constructor)
  Profile(QuinticProfile p) : v_(p) {}  // NOLINT(google-explicit-constructor)
  Profile(LspbProfile p) : v_(p) {}     // NOLINT(google-explicit-constructor)
  Profile(SCurveProfile p) : v_(p) {}   // NOLINT(google-explicit-constructor)
  Profile(JerkProfile p) : v_(p) {}     // NOLINT(google-explicit-constructor)

  ProfileType type() const {
    return v_.index() == 4 ? ProfileType::SCurve : static_cast<ProfileType>(v_.index());
  }
  double duration() const;
  ProfileState at(double t) const;
  ProfilePeaks peaks() const;
  double startPosition() const;
  double endPosition() const;
  /// Smallest and largest position over [0, duration()] (exact).
  std::pair<double, double> positionRange() const;
  using Variant =
      std::variant<CubicProfile, QuinticProfile, LspbProfile, SCurveProfile, JerkProfile>;
  const Variant& variant() const { return v_; }

 private:
  Variant v_;
};

}  // namespace pickplace
