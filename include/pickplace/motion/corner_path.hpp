#pragma once
// A joint-space polyline with its inner corners rounded: the geometry a routed path is timed
// along as one path (planning/route.hpp, docs/routing.md).
//
// Corner k (waypoint w_k, unit directions d_in from w_{k-1} and d_out to w_{k+1}) with a blend
// length l_k > 0 is replaced by the quintic Bezier curve with control points
//   w - l d_in, w - l/2 d_in, w, w, w + l/2 d_out, w + l d_out,
// which leaves the incoming line at distance l before the corner and joins the outgoing one at
// distance l after it, with the lines' tangent and zero curvature at both ends: the path is
// curvature-continuous (C2 in s). The curve stays inside the triangle (w - l d_in, w,
// w + l d_out), its control points' convex hull, so within the joint limits when the polyline
// is, and it never comes closer to the corner's neighbours than the lines do. Each l must leave
// at least as much of both adjacent segments as it takes (l_k + l_{k+1} <= |w_{k+1} - w_k|).
//
// The parameter s is the arc length on the lines (|dq/ds| = 1) and 2.5 l times the Bezier
// parameter on a blend (|dq/ds| = 1 at its ends, less inside), so dq/ds and d2q/ds2 are
// continuous along the whole path. Units: q in rad, s in rad.
#include <array>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"

namespace pickplace {

/// The path at one s: q and its first three derivatives in s.
struct CurvePoint {
  JointVector q = JointVector::Zero();     ///< rad
  JointVector dq = JointVector::Zero();    ///< dq/ds
  JointVector ddq = JointVector::Zero();   ///< d2q/ds2 [1/rad]
  JointVector dddq = JointVector::Zero();  ///< d3q/ds3 [1/rad^2]
};

/// One stretch of the path: a straight piece of a segment or a corner's blend.
struct CornerPiece {
  double s0 = 0, s1 = 0;  ///< where it starts and ends along the path
  int corner = -1;        ///< the waypoint index it rounds; -1 on a straight piece
  /// Per joint, a bound on |dq_j/ds| over the piece (exact on a line; on a blend the
  /// hodograph's control points bound it: max(|d_in_j|, |d_out_j|)).
  JointVector speed_bound = JointVector::Zero();
  double curvature = 0;  ///< 1/rad: the largest curvature over the piece (sampled on a blend)
  // Line: q = a + (s - s0) d. Blend: power coefficients of q(u), u = (s - s0) / (s1 - s0).
  JointVector a = JointVector::Zero(), d = JointVector::Zero();
  std::array<JointVector, 6> c{JointVector::Zero(), JointVector::Zero(), JointVector::Zero(),
                               JointVector::Zero(), JointVector::Zero(), JointVector::Zero()};
};

class CornerPath {
 public:
  /// The rounded polyline. `blend` has one length per waypoint (rad; the ends' are ignored; 0:
  /// the corner is not rounded, which only a straight corner allows). Errors (BadInput): fewer
  /// than two waypoints, a segment of zero length, non-finite values, a negative blend, blends
  /// that overlap on a segment, an inner corner left sharp where the path turns.
  static Result<CornerPath> create(const std::vector<JointVector>& waypoints,
                                   const std::vector<double>& blend);

  double length() const { return pieces_.back().s1; }  ///< rad of s
  const std::vector<CornerPiece>& pieces() const { return pieces_; }
  /// The piece s falls in (clamped to the path).
  size_t pieceAt(double s) const;
  CurvePoint at(double s) const;  ///< clamped to [0, length()]
  /// dq/ds and d2q/ds2 at s on piece `piece` (s clamped to it): the same numbers as at()'s, for
  /// a caller that knows the piece and needs no more (the timing's check of a blend).
  static void slopeAt(const CornerPiece& piece, double s, JointVector& dq, JointVector& ddq);
  const JointVector& start() const { return start_; }
  const JointVector& end() const { return end_; }

 private:
  std::vector<CornerPiece> pieces_;
  JointVector start_ = JointVector::Zero(), end_ = JointVector::Zero();
};

}  // namespace pickplace
