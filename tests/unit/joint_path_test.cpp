// The router's parts on obstacles in joint space, where the truth is known exactly: the
// continuous segment check against a dense scan, RRT-Connect + shortening around a ball
// (free at every point, reproducible per seed, short), the timing through waypoints (limits,
// continuity, no stop at the inner waypoints), the timed curve kept free, and the failures
// (start or goal inside, no way through) within the time limit.
#include "pickplace/planning/joint_path.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "pickplace/planning/route.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

/// Balls and slabs in joint space, clearance in "m" = rad (r_i = 1: |dq|_2 <= sum |dq_i|).
class JointSpaceCell final : public ConfigurationValidity {
 public:
  struct Ball {
    JointVector centre;
    double radius;
  };
  std::vector<Ball> balls;
  /// Balls of the sum norm (diamonds): the motion bound sum_i |dq_i| is then exactly how fast
  /// their clearance can fall, so a check that steps farther than its margins allow is caught.
  bool sum_norm = false;
  /// A wall across the whole space: |q[joint] - at| < half_width is blocked.
  std::optional<std::pair<int, double>> wall;
  double wall_half_width = 0.1;

  double ballClearance(const JointVector& q) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Ball& b : balls) {
      const double from_centre = sum_norm ? (q - b.centre).lpNorm<1>() : (q - b.centre).norm();
      d = std::min(d, from_centre - b.radius);
    }
    return d;
  }
  double wallClearance(const JointVector& q) const {
    if (!wall) return std::numeric_limits<double>::infinity();
    return std::abs(q[wall->first] - wall->second) - wall_half_width;
  }
  double clearance(const JointVector& q, double /*cutoff*/) const override {
    return std::min(ballClearance(q), wallClearance(q));
  }
  std::string closestObstacle(const JointVector& q) const override {
    return wallClearance(q) < ballClearance(q) ? "wall" : "ball";
  }
  const JointVector& motionBound() const override { return bound_; }

 private:
  JointVector bound_ = JointVector::Ones();
};

JointVector joints(double a, double b, double c, double d, double e, double f) {
  JointVector q;
  q << a, b, c, d, e, f;
  return q;
}

/// The smallest clearance along the polyline, scanned every 0.2 mrad.
double scannedClearance(const ConfigurationValidity& cell, const std::vector<JointVector>& path) {
  double least = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < path.size(); ++k) {
    const int n = static_cast<int>((path[k] - path[k - 1]).norm() / 2e-4) + 1;
    for (int i = 0; i <= n; ++i) {
      least = std::min(least, cell.clearance(path[k - 1] + (path[k] - path[k - 1]) * i / n, 0));
    }
  }
  return least;
}

RobotModel seed6r() {
  return test::robot("seed6r");
}

TEST(SegmentCheck, AgreesWithADenseScanOnRandomSegments) {
  JointSpaceCell cell;
  cell.balls.push_back({JointVector::Zero(), 0.5});
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const ContinuousCheck check{.clearance = 0.05, .resolution = 1e-4};
  int free = 0, blocked = 0;
  for (int trial = 0; trial < test::caseCount(2000); ++trial) {
    JointVector a, b;
    for (int i = 0; i < kDof; ++i) a[i] = u(rng), b[i] = u(rng);
    const bool said_free = segmentFree(cell, a, b, check);
    const double scanned = scannedClearance(cell, {a, b});
    // Free: nothing along the segment closer than the clearance. Blocked: somewhere closer
    // than the clearance plus the resolution (the check's own margin).
    if (said_free) {
      EXPECT_GE(scanned, check.clearance - 1e-9) << trial;
      ++free;
    } else {
      EXPECT_LT(scanned, check.clearance + check.resolution + 1e-3) << trial;
      ++blocked;
    }
  }
  EXPECT_GT(free, 0);
  EXPECT_GT(blocked, 0);
}

