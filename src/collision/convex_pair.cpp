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

/// A swept core (capsule, sphere) against a box; `closest`: where on the segment the distance
/// is least (0 at a, 1 at b).
PairMeasure sweptAgainstBox(const Primitive& p, const Pose& X_WB, const Vector3& half,
                            double* closest = nullptr) {
  const Rotation& R = X_WB.linear();
  const Vector3 a = R.transpose() * (p.a - X_WB.translation());
  const Vector3 b = R.transpose() * (p.b - X_WB.translation());
  // Rounding leaves a segment through the box some 1e-17 m away from it.
  const double core = segmentBoxDistance(a, b, half, closest);
  if (core > 1e-12) return fromSigned(core - p.radius);
  return {0, p.radius + segmentBoxPenetration(a, b, half)};
}

}  // namespace

double segmentBoxDistance(const Vector3& a, const Vector3& b, const Vector3& h, double* closest) {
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
  if (closest != nullptr) *closest = t;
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

namespace {

/// Where the segment comes closest to the axis at an inner point of it, the cylinder's nearest
/// point lies on its side, as its bounding capsule's does, so the capsule's distance is exact.
bool nearestOnTheSide(double s_axis) {
  return s_axis > 1e-9 && s_axis < 1 - 1e-9;
}

/// The distance between segment p0-p1 and the cylinder where its nearest point is not on the
/// side (an end disc or its rim).
double distanceOffTheSide(const Vector3& p0, const Vector3& p1, const Vector3& a, const Vector3& b,
                          double radius, double* closest = nullptr) {
  // The root of the slope along the segment: the distance to a convex solid is convex
  // along it and smooth where positive, so its slope (the unit vector from the nearest point,
  // dotted with the segment) rises monotonically through 0 at the least.
  const double length = (b - a).norm();
  const Vector3 u = length > 0 ? Vector3((b - a) / length) : Vector3::UnitZ();
  const Vector3 d = p1 - p0;
  double least = std::numeric_limits<double>::infinity();
  auto slope = [&](double t) {
    const Vector3 w = p0 + t * d - a;
    const double z = w.dot(u);
    Vector3 radial = w - z * u;
    const double rho = radial.norm();
    if (rho > radius) radial *= radius / rho;
    const Vector3 away = w - (std::clamp(z, 0.0, length) * u + radial);
    const double distance = away.norm();
    if (distance < least) {
      least = distance;
      if (closest != nullptr) *closest = t;
    }
    return distance > 0 ? away.dot(d) / distance : 0.0;
  };
  double lo = 0, hi = 1;
  double s_lo = slope(lo);
  if (least == 0 || s_lo >= 0) return least;
  double s_hi = slope(hi);
  if (least == 0 || s_hi <= 0) return least;
  // Regula falsi with the Illinois step (the end that stays is halved): superlinear.
  int kept = 0;
  double t_last = -1;
  for (int iteration = 0; iteration < 60 && hi - lo > 1e-12; ++iteration) {
    const double t = lo + (hi - lo) * (-s_lo / (s_hi - s_lo));
    const double s_t = slope(t);
    // Settled: the distance is smooth there, so a step this small changes it by ~1e-20 m.
    if (least == 0 || s_t == 0 || std::abs(t - t_last) < 1e-10) break;
    t_last = t;
    if (s_t < 0) {
      lo = t;
      s_lo = s_t;
      if (kept == -1) s_hi /= 2;
      kept = -1;
    } else {
      hi = t;
      s_hi = s_t;
      if (kept == 1) s_lo /= 2;
      kept = 1;
    }
  }
  return least;
}

}  // namespace

double segmentCylinderDistance(const Vector3& p0, const Vector3& p1, const Vector3& a,
                               const Vector3& b, double radius, double* closest) {
  double s_axis = 0;
  const double to_axis = segmentDistance(a, b, p0, p1, &s_axis, closest);
  if (nearestOnTheSide(s_axis)) return std::max(0.0, to_axis - radius);
  return distanceOffTheSide(p0, p1, a, b, radius, closest);
}

double segmentDistance(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1,
                       double* s_out, double* t_out) {
  const Vector3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (s_out != nullptr) *s_out = 0;
  if (t_out != nullptr) *t_out = 0;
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
  if (s_out != nullptr) *s_out = s;
  if (t_out != nullptr) *t_out = t;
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

double cylinderBoxSeparation(const Vector3& a, const Vector3& b, double radius, const Pose& X_WB,
                             const Vector3& half) {
  const Vector3 axis = b - a;
  const double length = axis.norm();
  const Vector3 u = length > 0 ? Vector3(axis / length) : Vector3::UnitZ();
  const Rotation& R = X_WB.linear();
  const Vector3 between = X_WB.translation() - (a + b) / 2;
  double largest = -std::numeric_limits<double>::infinity();
  auto along = [&](const Vector3& n) {  // n: a unit vector in the world
    // |u x n|, not sqrt(1 - (u.n)^2): no cancellation where the axis is nearly along n.
    const double cylinder = length / 2 * std::abs(u.dot(n)) + radius * u.cross(n).norm();
    const double box = half.dot((R.transpose() * n).cwiseAbs());
    largest = std::max(largest, std::abs(between.dot(n)) - cylinder - box);
  };
  along(u);
  for (int i = 0; i < 3; ++i) {
    along(R.col(i));
    const Vector3 c = u.cross(R.col(i));
    const double norm = c.norm();
    if (norm > 1e-9) along(c / norm);
  }
  const double apart = between.norm();
  if (apart > 1e-12) along(between / apart);
  return largest;
}

namespace {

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
/// Inside, the depth is at least the radius: a contact answer (and HitsBounded) takes that, the
/// others FCL's.
std::optional<PairMeasure> sweptAgainstCylinder(const Primitive& swept, const Primitive& cylinder,
                                                Answer answer, double tolerance, double beyond) {
  // The capsule around the cylinder: exact where the nearest point is on the side, and with
  // the capsule inside it a bound that decides most other pairs without the search.
  double s_axis = 0;
  const double to_axis =
      segmentDistance(cylinder.a, cylinder.b, swept.a, swept.b, &s_axis, nullptr);
  const PairMeasure outer = fromSigned(to_axis - swept.radius - cylinder.radius);
  const bool on_side = nearestOnTheSide(s_axis);
  if (on_side && to_axis - cylinder.radius > kCoreTouch) return outer;
  // A hit whose depth may be a bound: the capsule inside the cylinder deeper than the tolerance.
  const bool hit_bounded = answer == Answer::Contact || answer == Answer::HitsBounded;
  const bool bounds = answer == Answer::Bounds || answer == Answer::HitsBounded;
  if (answer != Answer::Exact) {
    if (bounds && outer.distance > beyond) return outer;
    if (answer == Answer::Contact && outer.depth <= tolerance) return outer;
    if (hit_bounded) {
      const Primitive inner = innerCapsule(cylinder);
      const PairMeasure in = fromSigned(segmentDistance(swept.a, swept.b, inner.a, inner.b) -
                                        swept.radius - inner.radius);
      if (in.depth > tolerance) return in;
    }
  }
  const double core =
      on_side ? 0.0 : distanceOffTheSide(swept.a, swept.b, cylinder.a, cylinder.b, cylinder.radius);
  if (core > kCoreTouch) return fromSigned(core - swept.radius);
  if (hit_bounded && swept.radius > tolerance) return PairMeasure{0, swept.radius};
  return std::nullopt;
}

}  // namespace

std::optional<PairMeasure> measure(const Primitive& p, const Primitive& q, Answer answer,
                                   double tolerance, double beyond) {
  using Kind = Primitive::Kind;
  const bool margin = answer == Answer::Margin;
  const bool sign = answer == Answer::Sign;
  const bool hits_bounded = answer == Answer::HitsBounded || sign;
  // Where a lower bound within 1e-7 m serves (a yes/no answer, a margin, a clearance's sign), a
  // cylinder near a box may be proven apart by its nearest edge pair (cylinderBoxDistance).
  const bool prove_apart = sign || margin || answer == Answer::Contact;
  // Both are Bounds with more allowed where a cylinder meets a box (below); a swept core
  // against a cylinder keeps HitsBounded (it bounds the depth by the core's).
  if (margin || hits_bounded) answer = Answer::Bounds;
  if (p.kind == Kind::Cylinder || q.kind == Kind::Cylinder) {
    const bool p_cylinder = p.kind == Kind::Cylinder;
    const Primitive& cylinder = p_cylinder ? p : q;
    const Primitive& other = p_cylinder ? q : p;
    if (sweptCore(other.kind)) {
      return sweptAgainstCylinder(other, cylinder, hits_bounded ? Answer::HitsBounded : answer,
                                  tolerance, beyond);
    }
    // A box or another cylinder. The cylinder's bounding capsule (its axis swept by its radius)
    // holds it: a distance no larger, a depth no smaller. Where that capsule lies beyond what
    // is asked, so does the cylinder; where it is not deeper than the tolerance, neither is the
    // cylinder; where the capsule inside it is, so is the cylinder. Otherwise FCL.
    Primitive outer_capsule = cylinder;
    outer_capsule.kind = Kind::Capsule;
    std::optional<PairMeasure> outer;
    if (other.kind == Kind::Box) {
      // Apart, with the capsule's nearest point off the axis at an inner point of it: that
      // point is on the cylinder's side, so the distance is the cylinder's, exactly.
      double along = 0;
      const PairMeasure capsule = sweptAgainstBox(outer_capsule, *other.X_WC, other.half, &along);
      if (capsule.distance > 0 && along > 1e-9 && along < 1 - 1e-9) return capsule;
      outer = capsule;
      if (answer == Answer::Bounds && capsule.distance > beyond) return capsule;
      if (answer == Answer::Contact && capsule.depth <= tolerance) return capsule;
      if (const auto apart =
              cylinderBoxDistance(cylinder.a, cylinder.b, cylinder.radius, *other.X_WC, other.half,
                                  capsule.distance, prove_apart)) {
        return PairMeasure{*apart, 0};
      }
    }
    if (answer == Answer::Exact) return std::nullopt;
    if (!outer) outer = measure(outer_capsule, other, Answer::Exact, tolerance, beyond);
    if (answer == Answer::Bounds) {
      if (outer && outer->distance > beyond) return outer;
      if (margin && other.kind == Kind::Box && outer) {
        // For a margin a lower bound serves, unless it is deeper than the tolerance (a hit
        // must be exact): the capsule's signed distance or the gap of the supports.
        const double lower = std::max(outer->distance - outer->depth,
                                      cylinderBoxSeparation(cylinder.a, cylinder.b, cylinder.radius,
                                                            *other.X_WC, other.half));
        if (-lower <= tolerance) return fromSigned(lower);
      }
      if (hits_bounded) {
        // A hit's depth may be a bound: the capsule inside the cylinder deeper than the
        // tolerance, so the cylinder is too.
        const std::optional<PairMeasure> inner =
            measure(innerCapsule(cylinder), other, Answer::Contact, tolerance, beyond);
        if (inner && inner->depth > tolerance) return inner;
      }
      // Its capsule touches the box, no plane separates them, the capsule inside is not deeper
      // than the tolerance: touching, as far as a clearance's sign needs (0 is no larger than
      // the distance, and in contact it is the distance).
      if (sign && other.kind == Kind::Box) return PairMeasure{0, 0};
      return std::nullopt;
    }
    if (outer && outer->depth <= tolerance) return outer;
    const std::optional<PairMeasure> inner =
        measure(innerCapsule(cylinder), other, Answer::Contact, tolerance, beyond);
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
  // Apart: the separating-axis gap is a lower bound on the distance.
  if (answer == Answer::Contact || (answer == Answer::Bounds && separation > beyond)) {
    return PairMeasure{separation, 0};
  }
  return PairMeasure{boxBoxDistance(*p.X_WC, p.half, *q.X_WC, q.half, separation), 0};
}

}  // namespace pickplace::convex
