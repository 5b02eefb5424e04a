// The closed-form pair measures (src/collision/convex_pair.hpp) against FCL, pair by pair, on
// seeded random capsules, spheres, boxes and cylinders: the distance apart (FCL's GJK), the
// depth in contact (FCL's signed distance, GJK + EPA), and for the bounds the direction of the
// error only.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "collision/convex_pair.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

using convex::Primitive;

/// make test-deep (PICKPLACE_DEEP=1): more cases.
bool deep() {
  const char* value = std::getenv("PICKPLACE_DEEP");
  return value != nullptr && std::string(value) == "1";
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Pose randomPose(std::mt19937_64& rng, double spread) {
  Pose X = Pose::Identity();
  X.linear() =
      rotationFromRpy({uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi), uniform(rng, -kPi, kPi)});
  X.translation() = Vector3(uniform(rng, -spread, spread), uniform(rng, -spread, spread),
                            uniform(rng, -spread, spread));
  return X;
}

/// A primitive with its FCL twin.
struct Shape {
  Pose X = Pose::Identity();  ///< centre frame (a capsule's axis along z)
  Primitive p;
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
};

Shape randomShape(std::mt19937_64& rng, Primitive::Kind kind) {
  Shape s;
  s.p.a = s.p.b = s.p.half = Vector3::Zero();
  s.p.radius = 0;
  s.p.X_WC = nullptr;
  s.X = randomPose(rng, 0.06);
  s.p.kind = kind;
  const Vector3 c = s.X.translation();
  switch (kind) {
    case Primitive::Kind::Capsule: {
      const double r = uniform(rng, 0.002, 0.03), length = uniform(rng, 0.0, 0.15);
      s.p.radius = r;
      s.p.a = c - length / 2 * s.X.linear().col(2);
      s.p.b = c + length / 2 * s.X.linear().col(2);
      s.fcl = std::make_shared<fcl::Capsuled>(r, length);
      break;
    }
    case Primitive::Kind::Sphere:
      s.p.radius = uniform(rng, 0.002, 0.05);
      s.p.a = s.p.b = c;
      s.fcl = std::make_shared<fcl::Sphered>(s.p.radius);
      break;
    case Primitive::Kind::Box: {
      const Vector3 size(uniform(rng, 0.005, 0.12), uniform(rng, 0.005, 0.12),
                         uniform(rng, 0.005, 0.12));
      s.p.half = size / 2;
      s.p.a = s.p.b = c;
      s.fcl = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
      break;
    }
    case Primitive::Kind::Cylinder: {
      const double r = uniform(rng, 0.005, 0.04), length = uniform(rng, 0.005, 0.15);
      s.p.radius = r;
      s.p.half = Vector3(r, r, length / 2);
      s.p.a = c - length / 2 * s.X.linear().col(2);
      s.p.b = c + length / 2 * s.X.linear().col(2);
      s.fcl = std::make_shared<fcl::Cylinderd>(r, length);
      break;
    }
  }
  return s;
}

/// The shape's primitive at its pose.
Primitive placed(const Shape& s) {
  Primitive p = s.p;
  p.X_WC = &s.X;
  return p;
}

