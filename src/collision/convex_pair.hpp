#pragma once
// Closed-form distances and penetration depths between the convex primitives the arm's
// collision model is made of: capsules and spheres (a segment or a point swept by a radius) and
// boxes; a capsule or sphere against a cylinder by a search along its segment; two boxes apart,
// and a cylinder apart from a box, by their faces and edges (convex_apart.cpp). FCL stays the
// fallback (a cylinder in contact with a box, two cylinders, meshes) and the reference the
// answers are tested against (tests/unit/collision_fcl_reference_test.cpp).
//
// Depths are the least translation that separates the pair, as FCL's signed distance (GJK +
// EPA) gives it, but exact: for polytope cores the least translation lies along a facet normal
// of their Minkowski difference, and those are few (a box's face normals, and its edges crossed
// with the segment or the other box's edges).
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "pickplace/core/types.hpp"

namespace pickplace::convex {

/// A primitive placed in the world. No default values: the checker lays out 32 per check and
/// sets every field itself.
struct Primitive {
  enum class Kind : std::uint8_t { Capsule, Sphere, Box, Cylinder };
  Kind kind;
  /// Capsule: its segment; sphere: a = b = the centre; cylinder: the ends of its axis.
  Vector3 a, b;
  double radius;  ///< capsule, sphere, cylinder, m
  /// Box: its centre frame (its edges along the frame's axes), cylinder: its centre frame (the
  /// axis along z); unused for a capsule and a sphere.
  const Pose* X_WC;
  Vector3 half;  ///< box: half the edges, m
};

/// sqrt(1 - u[i]^2) for a unit vector u (the sine of its angle to axis i), from the other two
/// components: 1 - u[i]^2 cancels near |u[i]| = 1 and errs by up to about 1.5e-8 there (0.2 nm
/// on the rim of a 15 mm link standing upright, more than a sample's motion: found as a tie the
/// planner's collision pass passed over, docs/collision.md).
inline double sineToAxis(const Vector3& u, int i) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  return std::sqrt(u[j] * u[j] + u[k] * u[k]);
}

/// A pair's answer, m: the distance (0 when they meet) and the penetration depth (0 apart).
struct PairMeasure {
  double distance = 0;
  double depth = 0;
};

/// The distance between segment a-b and the box [-h, h] (a, b in the box's frame), m; 0 when
/// they meet. `closest`: where on the segment it is least (0 at a, 1 at b).
double segmentBoxDistance(const Vector3& a, const Vector3& b, const Vector3& h,
                          double* closest = nullptr);

/// The least translation that moves segment a-b out of the box [-h, h] it meets, m (along a
/// face normal or a box edge crossed with the segment).
double segmentBoxPenetration(const Vector3& a, const Vector3& b, const Vector3& h);

/// The distance between point p and the solid cylinder of `radius` about the axis from a along
/// the unit vector u for `length`, m; 0 inside.
double pointCylinderDistance(const Vector3& p, const Vector3& a, const Vector3& u, double length,
                             double radius);

/// The distance between segment p0-p1 and the solid cylinder of `radius` about the axis a-b, m
/// (where the nearest point is not on its side, the root of its slope along the segment, to
/// 1e-12 of it); 0 when they meet. `closest`: where on the segment it is least (0 at p0, 1 at p1).
double segmentCylinderDistance(const Vector3& p0, const Vector3& p1, const Vector3& a,
                               const Vector3& b, double radius, double* closest = nullptr);

/// The distance between segments p0-p1 and q0-q1, m (Ericson, "Real-Time Collision Detection",
/// 5.1.9); `s`, `t`: where on each it is least (0 at the first end, 1 at the second).
double segmentDistance(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1,
                       double* s = nullptr, double* t = nullptr);

/// The largest separation of two boxes over the 15 axes of the separating-axis test (their face
/// normals and their edges crossed), m: > 0 they are apart and it is a lower bound on their
/// distance; <= 0 they overlap and minus it is their penetration depth, exactly.
double boxBoxSeparation(const Pose& X_WA, const Vector3& half_a, const Pose& X_WB,
                        const Vector3& half_b);