/// A segment that runs along a wall just outside the clearance needs thousands of looks, more
/// open stretches at once than the breadth-first queue holds (it goes on depth first then):
/// free, in fewer than twice the looks its margins need (length / twice the margin; halving
/// covers a stretch in a power of two of looks); the same with a ball touching it near its far
/// end is refused.
TEST(SegmentCheck, AGrazingSegmentIsCoveredBeyondTheQueue) {
  JointSpaceCell cell;
  const ContinuousCheck check{.clearance = 0.05, .resolution = 1e-4};
  constexpr double kMargin = 2e-4;
  cell.wall = {{0, 0.0}};
  const double beside = cell.wall_half_width + check.clearance + kMargin;
  const JointVector a = joints(beside, -0.5, 0, 0, 0, 0), b = joints(beside, 0.5, 0, 0, 0, 0);
  int looks = 0;
  EXPECT_TRUE(segmentFree(cell, a, b, check, &looks));
  const double needed = 1.0 / (2 * kMargin);  // 2500
  EXPECT_GT(looks, needed);
  EXPECT_LT(looks, 2 * needed);
  cell.balls.push_back({joints(beside, 0.4, 0, 0, 0, 0), 0.01});
  EXPECT_FALSE(segmentFree(cell, a, b, check));
  EXPECT_FALSE(segmentFree(cell, b, a, check));
}

/// The continuous check of a timed curve (firstContact, halving the stretches its margins do
/// not cover) against a dense scan: straight lines at constant speed (where the clearance can
/// fall as fast as the bound says) and curves that bend (q_i = a_i + b_i sin(w_i t)) past two
/// balls of the sum norm. Free only where nothing along the curve comes closer than the clearance;
/// a contact named at a point within the resolution of it, with every point before it free.
TEST(ContinuousCheck, FirstContactAgreesWithADenseScanOfCurves) {
  std::mt19937_64 rng(1225);
  std::uniform_real_distribution<double> u(-1.5, 1.5), amplitude(0, 1), rate(0.5, 4), unit(0, 1),
      offset(-0.1, 0.1);
  const ContinuousCheck check{.clearance = 0.05, .resolution = 1e-4};
  constexpr double kDuration = 2;
  const int trials = test::caseCount(4000);
  int free = 0, blocked = 0;
  for (int trial = 0; trial < trials; ++trial) {
    JointVector a, b, w;
    for (int i = 0; i < kDof; ++i) a[i] = u(rng), b[i] = amplitude(rng), w[i] = rate(rng);
    const bool straight = trial % 2 == 0;
    auto at = [&](double t) {
      JointVector q;
      for (int i = 0; i < kDof; ++i) q[i] = a[i] + b[i] * (straight ? t : std::sin(w[i] * t));
      return q;
    };
    const JointVector peak = straight ? JointVector(b.cwiseAbs()) : JointVector(b.cwiseProduct(w));
    // Two diamonds near the curve: a straight line's ahead of it in every joint (so that its
    // clearance falls as fast as the bound allows until it is passed), a bending curve's
    // about its radius plus the clearance from a point of it. Some touch, some leave it free.
    JointSpaceCell cell;
    cell.sum_norm = true;
    for (int k = 0; k < 2; ++k) {
      const double t = kDuration * unit(rng);
      const double radius = 0.05 + 0.4 * unit(rng);
      JointVector away;
      for (int i = 0; i < kDof; ++i)
        away[i] = straight ? std::copysign(0.6 * unit(rng), b[i]) : u(rng);
      if (!straight) away *= (radius + check.clearance + offset(rng)) / away.lpNorm<1>();
      cell.balls.push_back({at(t) + away, radius});
    }
    const double contact = firstContact(cell, at, kDuration, peak, check);
    // The scan: every 0.2 mrad of the fastest point's motion.
    const double step = 2e-4 / std::max(peak.sum(), 1e-9);
    const double until = contact < 0 ? kDuration : contact;
    double least_before = std::numeric_limits<double>::infinity();
    for (double t = 0; t < until; t += step) {
      least_before = std::min(least_before, cell.clearance(at(t), 0));
    }
    EXPECT_GE(least_before, check.clearance - 1e-9) << trial << ": touches before " << contact;
    if (contact < 0) {
      EXPECT_GE(cell.clearance(at(kDuration), 0), check.clearance) << trial;
      ++free;
    } else {
      EXPECT_LE(contact, kDuration);
      EXPECT_LT(cell.clearance(at(contact), 0), check.clearance + check.resolution) << trial;
      ++blocked;
    }
  }
  std::cout << "free " << free << ", in contact " << blocked << " of " << trials << "\n";
  EXPECT_GT(free, trials / 10);
  EXPECT_GT(blocked, trials / 10);
}