fcl::Transform3d toFcl(const Pose& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

/// FCL's signed distance of the pair: the distance apart, minus the depth in contact.
double fclSigned(const Shape& a, const Shape& b) {
  // At FCL's default tolerance (1e-6) libccd's GJK stops up to 65 um (3 %) short on a capsule
  // 2 mm from a box (measured): 1e-9 makes it the reference.
  fcl::DistanceRequestd plain;
  plain.distance_tolerance = 1e-9;
  fcl::DistanceResultd result;
  const double d = fcl::distance(a.fcl.get(), toFcl(a.X), b.fcl.get(), toFcl(b.X), plain, result);
  if (d >= 0) return d;
  fcl::DistanceRequestd request;
  request.enable_signed_distance = true;
  request.enable_nearest_points = true;
  fcl::DistanceResultd signed_result;
  return std::min(
      0.0, fcl::distance(a.fcl.get(), toFcl(a.X), b.fcl.get(), toFcl(b.X), request, signed_result));
}

/// The support function of a primitive: its farthest extent along the unit vector n.
double support(const Primitive& p, const Vector3& n) {
  switch (p.kind) {
    case Primitive::Kind::Capsule:
    case Primitive::Kind::Sphere:
      return std::max(n.dot(p.a), n.dot(p.b)) + p.radius;
    case Primitive::Kind::Box:
      return n.dot(p.X_WC->translation()) +
             p.half.dot((p.X_WC->linear().transpose() * n).cwiseAbs());
    case Primitive::Kind::Cylinder:
      break;
  }
  const double along = n.dot(p.X_WC->linear().col(2));
  return n.dot(p.X_WC->translation()) + p.half.z() * std::abs(along) +
         p.radius * std::sqrt(std::max(0.0, 1 - along * along));
}

/// The depth of two overlapping primitives from their support functions: the least over 2 * 10^5
/// directions of how far one must move along it to clear the other, minus (a signed distance,
/// as fclSigned). Never below the exact depth, above it by the sampling's angle squared times
/// the sizes (< 10 um here).
double sampledSigned(const Primitive& p, const Primitive& q) {
  double least = std::numeric_limits<double>::infinity();
  constexpr int kDirections = 200000;
  for (int i = 0; i < kDirections; ++i) {  // a Fibonacci sphere
    const double z = 1 - 2 * (i + 0.5) / kDirections, rho = std::sqrt(1 - z * z);
    const double phi = i * 2.399963229728653;
    const Vector3 n(rho * std::cos(phi), rho * std::sin(phi), z);
    least = std::min(least, support(p, n) + support(q, -n));
  }
  return -least;
}

constexpr Primitive::Kind kKinds[] = {Primitive::Kind::Capsule, Primitive::Kind::Sphere,
                                      Primitive::Kind::Box, Primitive::Kind::Cylinder};

TEST(ConvexPair, SegmentBoxDistanceIsTheLeastOverTheSegment) {
  std::mt19937_64 rng(11);
  const int cases = deep() ? 20000 : 4000;  // dense sampling: slow under ASan
  for (int k = 0; k < cases; ++k) {
    const Vector3 h(uniform(rng, 0.001, 0.1), uniform(rng, 0.001, 0.1), uniform(rng, 0.001, 0.1));
    const Vector3 a = Vector3::Random() * 0.2, b = Vector3::Random() * 0.2;
    const double ours = convex::segmentBoxDistance(a, b, h);
    // Dense sampling gives an upper bound within the sampling step times the speed.
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kSteps = 2000;
    for (int i = 0; i <= kSteps; ++i) {
      const Vector3 p = a + (b - a) * (static_cast<double>(i) / kSteps);
      sampled = std::min(sampled, (p - p.cwiseMax(-h).cwiseMin(h)).norm());
    }
    ASSERT_LE(ours, sampled + 1e-12) << k;
    ASSERT_GE(ours, sampled - (b - a).norm() / kSteps) << k;
  }
}

TEST(ConvexPair, SegmentCylinderDistanceIsTheLeastOverTheSegment) {
  std::mt19937_64 rng(12);
  int meeting = 0;
  const int cases = deep() ? 5000 : 1000;  // dense sampling: slow under ASan
  for (int k = 0; k < cases; ++k) {
    const Vector3 a = Vector3::Random() * 0.05, b = Vector3::Random() * 0.1;
    const double radius = uniform(rng, 0.002, 0.05);
    const Vector3 p0 = Vector3::Random() * 0.2, p1 = Vector3::Random() * 0.2;
    const double ours = convex::segmentCylinderDistance(p0, p1, a, b, radius);
    double sampled = std::numeric_limits<double>::infinity();
    constexpr int kSteps = 20000;
    const Vector3 u = (b - a).normalized();
    for (int i = 0; i <= kSteps; ++i) {
      const Vector3 p = p0 + (p1 - p0) * (static_cast<double>(i) / kSteps);
      sampled = std::min(sampled, convex::pointCylinderDistance(p, a, u, (b - a).norm(), radius));
    }
    if (sampled == 0) ++meeting;
    ASSERT_LE(ours, sampled + 1e-10) << k;
    ASSERT_GE(ours, sampled - (p1 - p0).norm() / kSteps) << k;
  }
  EXPECT_GT(meeting, cases / 50);
}

/// The distance of two boxes apart against the least over every pair of features: each box's
/// corners against the other box (a point's distance to a box is exact) and every pair of edges
/// (segment to segment). A closest pair is always one of these.
TEST(ConvexPair, BoxBoxDistanceIsTheLeastOverTheirFeatures) {
  std::mt19937_64 rng(14);
  int apart = 0, over_a_face = 0;
  const int cases = deep() ? 100000 : 20000;
  for (int k = 0; k < cases; ++k) {
    const Shape a = randomShape(rng, Primitive::Kind::Box);
    const Shape b = randomShape(rng, Primitive::Kind::Box);
    const double separation = convex::boxBoxSeparation(a.X, a.p.half, b.X, b.p.half);
    if (separation <= 0) continue;
    ++apart;
    const double ours = convex::boxBoxDistance(a.X, a.p.half, b.X, b.p.half, separation);
    auto corners = [](const Shape& s) {
      std::vector<Vector3> out;
      for (int c = 0; c < 8; ++c) {
        const Vector3 sign((c & 1) ? 1.0 : -1.0, (c & 2) ? 1.0 : -1.0, (c & 4) ? 1.0 : -1.0);
        out.push_back(s.X * sign.cwiseProduct(s.p.half));
      }
      return out;
    };
    auto pointToBox = [](const Vector3& p, const Shape& s) {
      const Vector3 local = s.X.inverse() * p;
      return (local - local.cwiseMax(-s.p.half).cwiseMin(s.p.half)).norm();
    };
    const std::vector<Vector3> ca = corners(a), cb = corners(b);
    double reference = std::numeric_limits<double>::infinity();
    for (const Vector3& p : ca) reference = std::min(reference, pointToBox(p, b));
    for (const Vector3& p : cb) reference = std::min(reference, pointToBox(p, a));
    // Edges join corners that differ in one coordinate sign.
    for (int i = 0; i < 8; ++i)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(i & bit))
          for (int j = 0; j < 8; ++j)
            for (int bit2 = 1; bit2 < 8; bit2 <<= 1)
              if (!(j & bit2)) {
                const double d = convex::segmentDistance(
                    ca[static_cast<size_t>(i)], ca[static_cast<size_t>(i | bit)],
                    cb[static_cast<size_t>(j)], cb[static_cast<size_t>(j | bit2)]);
                reference = std::min(reference, d);
              }
    ASSERT_NEAR(ours, reference, 1e-11) << k;
    ASSERT_GE(ours, separation - 1e-12) << k;
    if (std::abs(ours - separation) < 1e-12) ++over_a_face;
  }
  EXPECT_GT(apart, cases / 3);
  EXPECT_GT(over_a_face, apart / 20);  // both paths are exercised
  EXPECT_LT(over_a_face, apart);
}