/// The distance between two boxes apart, m, exactly (to 1e-12): the face gap where the other's
/// support point lies over the face, else the least over the edges of both (segment to box).
/// `lower`: a lower bound on it, their separating-axis gap (boxBoxSeparation > 0).
double boxBoxDistance(const Pose& X_WA, const Vector3& half_a, const Pose& X_WB,
                      const Vector3& half_b, double lower);

/// The distance between the solid cylinder of `radius` about the axis a-b and the box [-half,
/// half] at X_WB, m, exactly (to 1e-12 as segmentCylinderDistance), where a plane is known to
/// separate them: a box face's, the cylinder axis', or `lower` > 0, a lower bound such as the
/// distance of the capsule around the cylinder. nullopt where none is (in contact, or nearly).
/// `prove_apart`: where none is, the edges are searched all the same, and the nearest pair of an
/// edge and the cylinder they give proves them apart where the plane normal to the line between
/// the two points separates them (their supports along it): then the gap of the supports, a
/// lower bound within 1e-7 m of the distance; nullopt where that fails too.
std::optional<double> cylinderBoxDistance(const Vector3& a, const Vector3& b, double radius,
                                          const Pose& X_WB, const Vector3& half, double lower,
                                          bool prove_apart = false);

/// A lower bound on the signed distance of the solid cylinder of `radius` about the axis a-b
/// and the box [-half, half] at X_WB, m (negative: minus an upper bound on the penetration
/// depth): the largest gap between their supports over a few directions (the box's face
/// normals, the cylinder's axis, the axis crossed with the box's edges, the line between their
/// centres). The signed distance is the largest such gap over every direction.
double cylinderBoxSeparation(const Vector3& a, const Vector3& b, double radius, const Pose& X_WB,
                             const Vector3& half);

/// What a measure must give.
enum class Answer : std::uint8_t {
  /// The distance and the depth, exactly.
  Exact,
  /// Exact, except for a pair whose bound lies beyond `beyond` (farther than a check asks, or
  /// than the least distance found so far): that bound, a distance no larger than the exact
  /// one. The least distances and the hits come out as Exact's.
  Bounds,
  /// Whether they touch deeper than the tolerance, and nothing else for sure: a bound that
  /// decides it (a depth beyond the tolerance may be less than the exact one, a distance less).
  Contact,
  /// As Bounds, and a pair in contact or nearly, that FCL would measure, may be given a lower
  /// bound on its signed distance (a distance no larger, a depth no smaller) where that bound
  /// is not deeper than the tolerance: only the hits are exact. For the margins of line checks.
  Margin,
  /// As Bounds, and a pair known to touch deeper than the tolerance may be given a lower bound
  /// on its depth: which pairs are hits comes out exact, their depths need not (a router's
  /// clearance, of which only the sign counts in contact).
  HitsBounded,
  /// As HitsBounded, for a clearance of which only the sign counts in contact (the router's): a
  /// cylinder against a box that no plane is known to separate is proven apart where it can be
  /// (cylinderBoxDistance's prove_apart), and where that fails and the capsule inside it is not
  /// deeper than the tolerance either, answered as touching (distance 0, depth 0): no larger
  /// than its distance, though a hit may come out as touching and a pair a few nanometres apart
  /// as well. Which pairs are apart, and their distances, come out as Bounds'.
  Sign,
};

/// The pair measured in closed form, or nullopt where FCL must answer: a capsule or sphere whose
/// core meets a cylinder (but for Contact and HitsBounded); a cylinder against a box not known
/// to be apart, or against a cylinder (Exact; for Bounds within `beyond`; for Contact where
/// neither the capsule around nor the one inside decides and no edge proves them apart, for
/// Margin where no edge does; for HitsBounded where the one inside is not deeper than the
/// tolerance either; for Sign never against a box).
std::optional<PairMeasure> measure(const Primitive& p, const Primitive& q, Answer answer,
                                   double tolerance,
                                   double beyond = std::numeric_limits<double>::infinity());

}  // namespace pickplace::convex
