#include "convex_pair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pickplace::convex {
namespace {

/// How far p lies outside [-h, h] along each axis (signed, 0 inside).
Vector3 excess(const Vector3& p, const Vector3& h) {
  return p - p.cwiseMax(-h).cwiseMin(h);
}

bool sweptCore(Primitive::Kind kind) {
  return kind == Primitive::Kind::Capsule || kind == Primitive::Kind::Sphere;
}

PairMeasure fromSigned(double signed_distance) {
  return signed_distance >= 0 ? PairMeasure{signed_distance, 0} : PairMeasure{0, -signed_distance};
}

/// A swept core (capsule, sphere) against a box.
PairMeasure sweptAgainstBox(const Primitive& p, const Pose& X_WB, const Vector3& half) {
  const Rotation& R = X_WB.linear();
  const Vector3 a = R.transpose() * (p.a - X_WB.translation());
  const Vector3 b = R.transpose() * (p.b - X_WB.translation());
  // Rounding leaves a segment through the box some 1e-17 m away from it.
  const double core = segmentBoxDistance(a, b, half);
  if (core > 1e-12) return fromSigned(core - p.radius);
  return {0, p.radius + segmentBoxPenetration(a, b, half)};
}

}  // namespace

double segmentBoxDistance(const Vector3& a, const Vector3& b, const Vector3& h) {
  // f(t) = |excess(a + t d)|^2 is convex and piecewise quadratic in t, so f' is piecewise linear
  // and nondecreasing with kinks where a coordinate crosses a face plane: its root is found
  // exactly between the two kinks where its sign changes.
  const Vector3 d = b - a;
  auto slope = [&](double t) { return excess(a + t * d, h).dot(d); };
  std::array<double, 8> knots{};
  size_t n = 0;
  knots[n++] = 0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    for (const double plane : {-h[i], h[i]}) {
      const double t = (plane - a[i]) / d[i];
      if (t > 0 && t < 1) knots[n++] = t;
    }
  }
  for (size_t i = 2; i < n; ++i) {  // at most six: insertion
    for (size_t j = i; j > 1 && knots[j - 1] > knots[j]; --j) std::swap(knots[j - 1], knots[j]);
  }
  knots[n++] = 1;
  double t = 1;
  double t_prev = 0, s_prev = slope(0);
  if (s_prev >= 0) {
    t = 0;
  } else {
    for (size_t k = 1; k < n; ++k) {
      const double s = slope(knots[k]);
      if (s >= 0) {
        t = t_prev + (knots[k] - t_prev) * (-s_prev / (s - s_prev));
        break;
      }
      t_prev = knots[k];
      s_prev = s;
    }
  }
  return excess(a + t * d, h).norm();
}

double segmentBoxPenetration(const Vector3& a, const Vector3& b, const Vector3& h) {
  double least = std::numeric_limits<double>::infinity();
  auto along = [&](const Vector3& n) {
    const double extent = h.dot(n.cwiseAbs());
    const double pa = n.dot(a), pb = n.dot(b);
    least = std::min({least, extent - std::min(pa, pb), std::max(pa, pb) + extent});
  };
  const Vector3 d = b - a;
  const double length = d.norm();
  for (int i = 0; i < 3; ++i) {
    along(Vector3::Unit(i));
    const Vector3 c = Vector3::Unit(i).cross(d);
    const double norm = c.norm();
    if (norm > 1e-9 * length) along(c / norm);
  }
  return std::max(least, 0.0);
}

double pointCylinderDistance(const Vector3& p, const Vector3& a, const Vector3& u, double length,
                             double radius) {
  const Vector3 w = p - a;
  const double z = w.dot(u);
  const double rho = std::sqrt(std::max(0.0, w.squaredNorm() - z * z));
  const double dz = std::max({0.0, -z, z - length});
  const double dr = std::max(0.0, rho - radius);
  return std::sqrt(dz * dz + dr * dr);
}

double segmentCylinderDistance(const Vector3& p0, const Vector3& p1, const Vector3& a,
                               const Vector3& b, double radius) {
  // The distance to a convex solid is convex along the segment: a golden-section search for its
  // least, to 1e-10 of the segment (the distance then within 1e-10 times the segment's length
  // of the least).
  const double length = (b - a).norm();
  const Vector3 u = length > 0 ? Vector3((b - a) / length) : Vector3::UnitZ();
  const Vector3 d = p1 - p0;
  auto f = [&](double t) { return pointCylinderDistance(p0 + t * d, a, u, length, radius); };
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0, hi = 1;
  double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  while (hi - lo > 1e-10) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(x2);
    }
    if (f1 == 0 || f2 == 0) return 0;  // it meets the cylinder
  }
  return std::min({f1, f2, f(0), f(1)});
}