/// The distance of a cylinder apart from a box: never above the least over a dense sampling of
/// the cylinder's surface (points to the box, exact), and below it by no more than the sampling
/// reaches (half its step on the side and on the end discs).
TEST(ConvexPair, CylinderBoxDistanceIsTheLeastOverTheCylinder) {
  std::mt19937_64 rng(15);
  int answered = 0, unknown = 0;
  const int cases = deep() ? 2000 : 300;  // dense sampling: slow under ASan
  for (int k = 0; k < cases; ++k) {
    const Shape cylinder = randomShape(rng, Primitive::Kind::Cylinder);
    const Shape box = randomShape(rng, Primitive::Kind::Box);
    const Primitive& c = cylinder.p;
    const auto ours = convex::cylinderBoxDistance(c.a, c.b, c.radius, box.X, box.p.half, 0.0);
    if (!ours) {
      ++unknown;
      continue;
    }
    ++answered;
    constexpr int kAround = 400, kAlong = 100, kRings = 40;
    const Vector3 axis = c.b - c.a;
    const Vector3 x = cylinder.X.linear().col(0), y = cylinder.X.linear().col(1);
    const Pose X_BW = box.X.inverse();
    double sampled = std::numeric_limits<double>::infinity();
    auto sample = [&](const Vector3& p) {
      const Vector3 local = X_BW * p;
      sampled =
          std::min(sampled, (local - local.cwiseMax(-box.p.half).cwiseMin(box.p.half)).norm());
    };
    for (int i = 0; i < kAround; ++i) {
      const double phi = 2 * kPi * i / kAround;
      const Vector3 out = std::cos(phi) * x + std::sin(phi) * y;
      for (int j = 0; j <= kAlong; ++j) sample(c.a + axis * (double(j) / kAlong) + c.radius * out);
      for (int r = 0; r < kRings; ++r) {
        const double rho = c.radius * r / kRings;
        sample(c.a + rho * out);
        sample(c.b + rho * out);
      }
    }
    const double step_around = 2 * kPi * c.radius / kAround;
    const double reach = 0.5 * std::max(std::hypot(step_around, axis.norm() / kAlong),
                                        std::hypot(step_around, c.radius / kRings));
    ASSERT_GT(*ours, 0) << k;
    ASSERT_LE(*ours, sampled + 1e-10) << k;
    ASSERT_GE(*ours, sampled - reach - 1e-10) << k;
  }
  EXPECT_GT(answered, cases / 3);
  EXPECT_GT(unknown, 0);  // in contact, or nearly: FCL's
}