TEST(JointPath, TheFreeStraightLineIsKept) {
  JointSpaceCell cell;
  cell.balls.push_back({joints(2, 2, 2, 0, 0, 0), 0.3});
  auto path = planJointPath(seed6r(), cell, JointVector::Zero(), joints(0.5, 0, 0, 0, 0, 0));
  ASSERT_TRUE(path) << path.error().message;
  EXPECT_TRUE(path->direct);
  EXPECT_EQ(path->waypoints.size(), 2u);
}

TEST(JointPath, GoesAroundABallFreeAtEveryPointShortAndTheSamePerSeed) {
  JointSpaceCell cell;
  cell.balls.push_back({joints(0, 0, 0, 0, 0, 0), 0.4});
  const JointVector from = joints(-1, 0.05, 0, 0, 0, 0), to = joints(1, -0.05, 0, 0, 0, 0);
  JointPathOptions options;
  options.check.clearance = 0.02;
  const int seeds = test::caseCount(200);
  int longer = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    options.seed = static_cast<std::uint32_t>(seed);
    auto path = planJointPath(seed6r(), cell, from, to, options);
    ASSERT_TRUE(path) << seed << ": " << path.error().message;
    EXPECT_FALSE(path->direct);
    EXPECT_EQ(path->waypoints.front(), from);
    EXPECT_EQ(path->waypoints.back(), to);
    EXPECT_GE(scannedClearance(cell, path->waypoints), options.check.clearance - 1e-9) << seed;
    // The shortest way round is about 1.17 times the straight line here.
    if (path->length() > 1.3 * (to - from).norm()) ++longer;
    auto again = planJointPath(seed6r(), cell, from, to, options);
    ASSERT_TRUE(again);
    EXPECT_EQ(again->waypoints, path->waypoints) << "seed " << seed << " is not reproducible";
  }
  EXPECT_LE(longer, seeds / 100) << longer << " of " << seeds << " paths over 1.3x";
}

TEST(JointPath, AStartOrGoalInsideNamesIt) {
  JointSpaceCell cell;
  cell.balls.push_back({JointVector::Zero(), 0.4});
  auto goal = planJointPath(seed6r(), cell, joints(1, 0, 0, 0, 0, 0), JointVector::Zero());
  ASSERT_FALSE(goal);
  EXPECT_EQ(goal.error().kind, ErrorKind::Collision);
  EXPECT_EQ(goal.error().message, "the goal collides with 'ball'");
  auto start = planJointPath(seed6r(), cell, JointVector::Zero(), joints(1, 0, 0, 0, 0, 0));
  ASSERT_FALSE(start);
  EXPECT_EQ(start.error().message, "the start collides with 'ball'");
}

TEST(JointPath, NoWayThroughAWallFailsWithinTheTimeLimit) {
  JointSpaceCell cell;
  cell.wall = {{0, 0.0}};
  JointPathOptions options;
  options.time_limit = 0.05;
  auto path =
      planJointPath(seed6r(), cell, joints(-1, 0, 0, 0, 0, 0), joints(1, 0, 0, 0, 0, 0), options);
  ASSERT_FALSE(path);
  EXPECT_EQ(path.error().kind, ErrorKind::Collision);
  EXPECT_EQ(path.error().message, "no collision-free path found in 0.05 s");
}

