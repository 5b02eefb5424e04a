#pragma once
// Time-optimal parameterisation of a joint path (TOPP-RA: Pham & Pham, "A new approach to
// time-optimal path parameterization based on reachability analysis", 2018).
//
// The path is given at grid points s_0 < s_1 < ... < s_N of any monotone parameter s (the TCP
// path length, a fraction in [0, 1], ...): q(s_i), q'(s_i) = dq/ds and q''(s_i) = d2q/ds2. With
// x = sdot^2 and u = sddot, every limit at a grid point is linear in (u, x):
//   joint velocity       |q'_j| sqrt(x) <= v_j            ->  x <= (v_j / q'_j)^2
//   joint acceleration   |q'_j u + q''_j x| <= a_j
//   path velocity        sqrt(x) <= v_s                   ->  x <= v_s^2
//   path acceleration    |u| <= a_s
// and u is constant over each interval, so x_{i+1} = x_i + 2 (s_{i+1} - s_i) u_i. Every
// interval's u is held to the limits of both its end points, so the piecewise constant path
// acceleration is feasible at every grid point from either side. A backward pass computes the
// controllable sets [x_lo_i, x_hi_i] (from where the end state can still be reached) by a
// 2-variable linear program per grid point; the forward pass then takes, from the start, the
// largest u that stays in the next controllable set. Velocity and acceleration only: a jerk
// limit is not part of this parameterisation.
//
// Units: whatever s is in (m, rad, a fraction); q in rad. v_j [rad/s], a_j [rad/s^2], v_s
// [s-units/s], a_s [s-units/s^2], t [s].
#include <span>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/motion/joint_move.hpp"

namespace pickplace {

/// A joint path at its grid points (all four vectors the same length, at least 2; s strictly
/// increasing).
struct GridPath {
  std::vector<double> s;         ///< path parameter at each grid point
  std::vector<JointVector> q;    ///< rad
  std::vector<JointVector> dq;   ///< dq/ds [rad per s-unit]
  std::vector<JointVector> ddq;  ///< d2q/ds2 [rad per s-unit^2]
};

/// The limits a parameterisation keeps. Joint limits symmetric and > 0 (infinite: none).
struct PathLimits {
  JointVector max_velocity = JointVector::Constant(INFINITY);      ///< rad/s
  JointVector max_acceleration = JointVector::Constant(INFINITY);  ///< rad/s^2
  double max_path_velocity = INFINITY;                             ///< |sdot| [s-units/s]
  double max_path_acceleration = INFINITY;                         ///< |sddot| [s-units/s^2]
  /// Optional cap of sdot^2 at each grid point (empty: none; else one per grid point, >= 0).
  std::vector<double> max_x;
  double start_rate = 0;  ///< sdot at s_0 (0: from rest)
  double end_rate = 0;    ///< sdot at s_N (0: to rest)
};

/// Which limit binds at a grid point.
struct PathBinding {
  enum class Kind : unsigned char {
    None,               ///< nothing within 1e-6 of its limit
    JointVelocity,      ///< joint `joint`'s velocity limit
    JointAcceleration,  ///< joint `joint`'s acceleration limit
    PathVelocity,       ///< the path speed limit
    PathAcceleration,   ///< the path acceleration limit
    Cap,                ///< the caller's max_x
    Boundary,           ///< the start or end rate
  };
  Kind kind = Kind::None;
  int joint = -1;  ///< 0-based, for the joint kinds
  /// "joint 3 velocity" (1-based joint), "joint 2 acceleration", "path velocity", "path
  /// acceleration", "speed cap", "boundary", "none".
  std::string label() const;
  bool operator==(const PathBinding&) const = default;
};

/// A stretch of the path over which the same limit binds.
struct PathBindingSpan {
  double s_from = 0, s_to = 0;  ///< s-units
  PathBinding binding;
};

/// The time-optimal timing of a GridPath, and its sampler.
class PathTiming {
 public:
  double duration() const { return t_.empty() ? 0 : t_.back(); }  ///< s
  const std::vector<double>& s() const { return path_.s; }
  const std::vector<double>& times() const { return t_; }     ///< t at each grid point [s]
  const std::vector<double>& rates() const { return rate_; }  ///< sdot at each grid point
  /// sddot over each interval (one fewer than grid points).
  const std::vector<double>& accelerations() const { return u_; }
  /// The limit that binds at each grid point (the one nearest to its limit, within 1e-6):
  /// velocities at the point's sdot, accelerations under the path acceleration of the intervals
  /// on either side (accelerating, a limit binds at an interval's start; braking, at its end).
  /// Where a joint velocity and an acceleration are both at their limits, the velocity is named.
  const std::vector<PathBinding>& bindings() const { return binding_; }
  /// Consecutive grid points with the same binding merged (None included).
  std::vector<PathBindingSpan> bindingSpans() const;
  /// s, sdot, sddot at t (held outside [0, duration]).
  ProfileState pathAt(double t) const;
  /// q, qdot, qddot at t: the quintic Hermite interpolant of q in s between the grid points
  /// (values, first and second derivatives), driven by the piecewise constant sddot.
  JointState at(double t) const;

 private:
  friend Result<PathTiming> parameterizePath(const GridPath&, const PathLimits&);
  GridPath path_;
  std::vector<double> t_, rate_, u_;
  std::vector<PathBinding> binding_;
};

/// The time-optimal timing of `path` under `limits`, or why there is none: a malformed path
/// or limits (BadInput), or a path the limits cannot follow from the given start to the given
/// end (Limit, naming the grid point).
Result<PathTiming> parameterizePath(const GridPath& path, const PathLimits& limits);

// --- the 2-variable linear program of each grid point (exposed for tests) ---

/// One half-plane a u + b x <= c.
struct HalfPlane {
  double a = 0, b = 0, c = 0;
};
/// A closed interval; empty when lo > hi.
struct Interval {
  double lo = -INFINITY, hi = INFINITY;
  bool empty() const { return lo > hi; }
};
/// The range of x over the polygon of (u, x) the half-planes bound: the exact minimum and
/// maximum of x. Every pair of a lower and an upper bound of u bounds x (Fourier-Motzkin); from
/// each end of the x-only bounds, x steps to the bound of the tightest pair that does not meet
/// there, until some u exists (a few passes; all pairs where a bound is infinite or the steps
/// do not settle). Exact on parallel constraints (a pair with equal slopes is a condition on
/// x's existence, not a bound of its value). Empty when the polygon is.
Interval xRangeOf(std::span<const HalfPlane> planes);
/// The range of u at a given x.
Interval uRangeAt(std::span<const HalfPlane> planes, double x);

}  // namespace pickplace