/// The point-cylinder distance against FCL's sphere-cylinder distance (a sphere of radius 0).
TEST(ConvexPair, PointCylinderDistanceAgreesWithFcl) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 5000; ++k) {
    Shape cylinder = randomShape(rng, Primitive::Kind::Cylinder);
    const Vector3 p = Vector3::Random() * 0.15;
    const Primitive& c = cylinder.p;
    const double ours = convex::pointCylinderDistance(p, c.a, (c.b - c.a).normalized(),
                                                      (c.b - c.a).norm(), c.radius);
    if (ours < 1e-4) continue;  // inside: FCL answers a depth
    Shape point;
    point.X = Pose::Identity();
    point.X.translation() = p;
    point.fcl = std::make_shared<fcl::Sphered>(1e-9);
    ASSERT_NEAR(ours, fclSigned(cylinder, point), 2e-5 + 5e-3 * ours) << k;
  }
}

/// Every pair the closed forms answer exactly agrees with FCL: the distance apart within FCL's
/// GJK tolerance, the depth within EPA's.
TEST(ConvexPair, ExactAnswersAgreeWithFcl) {
  std::mt19937_64 rng(20261224);
  int apart = 0, in_contact = 0, answered = 0, fcl_missed = 0;
  double worst = 0, worst_relative = 0;
  for (int k = 0; k < 100000; ++k) {
    const Shape a = randomShape(rng, kKinds[rng() % 4]);
    const Shape b = randomShape(rng, kKinds[rng() % 4]);
    const Primitive pa = placed(a), pb = placed(b);
    const auto ours = convex::measure(pa, pb, convex::Answer::Exact, 0.001);
    const bool boxes = pa.kind == Primitive::Kind::Box && pb.kind == Primitive::Kind::Box;
    const bool cylinder =
        pa.kind == Primitive::Kind::Cylinder || pb.kind == Primitive::Kind::Cylinder;
    if (!ours) {
      ASSERT_TRUE(boxes || cylinder) << k << ": only boxes apart and cylinders go to FCL";
      continue;
    }
    ++answered;
    const double reference = fclSigned(a, b);
    const double signed_ours = ours->depth > 0 ? -ours->depth : ours->distance;
    if (reference > 0) {
      ++apart;
      worst = std::max(worst, reference - signed_ours);
      worst_relative = std::max(worst_relative, (reference - signed_ours) / reference);
      // libccd's GJK converges from above on a curved support and stops short even at FCL's
      // tolerance 1e-9: never below ours, above by up to 42 um over these cases (printed below;
      // one, a capsule 27 um into a box that FCL puts 10 um apart, at 1e-12 as well: dense
      // sampling agrees with ours to 1e-12).
      ASSERT_LE(signed_ours, reference + 1e-9) << k;
      ASSERT_NEAR(signed_ours, reference, 5e-5 + 5e-3 * reference)
          << k << " kinds " << static_cast<int>(pa.kind) << "," << static_cast<int>(pb.kind);
    } else if (reference == 0) {
      // FCL 0.7's signed distance answers 0 for some overlaps (measured: spheres, capsules and
      // a sphere in a box, up to 3.3 mm deep): the reference is the support functions' instead.
      ++fcl_missed;
      ASSERT_NEAR(signed_ours, sampledSigned(pa, pb), 2e-5) << k;
    } else {
      ++in_contact;
      // EPA answers the depth approximately (curved supports), and never below the exact one
      // by more than its tolerance.
      ASSERT_NEAR(signed_ours, reference, 2e-5 + 0.02 * std::abs(reference))
          << k << " kinds " << static_cast<int>(pa.kind) << "," << static_cast<int>(pb.kind);
    }
  }
  EXPECT_GT(apart, 10000);
  EXPECT_GT(in_contact, 10000);
  EXPECT_GT(answered, 60000);
  EXPECT_GT(fcl_missed, 10);
  RecordProperty("fcl_short_by_m", std::to_string(worst));
  RecordProperty("fcl_short_by_relative", std::to_string(worst_relative));
  std::printf(
      "FCL's GJK short by at most %.3g m, %.3g of the distance; its depth 0 for %d of %d "
      "overlaps\n",
      worst, worst_relative, fcl_missed, fcl_missed + in_contact);
}

