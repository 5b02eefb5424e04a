// The broad phase of the arm's collision check (collision/sphere_sweep.hpp): the spheres it
// finds near a box are exactly those a test of every sphere finds, after any moves; and the
// arm's check among many objects, whose pairs it culls with it when a cutoff is given, answers
// as the check that measures every object (no cutoff).
#include "collision/sphere_sweep.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <iostream>
#include <random>
#include <vector>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"

namespace pickplace {
namespace {

std::vector<int> bruteForce(const std::vector<Vector3>& centres, const std::vector<double>& radii,
                            const Vector3& lo, const Vector3& hi, double slack) {
  std::vector<int> out;
  for (size_t i = 0; i < centres.size(); ++i) {
    const Vector3& c = centres[i];
    const double r = radii[i] + slack;
    if ((lo - c).cwiseMax(c - hi).cwiseMax(0.0).squaredNorm() <= r * r)
      out.push_back(static_cast<int>(i));
  }
  return out;
}

TEST(SphereSweep, FindsExactlyTheSpheresNearABoxAfterAnyMoves) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> coordinate(-1, 1), radius(0, 0.2), size(0, 0.8),
      slack(0, 0.1);
  std::uniform_int_distribution<int> pick(0, 199);
  SphereSweep sweep;
  std::vector<Vector3> centres(200);
  std::vector<double> radii(200);
  for (size_t i = 0; i < 200; ++i) {
    centres[i] = {coordinate(rng), coordinate(rng), coordinate(rng)};
    radii[i] = radius(rng);
  }
  sweep.assign(centres, radii);
  ASSERT_EQ(sweep.size(), 200u);
  std::vector<int> found;
  long total = 0;
  for (int n = 0; n < 20000; ++n) {
    // Some spheres move (an object let go elsewhere), then a box asks.
    for (int m = 0; m < 3; ++m) {
      const int i = pick(rng);
      centres[static_cast<size_t>(i)] = {coordinate(rng), coordinate(rng), coordinate(rng)};
      sweep.move(i, centres[static_cast<size_t>(i)]);
    }
    const Vector3 corner(coordinate(rng), coordinate(rng), coordinate(rng));
    const Vector3 lo = corner, hi = corner + Vector3(size(rng), size(rng), size(rng));
    const double s = slack(rng);
    sweep.near(lo, hi, s, found);
    const std::vector<int> expected = bruteForce(centres, radii, lo, hi, s);
    ASSERT_EQ(found, expected) << "query " << n;
    total += static_cast<long>(found.size());
  }
  // The queries are neither all empty nor all full: the test can fail both ways.
  EXPECT_GT(total, 20000L);
  EXPECT_LT(total, 20000L * 150);
}

TEST(ArmCollision, ABoundedCheckAmongManyObjectsAnswersAsTheCheckOfEveryObject) {
  const RobotModel seed = *loadRobot("seed6r");
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> x(-0.25, 0.25), y(-0.25, 0.25), z(-0.02, 0.2),
      side(0.01, 0.05), tilt(-0.3, 0.3), turn(-kPi, kPi), joint(-2.5, 2.5), around(-0.1, 0.1);
  std::vector<ObjectSpec> objects;
  for (int i = 0; i < 80; ++i) {
    ObjectSpec o;
    o.name = fmt::format("box{}", i);
    o.size = {side(rng), side(rng), side(rng)};
    o.X_WG = Pose(Eigen::Translation3d(x(rng), y(rng), z(rng))) *
             Pose(rotationFromRpy(Rpy{kPi + tilt(rng), tilt(rng), turn(rng)}));
    objects.push_back(o);
  }
  ArmCollisionChecker checker(seed, std::nullopt, objects);  // no table: the objects decide
  int compared = 0, with_hits = 0, clearance_within = 0;
  for (int n = 0; n < 1000; ++n) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) q[i] = joint(rng);
    const LinkFrames frames = linkFrames(seed, q);
    // A few objects moved around the tool's end (where the arm's bounding box is tight, and
    // where objects are met): the broad phase follows them.
    for (int m = 0; m < 4; ++m) {
      const int i = std::uniform_int_distribution<int>(0, 79)(rng);
      const Vector3 p = frames.tcp().translation() + Vector3(around(rng), around(rng), around(rng));
      checker.setObjectPose(i, Pose(Eigen::Translation3d(p)) *
                                   Pose(rotationFromRpy(Rpy{turn(rng), tilt(rng), turn(rng)})));
    }
    ArmQuery everything;
    everything.self = false;
    const ArmCheckResult all = checker.check(frames, everything);
    for (const double cutoff : {0.0, 0.005, 0.03}) {
      ArmQuery bounded = everything;
      bounded.distance_cutoff = cutoff;
      const ArmCheckResult near = checker.check(frames, bounded);
      ++compared;
      ASSERT_EQ(near.hits.size(), all.hits.size()) << "configuration " << n;
      for (size_t h = 0; h < all.hits.size(); ++h) {
        EXPECT_EQ(near.hits[h].part, all.hits[h].part);
        EXPECT_EQ(near.hits[h].body, all.hits[h].body);
        EXPECT_EQ(near.hits[h].penetration, all.hits[h].penetration);
      }
      with_hits += all.hits.empty() ? 0 : 1;
      if (all.clearance <= cutoff) {
        ++clearance_within;
        EXPECT_EQ(near.clearance, all.clearance) << "configuration " << n;
        EXPECT_EQ(near.clearance_part, all.clearance_part);
        EXPECT_EQ(near.clearance_body, all.clearance_body);
      } else {
        EXPECT_GT(near.clearance, cutoff) << "configuration " << n;
      }
    }
  }
  // Both kinds occur: configurations in contact, clean ones, and closest approaches inside a
  // cutoff (2508, 492 and 2780 of 3000 with these seeds).
  EXPECT_EQ(compared, 3000);
  EXPECT_GT(with_hits, 300);
  EXPECT_LT(with_hits, compared - 300);
  EXPECT_GT(clearance_within, 300);
  std::cout << "compared " << compared << ", in contact " << with_hits
            << ", closest approach within the cutoff " << clearance_within << "\n";
}

}  // namespace
}  // namespace pickplace
