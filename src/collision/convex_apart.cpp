// The distance of a box from a box and of a cylinder from a box, apart. See
// collision/convex_pair.hpp.
//
// Two convex solids apart have a closest pair of points of which one lies on an edge of a box
// (a vertex is on an edge; two parallel faces have a closest pair at a corner of one), or else
// in the interior of a box face, with the other solid's support point in the face's normal
// direction opposite it. So the distance is the least of the box edges' distances to the other
// solid (closed forms: segment to box, segment to cylinder) and of that face gap where the
// support point lies over the face. The face of the largest gap is tried first: it is the one
// answer among the faces, and the largest gap (with the other lower bounds) ends the edges'
// search as soon as one reaches it.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "collision/convex_pair.hpp"

namespace pickplace::convex {
namespace {

/// Edges within this of the lower bound end the search, m.
constexpr double kReached = 1e-12;
/// A separating plane's gap within this of the distance between the pair of points it comes
/// from proves them the nearest pair, m (the root found along an edge lies within about 1e-9 m
/// of it: measured 1.5e-9 m on the shelf cell's wrist near a wall's edge).
constexpr double kCertified = 1e-7;

/// The sign of x, 0 for 0: the middle of a support set that is an edge or a face.
double signOrZero(double x) {
  return static_cast<double>((x > 0) - (x < 0));
}

/// Calls edge(p0, p1, i) for the 12 edges of the box [-h, h] (in its own frame, along axis i)
/// until it returns true.
template <class Edge>
void forEachEdge(const Vector3& h, Edge&& edge) {
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    for (const double sj : {-1.0, 1.0}) {
      for (const double sk : {-1.0, 1.0}) {
        Vector3 p0 = Vector3::Zero();
        p0[j] = sj * h[j];
        p0[k] = sk * h[k];
        Vector3 p1 = p0;
        p0[i] = -h[i];
        p1[i] = h[i];
        if (edge(p0, p1, i)) return;
      }
    }
  }
}

/// The gap from the faces of box A (half ha, at the origin of its frame) to box B (half hb, at
/// centre d, axes the columns of R, in A's frame), along A's axis i; `over`: B's support point
/// facing A lies over A's face (then the gap is their distance).
double faceGap(const Vector3& ha, const Vector3& d, const Rotation& R, const Vector3& hb, int i,
               bool& over) {
  const double toward = d[i] >= 0 ? 1.0 : -1.0;
  double extent = 0;
  Vector3 support = d;
  for (int j = 0; j < 3; ++j) {
    extent += hb[j] * std::abs(R(i, j));
    support -= toward * signOrZero(R(i, j)) * hb[j] * R.col(j);
  }
  const double gap = toward * d[i] - ha[i] - extent;
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  over = std::abs(support[j]) <= ha[j] && std::abs(support[k]) <= ha[k];
  return gap;
}

/// The gap between the box [-half, half] and the solid cylinder of `radius` about the axis from
/// a along the unit u for `length` (both in the box's frame) along the line from the
/// cylinder's point nearest to `p`, a point of the box, to p: their supports along it. Where it
/// is positive the line's normal plane separates them, so it is a lower bound on their distance
/// and the line's length an upper one; where the two lie within kCertified of each other the gap
/// is returned (p and that point are then the nearest pair), otherwise nullopt.
std::optional<double> edgeCertificate(const Vector3& p, const Vector3& a, const Vector3& u,
                                      double length, double radius, const Vector3& half) {
  const Vector3 w = p - a;
  const double z = w.dot(u);
  Vector3 radial = w - z * u;
  const double rho = radial.norm();
  if (rho > radius) radial *= radius / rho;
  const Vector3 q = a + std::clamp(z, 0.0, length) * u + radial;  // the cylinder's nearest to p
  const double distance = (p - q).norm();
  if (!(distance > 1e-12)) return std::nullopt;
  const Vector3 normal = (p - q) / distance;  // from the cylinder towards the box
  const double box_least = -half.dot(normal.cwiseAbs());
  const Vector3 centre = a + 0.5 * length * u;
  const double cylinder_most =
      normal.dot(centre) + 0.5 * length * std::abs(u.dot(normal)) + radius * u.cross(normal).norm();
  const double gap = box_least - cylinder_most;
  if (!(gap > 0) || distance - gap > kCertified) return std::nullopt;
  return gap;
}

}  // namespace