/// Bounds keep the decision and are exact within `beyond`: no larger distance, no smaller depth,
/// deeper than the tolerance exactly when FCL's depth is; a contact answer keeps the decision;
/// HitsBounded is Bounds but for a hit's depth, which may be less than the exact one.
TEST(ConvexPair, BoundsAndContactAnswersKeepTheDecision) {
  std::mt19937_64 rng(7);
  constexpr double kTolerance = 0.001;
  constexpr double kBand = 1e-4;    // FCL's EPA on a cylinder: a pair this close may go either way
  constexpr double kBeyond = 0.01;  // m: the least distance so far, say
  int bounded = 0, decided = 0, margins = 0, hits_bounded = 0;
  for (int k = 0; k < 100000; ++k) {
    const Shape a = randomShape(rng, kKinds[rng() % 4]);
    const Shape b = randomShape(rng, kKinds[rng() % 4]);
    const Primitive pa = placed(a), pb = placed(b);
    const double fcl_reference = fclSigned(a, b);
    // Where FCL 0.7 misses the depth (above): the support functions'.
    const double reference = fcl_reference == 0 ? sampledSigned(pa, pb) : fcl_reference;
    for (const convex::Answer answer : {convex::Answer::Bounds, convex::Answer::Contact,
                                        convex::Answer::Margin, convex::Answer::HitsBounded}) {
      const auto ours = convex::measure(pa, pb, answer, kTolerance, kBeyond);
      if (!ours) continue;
      const double signed_ours = ours->depth > 0 ? -ours->depth : ours->distance;
      const bool bounded_hit = answer == convex::Answer::HitsBounded && ours->depth > kTolerance;
      if (bounded_hit) {
        ++hits_bounded;
        // A hit no deeper than the exact one (FCL's error as below).
        ASSERT_GE(signed_ours, reference - 5e-5 - 5e-3 * std::abs(reference)) << k;
      } else if (answer == convex::Answer::Margin) {
        ++margins;
        // A lower bound everywhere (FCL's error as below).
        ASSERT_LE(signed_ours, reference + 5e-5 + 5e-3 * std::abs(reference)) << k;
      } else if (answer == convex::Answer::Bounds || answer == convex::Answer::HitsBounded) {
        (answer == convex::Answer::Bounds ? bounded : hits_bounded) += 1;
        // FCL's own error on curved shapes (GJK, EPA) as above.
        ASSERT_LE(signed_ours, reference + 5e-5 + 5e-3 * std::abs(reference))
            << k << " kinds " << static_cast<int>(pa.kind) << "," << static_cast<int>(pb.kind);
        // Within `beyond` the answer is the exact one (FCL's GJK near contact is off by up to
        // 63 um here, measured; ours against sampling above).
        if (ours->distance <= kBeyond) {
          ASSERT_NEAR(signed_ours, reference, 1e-4 + 0.02 * std::abs(reference)) << k;
        }
      } else {
        ++decided;
      }
      if (reference < -kTolerance - kBand) {
        ASSERT_GT(ours->depth, kTolerance) << k;
      } else if (reference > -kTolerance + kBand) {
        ASSERT_LE(ours->depth, kTolerance)
            << k << " kinds " << static_cast<int>(pa.kind) << "," << static_cast<int>(pb.kind)
            << " answer " << static_cast<int>(answer) << " fcl " << reference;
      }
    }
  }
  EXPECT_GT(bounded, 60000);
  EXPECT_GT(decided, bounded);
  EXPECT_GT(margins, bounded);       // it answers where Bounds leaves the pair to FCL
  EXPECT_GT(hits_bounded, bounded);  // so does this, for the pairs deeper than the tolerance
  RecordProperty("bounded", bounded);
  RecordProperty("hits_bounded", hits_bounded);
}