double segmentDistance(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1) {
  const Vector3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= 1e-18 && e <= 1e-18) return r.norm();
  if (a <= 1e-18) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= 1e-18) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-18 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

double boxBoxSeparation(const Pose& X_WA, const Vector3& half_a, const Pose& X_WB,
                        const Vector3& half_b) {
  // In A's frame: B's axes are the columns of R, its centre T.
  const Rotation R = X_WA.linear().transpose() * X_WB.linear();
  const Vector3 T = X_WA.linear().transpose() * (X_WB.translation() - X_WA.translation());
  double largest = -std::numeric_limits<double>::infinity();
  auto along = [&](const Vector3& n) {  // n: a unit vector in A's frame
    const double reach = half_a.dot(n.cwiseAbs()) + half_b.dot((R.transpose() * n).cwiseAbs());
    largest = std::max(largest, std::abs(T.dot(n)) - reach);
  };
  for (int i = 0; i < 3; ++i) {
    along(Vector3::Unit(i));
    along(R.col(i));
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vector3 c = Vector3::Unit(i).cross(R.col(j));
      const double norm = c.norm();
      if (norm > 1e-9) along(c / norm);  // parallel edges: the face normals cover them
    }
  }
  return largest;
}

/// The capsule inside a cylinder: its axis shortened by the capsule's radius at both ends, the
/// radius the cylinder's or half its length, whichever is less.
Primitive innerCapsule(const Primitive& cylinder) {
  Primitive inner = cylinder;
  inner.kind = Primitive::Kind::Capsule;
  const Vector3 axis = cylinder.b - cylinder.a;
  const double length = axis.norm();
  inner.radius = std::min(cylinder.radius, length / 2);
  if (length > 0) {
    const Vector3 step = axis * (inner.radius / length);
    inner.a = cylinder.a + step;
    inner.b = cylinder.b - step;
  }
  return inner;
}

/// Rounding and the search leave a segment through a solid this far from it, m.
constexpr double kCoreTouch = 1e-8;

/// A swept core (capsule, sphere) against a cylinder: exact while the core stays outside it.
/// Inside, the depth is at least the radius: a contact answer takes that, the others FCL's.
std::optional<PairMeasure> sweptAgainstCylinder(const Primitive& swept, const Primitive& cylinder,
                                                Answer answer, double tolerance) {
  const double core =
      segmentCylinderDistance(swept.a, swept.b, cylinder.a, cylinder.b, cylinder.radius);
  if (core > kCoreTouch) return fromSigned(core - swept.radius);
  if (answer == Answer::Contact && swept.radius > tolerance) return PairMeasure{0, swept.radius};
  return std::nullopt;
}

std::optional<PairMeasure> measure(const Primitive& p, const Primitive& q, Answer answer,
                                   double tolerance) {
  using Kind = Primitive::Kind;
  if (p.kind == Kind::Cylinder || q.kind == Kind::Cylinder) {
    const bool p_cylinder = p.kind == Kind::Cylinder;
    const Primitive& cylinder = p_cylinder ? p : q;
    const Primitive& other = p_cylinder ? q : p;
    if (sweptCore(other.kind)) return sweptAgainstCylinder(other, cylinder, answer, tolerance);
    // A box or another cylinder. The cylinder's bounding capsule (its axis swept by its radius)
    // holds it: a distance no larger, a depth no smaller. Where that capsule is not deeper than
    // the tolerance, neither is the cylinder; where the capsule inside it is, so is the
    // cylinder. Between, only FCL knows.
    if (answer == Answer::Exact) return std::nullopt;
    Primitive outer_capsule = cylinder;
    outer_capsule.kind = Kind::Capsule;
    const std::optional<PairMeasure> outer = measure(outer_capsule, other, Answer::Bounds, tolerance);
    if (outer && outer->depth <= tolerance) return outer;
    if (answer != Answer::Contact) return std::nullopt;
    const std::optional<PairMeasure> inner =
        measure(innerCapsule(cylinder), other, Answer::Contact, tolerance);
    if (inner && inner->depth > tolerance) return inner;
    return std::nullopt;
  }
  if (sweptCore(p.kind) && sweptCore(q.kind)) {
    return fromSigned(segmentDistance(p.a, p.b, q.a, q.b) - p.radius - q.radius);
  }
  if (sweptCore(p.kind)) return sweptAgainstBox(p, *q.X_WC, q.half);
  if (sweptCore(q.kind)) return sweptAgainstBox(q, *p.X_WC, p.half);
  const double separation = boxBoxSeparation(*p.X_WC, p.half, *q.X_WC, q.half);
  if (separation <= 0) return PairMeasure{0, -separation};
  if (answer == Answer::Exact) return std::nullopt;  // apart: the exact distance is GJK's (FCL)
  return PairMeasure{separation, 0};
}

}  // namespace pickplace::convex