double boxBoxDistance(const Pose& X_WA, const Vector3& half_a, const Pose& X_WB,
                      const Vector3& half_b, double lower) {
  const Rotation R_AB = X_WA.linear().transpose() * X_WB.linear();
  const Vector3 d_A = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  const Rotation R_BA = R_AB.transpose();
  const Vector3 d_B = -(R_BA * d_A);
  double best_gap = -std::numeric_limits<double>::infinity();
  bool best_over = false;
  for (int i = 0; i < 3; ++i) {
    bool over = false;
    const double a = faceGap(half_a, d_A, R_AB, half_b, i, over);
    if (a > best_gap) best_gap = a, best_over = over;
    const double b = faceGap(half_b, d_B, R_BA, half_a, i, over);
    if (b > best_gap) best_gap = b, best_over = over;
  }
  if (best_gap > 0 && best_over) return best_gap;
  lower = std::max(lower, best_gap);
  double best = std::numeric_limits<double>::infinity();
  // A's edges in B's frame against B, then B's in A's against A.
  forEachEdge(half_a, [&](const Vector3& p0, const Vector3& p1, int) {
    best = std::min(best, segmentBoxDistance(R_BA * p0 + d_B, R_BA * p1 + d_B, half_b));
    return best <= lower + kReached;
  });
  if (best <= lower + kReached) return best;
  forEachEdge(half_b, [&](const Vector3& p0, const Vector3& p1, int) {
    best = std::min(best, segmentBoxDistance(R_AB * p0 + d_A, R_AB * p1 + d_A, half_a));
    return best <= lower + kReached;
  });
  return best;
}

std::optional<double> cylinderBoxDistance(const Vector3& a, const Vector3& b, double radius,
                                          const Pose& X_WB, const Vector3& half, double lower,
                                          bool prove_apart) {
  const Rotation& R = X_WB.linear();
  const Vector3 a_B = R.transpose() * (a - X_WB.translation());
  const Vector3 b_B = R.transpose() * (b - X_WB.translation());
  const Vector3 c = (a_B + b_B) / 2;
  const double length = (b_B - a_B).norm();
  const Vector3 u = length > 0 ? Vector3((b_B - a_B) / length) : Vector3::UnitZ();
  const double h = length / 2;
  // The box's faces: the gap along each axis, and whether the cylinder's support point facing
  // the box lies over the face.
  double best_gap = -std::numeric_limits<double>::infinity();
  bool best_over = false;
  for (int i = 0; i < 3; ++i) {
    const double toward = c[i] >= 0 ? 1.0 : -1.0;
    const double along = u[i];
    const double gap = toward * c[i] - h * std::abs(along) - radius * sineToAxis(u, i) - half[i];
    if (gap <= best_gap) continue;
    Vector3 down = Vector3::Zero();  // from the cylinder towards the face
    down[i] = -toward;
    Vector3 support = c + signOrZero(down.dot(u)) * h * u;
    const Vector3 rim = down - down.dot(u) * u;
    if (rim.norm() > 1e-12) support += radius * rim.normalized();
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    best_gap = gap;
    best_over = std::abs(support[j]) <= half[j] && std::abs(support[k]) <= half[k];
  }
  if (best_gap > 0 && best_over) return best_gap;
  // The cylinder's axis separates them when the box's extent along it misses the axis' span.
  const double axis_gap = std::abs(u.dot(c)) - h - half.dot(u.cwiseAbs());
  lower = std::max({lower, best_gap, axis_gap});
  // Not known to be apart: FCL answers, or the edges are searched all the same and the nearest
  // pair they give must prove it (edgeCertificate). Apart, no face's interior is nearest (its
  // gap would be positive), so an edge is.
  const bool known_apart = lower > 0;
  if (!known_apart && !prove_apart) return std::nullopt;
  // An edge is nearest only to points in its normal cone, beyond both its faces' planes: the
  // cylinder must reach past both (its extent along each axis). The others are left out.
  Vector3 extent;
  for (int i = 0; i < 3; ++i) {
    extent[i] = h * std::abs(u[i]) + radius * sineToAxis(u, i);
  }
  auto reaches = [&](int axis, double side) {
    return side * c[axis] + extent[axis] >= half[axis] - kReached;
  };
  // Branch and bound over the edges: each edge's distance to the capsule around the cylinder is
  // a lower bound on its distance to the cylinder (a search off the side); the edges are
  // measured nearest bound first, until the next bound lies beyond the least found.
  struct Edge {
    Vector3 p0, p1;
    double bound;
  };
  std::array<Edge, 12> edges;
  size_t n = 0;
  forEachEdge(half, [&](const Vector3& p0, const Vector3& p1, int i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (reaches(j, p0[j] > 0 ? 1.0 : -1.0) && reaches(k, p0[k] > 0 ? 1.0 : -1.0)) {
      edges[n++] = {p0, p1, segmentDistance(p0, p1, a_B, b_B) - radius};
    }
    return false;
  });
  if (n == 0) return std::nullopt;  // no edge reached (only by rounding): FCL answers
  std::sort(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(n),
            [](const Edge& x, const Edge& y) { return x.bound < y.bound; });
  double best = std::numeric_limits<double>::infinity();
  Vector3 nearest = Vector3::Zero();  // on the box, in its frame
  for (size_t e = 0; e < n; ++e) {
    const Edge& edge = edges[e];
    if (edge.bound >= best || (known_apart && best <= lower + kReached)) break;
    double t = 0;
    const double d = segmentCylinderDistance(edge.p0, edge.p1, a_B, b_B, radius, &t);
    if (d < best) best = d, nearest = edge.p0 + t * (edge.p1 - edge.p0);
  }
  if (known_apart) return best;
  return edgeCertificate(nearest, a_B, u, length, radius, half);
}

}  // namespace pickplace::convex
