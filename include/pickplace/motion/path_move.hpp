#pragma once
// A rounded joint path (corner_path.hpp) timed as one path, rest to rest, by time-optimal path
// parameterisation (path_parameterization.hpp, TOPP-RA) under the joint velocity and
// acceleration limits. The arm runs exactly the geometric path: q(t) = path(s(t)), with s(t)
// the parameterisation's piecewise quadratic (constant sddot between grid points), so what a
// check of the geometry found free is what runs.
//
// The grid is chosen by the geometry, not by a nominal time: every piece boundary is a grid
// point, the straight pieces are stepped by arc length (at most length / 200 apart), the
// blends by their curvature too (the tangent turns by at most 0.05 rad from one point to the
// next, at least 12 intervals a blend). The parameterisation keeps 0.998 of every limit at the
// grid points; between them the joints' speed and acceleration follow the geometry, so every
// interval of a blend is checked at 8 points inside (of a straight piece at its ends, where its
// peaks are: dq/ds is constant there, the path acceleration too within an interval, and the
// path speed linear), and an interval where some joint goes over a limit
// is halved and the path parameterised again (up to 4 rounds). Whatever is still over after
// that slows the whole timing uniformly by the factor that brings it back (velocity / f,
// acceleration / f^2). Jerk is not limited: the acceleration steps at the grid points.
#include <memory>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/corner_path.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/path_parameterization.hpp"

namespace pickplace {

class PathMove {
 public:
  /// `path` timed under |qd_j| <= max_velocity_j and |qdd_j| <= max_acceleration_j (rad/s,
  /// rad/s^2, > 0), from rest to rest. Errors as parameterizePath's.
  static Result<PathMove> create(std::shared_ptr<const CornerPath> path,
                                 const JointVector& max_velocity,
                                 const JointVector& max_acceleration);

  double duration() const { return timing_.duration() * slowdown_; }  ///< s
  JointState at(double t) const;  ///< held at the ends outside [0, duration]
  /// qd and qdd at t, the same numbers as at()'s, without q and the jerk (the check between
  /// the grid points).
  void rateAt(double t, JointVector& qd, JointVector& qdd) const;
  JointVector start() const { return path_->start(); }
  JointVector end() const { return path_->end(); }
  const CornerPath& path() const { return *path_; }
  const PathTiming& timing() const { return timing_; }
  /// >= 1: how much the timing was slowed after the check between the grid points.
  double slowdown() const { return slowdown_; }
  /// Which limit binds where along the path (s in rad of the path parameter).
  std::vector<PathBindingSpan> bindings() const { return timing_.bindingSpans(); }

 private:
  std::shared_ptr<const CornerPath> path_;
  PathTiming timing_;
  double slowdown_ = 1;
};

/// The grid points of a rounded path as PathMove uses them (exposed for tests and benchmarks).
std::vector<double> pathGrid(const CornerPath& path);

}  // namespace pickplace