/// The router's Sign answer for a cylinder against a box: always closed form (never FCL), never
/// a distance above FCL's (whose GJK converges from above) and the same within `beyond`, never
/// apart where the pair overlaps beyond FCL's band, a hit only where FCL's depth is beyond the
/// tolerance; an apart pair may come out as touching only where no plane was found, which these
/// cases count (none measured apart by more than FCL's error).
TEST(ConvexPair, SignAnswersACylinderAgainstABoxWithoutFcl) {
  std::mt19937_64 rng(1226);
  constexpr double kTolerance = 0.001, kBand = 1e-4, kBeyond = 0.01;
  int apart = 0, touching = 0, hits = 0, touching_apart = 0, proven = 0;
  for (int k = 0; k < 100000; ++k) {
    const Shape cylinder = randomShape(rng, Primitive::Kind::Cylinder);
    const Shape box = randomShape(rng, Primitive::Kind::Box);
    const Primitive pc = placed(cylinder), pb = placed(box);
    const auto ours = convex::measure(pc, pb, convex::Answer::Sign, kTolerance, kBeyond);
    ASSERT_TRUE(ours) << k << ": Sign leaves no cylinder against a box to FCL";
    const double reference = fclSigned(cylinder, box);
    const auto hits_bounded =
        convex::measure(pc, pb, convex::Answer::HitsBounded, kTolerance, kBeyond);
    if (ours->distance > 0) {
      ++apart;
      if (!hits_bounded) ++proven;  // where HitsBounded asks FCL: the edge's proof
      ASSERT_LE(ours->distance, reference + 1e-9) << k;
      if (ours->distance <= kBeyond) {
        ASSERT_NEAR(ours->distance, reference, 5e-5 + 5e-3 * reference) << k;
      }
    } else if (ours->depth > kTolerance) {
      ++hits;
      ASSERT_LT(reference, -kTolerance + kBand) << k;
    } else {
      ++touching;
      if (reference > 5e-5) ++touching_apart;
    }
    if (reference < -kBand) {
      ASSERT_EQ(ours->distance, 0) << k << ": in contact, never apart";
    }
    if (reference < -kTolerance - kBand && hits_bounded && hits_bounded->depth > kTolerance) {
      ASSERT_GT(ours->depth, kTolerance) << k << ": a hit HitsBounded finds stays one";
    }
  }
  std::printf(
      "Sign: %d apart (%d proven by an edge), %d hits, %d touching (%d of them apart "
      "by FCL beyond its error)\n",
      apart, proven, hits, touching, touching_apart);
  EXPECT_GT(apart, 10000);
  EXPECT_GT(proven, 100);
  EXPECT_GT(hits, 1000);
  EXPECT_GT(touching, 100);
  EXPECT_EQ(touching_apart, 0);
}

/// The separating gaps of a cylinder and a box: never above their signed distance, and equal to
/// it where a face normal or the axis is the least translation (a cylinder upright on a face,
/// lying on it, an edge into its side).
TEST(ConvexPair, CylinderBoxSeparationIsALowerBoundExactAlongFacesAndTheAxis) {
  std::mt19937_64 rng(24);
  int contact = 0;
  for (int k = 0; k < 20000; ++k) {
    const Shape cylinder = randomShape(rng, Primitive::Kind::Cylinder);
    const Shape box = randomShape(rng, Primitive::Kind::Box);
    const Primitive& c = cylinder.p;
    const double ours = convex::cylinderBoxSeparation(c.a, c.b, c.radius, box.X, box.p.half);
    const double reference = fclSigned(cylinder, box);
    contact += reference < 0;
    ASSERT_LE(ours, reference + 5e-5 + 5e-3 * std::abs(reference)) << k;
  }
  EXPECT_GT(contact, 2000);
  // A box 100 x 60 x 40 mm at the origin, a cylinder of radius 10 mm, 50 mm long.
  Pose X_WB = Pose::Identity();
  X_WB.linear() = rotationFromRpy({0.3, -0.2, 0.7});
  X_WB.translation() = Vector3(0.01, -0.02, 0.03);
  const Vector3 half(0.05, 0.03, 0.02);
  const Vector3 up = X_WB.linear().col(2), side = X_WB.linear().col(0);
  const Vector3 top = X_WB * Vector3(0.01, 0.005, 0.02);  // a point of the top face
  // Upright on the top face, 0.5 mm into it: the axis and the face normal agree.
  EXPECT_NEAR(
      convex::cylinderBoxSeparation(top - 0.0005 * up, top + 0.0495 * up, 0.010, X_WB, half),
      -0.0005, 1e-12);
  // Lying on it, 0.3 mm into it, and 2 mm above it.
  const Vector3 centre = top + (0.010 - 0.0003) * up;
  EXPECT_NEAR(
      convex::cylinderBoxSeparation(centre - 0.02 * side, centre + 0.02 * side, 0.010, X_WB, half),
      -0.0003, 1e-12);
  EXPECT_NEAR(convex::cylinderBoxSeparation(centre + 0.0023 * up - 0.02 * side,
                                            centre + 0.0023 * up + 0.02 * side, 0.010, X_WB, half),
              0.002, 1e-12);
}

}  // namespace
}  // namespace pickplace