TEST(PathTiming, PassesTheWaypointsWithinTheLimitsWithoutStopping) {
  const RobotModel robot = seed6r();
  const std::vector<JointVector> waypoints{joints(0, 0, 0, 0, 0, 0), joints(0.5, 0.4, 0, 0, 0, 0),
                                           joints(1.0, 0.5, 0.2, 0, 0, 0),
                                           joints(1.5, 0.1, 0.3, 0, 0, 0)};
  for (const ProfileType profile : {ProfileType::Quintic, ProfileType::Cubic}) {
    for (const double speed : {1.0, 0.5}) {
      auto moves = timeJointPath(
          robot, {.waypoints = waypoints, .profile = profile, .speed = speed, .stop_at = {}});
      ASSERT_TRUE(moves) << moves.error().message;
      ASSERT_EQ(moves->size(), 3u);
      for (size_t k = 0; k < moves->size(); ++k) {
        const JointMove& m = (*moves)[k];
        EXPECT_LT((m.start() - waypoints[k]).norm(), 1e-12);
        EXPECT_LT((m.end() - waypoints[k + 1]).norm(), 1e-12);
        if (k > 0) {
          EXPECT_LT((m.startVelocity() - (*moves)[k - 1].endVelocity()).norm(), 1e-12);
        }
        for (int i = 0; i < kDof; ++i) {
          const ProfilePeaks p = m.joints[static_cast<size_t>(i)].peaks();
          EXPECT_LE(p.velocity, robot.limits(i).max_velocity * speed * (1 + 1e-9));
          EXPECT_LE(p.acceleration, robot.limits(i).max_acceleration * speed * speed * (1 + 1e-9));
          if (profile == ProfileType::Quintic) {
            EXPECT_LE(p.jerk, robot.limits(i).max_jerk * speed * speed * speed * (1 + 1e-9));
          }
        }
      }
      // Joint 1 goes one way throughout: it passes the inner waypoints moving.
      EXPECT_GT((*moves)[0].endVelocity()[0], 0.1 * robot.limits(0).max_velocity * speed);
      EXPECT_GT((*moves)[1].endVelocity()[0], 0.1 * robot.limits(0).max_velocity * speed);
      // Joint 2 turns back at the third waypoint: it stops there, no overshoot (the velocity
      // as the polynomial evaluates it at its end, to rounding).
      EXPECT_NEAR((*moves)[1].endVelocity()[1], 0.0, 1e-12);
    }
  }
}

TEST(PathTiming, AStopPutsBothSegmentsOnTheStraightLine) {
  const RobotModel robot = seed6r();
  const std::vector<JointVector> w{joints(0, 0, 0, 0, 0, 0), joints(0.5, 0.4, 0, 0, 0, 0),
                                   joints(1.0, 0.5, 0.2, 0, 0, 0)};
  auto moves = timeJointPath(robot, {.waypoints = w,
                                     .profile = ProfileType::Quintic,
                                     .speed = 1,
                                     .stop_at = {false, true, false}});
  ASSERT_TRUE(moves);
  for (size_t k = 0; k < 2; ++k) {
    const JointMove& m = (*moves)[k];
    const JointVector d = w[k + 1] - w[k];
    for (int i = 1; i < 20; ++i) {
      const JointVector q = m.at(m.duration * i / 20).q - w[k];
      EXPECT_LT((q - d * q.dot(d) / d.squaredNorm()).norm(), 1e-9);  // on the line
    }
  }
}

TEST(Route, TheTimedCurveKeepsTheClearanceEverywhere) {
  const RobotModel robot = seed6r();
  JointSpaceCell cell;
  cell.balls.push_back({JointVector::Zero(), 0.4});
  RouteRequest request;
  request.from = joints(-1, 0.05, 0, 0, 0, 0);
  request.to = joints(1, -0.05, 0.1, 0, 0, 0);
  request.path.check.clearance = 0.01;
  for (int seed = 1; seed <= test::caseCount(100); ++seed) {
    request.path.seed = static_cast<std::uint32_t>(seed);
    auto route = routeJointMove(robot, cell, request);
    ASSERT_TRUE(route) << route.error().message;
    ASSERT_GT(route->duration(), 0);
    for (int i = 0; i <= 4000; ++i) {
      EXPECT_GE(cell.clearance(route->at(route->duration() * i / 4000).q, 0), 0.01 - 1e-9) << seed;
    }
  }
}

}  // namespace
}  // namespace pickplace
