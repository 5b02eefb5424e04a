// A routed path timed as one path (docs/routing.md): the rounded corners (continuity, inside
// their triangle), the TOPP timing of a rounded path (limits at every sample, rest at exact
// ends), and routes in the post and shelf example cells: free by the continuous check, within
// the scaled limits at every sample, no longer than the per-segment timing on the same path,
// the same run to run.
#include <gtest/gtest.h>

#include <random>

#include "pickplace/formats/task_file.hpp"
#include "pickplace/motion/path_move.hpp"
#include "pickplace/planning/arm_validity.hpp"
#include "pickplace/planning/route.hpp"
#include "pickplace/program/planner.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

/// A move of an example cell as the planner routes it: the straight PTP of `stage` in the plan
/// without routing, the cell with the object held then, the step's profile and speed.
struct Problem {
  TaskFile task;
  JointVector from = JointVector::Zero(), to = JointVector::Zero();
  ProfileType profile = ProfileType::Lspb;
  double speed = 1;
  std::unique_ptr<ArmValidity> validity{};
};

Problem problemOf(TaskFile task, const std::string& file, const std::string& stage) {
  Problem p{std::move(task)};
  p.task.planning.avoid_collisions = false;
  PlanOptions straight;
  straight.check_collisions = false;
  auto plan = planProgram(p.task, straight);
  if (!plan) throw std::runtime_error(plan.error().message);
  HeldObject held;
  bool found = false;
  for (size_t i = 0; i < plan->stages.size(); ++i) {
    const Stage& s = plan->stages[i];
    if (s.name != stage) continue;
    found = true;
    const PlanSamples samples(*plan);
    p.from = samples[static_cast<size_t>(s.first_sample)].q;
    p.to = samples[static_cast<size_t>(s.last_sample)].q;
    p.profile = plan->steps[i].joint.profile;
    p.speed = plan->steps[i].joint.speed;
    const double mid = (s.start_s + s.end_s) / 2;
    held.object = plan->gripper_timeline.heldAt(mid);
    held.X_TO = plan->gripper_timeline.graspAt(mid);
  }
  if (!found) throw std::runtime_error("no stage " + stage + " in " + file);
  p.validity =
      std::make_unique<ArmValidity>(p.task.robot, cellOf(p.task), p.task.tool_geometry, held);
  return p;
}

Problem exampleProblem(const std::string& file, const std::string& stage) {
  auto task = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/examples/" + file);
  if (!task) throw std::runtime_error(task.error().message);
  return problemOf(std::move(*task), file, stage);
}

/// A committed routing cell (tests/data/cells) and its move `stage`.
Problem cellProblem(const std::string& file, const std::string& stage) {
  auto task = loadTaskFile(std::string(PICKPLACE_SOURCE_DIR) + "/tests/data/cells/" + file);
  if (!task) throw std::runtime_error(task.error().message);
  return problemOf(std::move(*task), file, stage);
}

/// The report's example with a post (an object never picked) on the arc from pick to place, as
/// tests/unit/ptp_routing_test.cpp has it: the move above the place runs the held cube into it.
Problem postProblem() {
  return cellProblem("post_object_move.yaml", "above place");
}

/// The shelf of bench/route_bench.cpp: from inside the shelf (the tool level where the cube
/// stood) out to above the place; the straight move turns joint 1 with the wrist in the shelf.
Problem shelfProblem() {
  return cellProblem("shelf_move.yaml", "movej 'above_place'");
}

JointVector randomDirection(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  JointVector d;
  for (int i = 0; i < kDof; ++i) d[i] = n(rng);
  return d.normalized();
}

/// A random polyline of 2..6 waypoints, segments 0.1..1 rad.
std::vector<JointVector> randomPolyline(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> count(2, 6);
  std::uniform_real_distribution<double> length(0.1, 1.0);
  std::vector<JointVector> w{JointVector::Zero()};
  const int n = count(rng);
  for (int k = 1; k < n; ++k) w.push_back(w.back() + length(rng) * randomDirection(rng));
  return w;
}

/// Blends of half the shorter adjacent segment times a random fraction in (0, 1].
std::vector<double> randomBlends(const std::vector<JointVector>& w, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> fraction(0.05, 1.0);
  std::vector<double> blend(w.size(), 0.0);
  for (size_t k = 1; k + 1 < w.size(); ++k)
    blend[k] = 0.5 * fraction(rng) * std::min((w[k] - w[k - 1]).norm(), (w[k + 1] - w[k]).norm());
  return blend;
}

TEST(CornerPath, IsCurvatureContinuousAndDerivativesMatchTheCurve) {
  std::mt19937_64 rng(11);
  for (int c = 0; c < test::caseCount(300); ++c) {
    const std::vector<JointVector> w = randomPolyline(rng);
    auto path = CornerPath::create(w, randomBlends(w, rng));
    ASSERT_TRUE(path) << path.error().message;
    EXPECT_EQ((path->at(0).q - w.front()).norm(), 0.0);
    EXPECT_LT((path->at(path->length()).q - w.back()).norm(), 1e-12);
    // Across every piece boundary: q, dq/ds and d2q/ds2 continuous (C2 in s).
    for (size_t k = 1; k < path->pieces().size(); ++k) {
      const double s = path->pieces()[k].s0;
      const CurvePoint a = path->at(s - 1e-9), b = path->at(s + 1e-9);
      EXPECT_LT((a.q - b.q).norm(), 1e-8);
      EXPECT_LT((a.dq - b.dq).norm(), 1e-6);
      // d2q/ds2 changes by d3q/ds3 over the 2e-9 between the two points.
      EXPECT_LT((a.ddq - b.ddq).norm(), 1e-6 + 4e-9 * (a.dddq.norm() + b.dddq.norm()));
    }
    // The derivatives are the curve's (central differences), and |dq/ds| keeps its bound.
    std::uniform_real_distribution<double> where(0, path->length());
    for (int i = 0; i < 20; ++i) {
      const double s = where(rng), h = 1e-5;
      const CurvePoint p = path->at(s);
      const CurvePoint lo = path->at(s - h), hi = path->at(s + h);
      if (path->pieceAt(s - h) != path->pieceAt(s + h)) continue;
      EXPECT_LT((p.dq - (hi.q - lo.q) / (2 * h)).norm(), 1e-6);
      EXPECT_LT((p.ddq - (hi.dq - lo.dq) / (2 * h)).norm(), 1e-4 * (1 + p.ddq.norm()));
      const CornerPiece& piece = path->pieces()[path->pieceAt(s)];
      EXPECT_TRUE((p.dq.cwiseAbs().array() <= piece.speed_bound.array() + 1e-12).all());
    }
  }
}

TEST(CornerPath, EachBlendStaysInItsCornersTriangle) {
  std::mt19937_64 rng(12);
  for (int c = 0; c < test::caseCount(200); ++c) {
    std::vector<JointVector> w = randomPolyline(rng);
    if (w.size() < 3) continue;
    const std::vector<double> blend = randomBlends(w, rng);
    auto path = CornerPath::create(w, blend);
    ASSERT_TRUE(path);
    for (const CornerPiece& piece : path->pieces()) {
      if (piece.corner < 0) continue;
      const auto k = static_cast<size_t>(piece.corner);
      const JointVector d_in = (w[k] - w[k - 1]).normalized();
      const JointVector d_out = (w[k + 1] - w[k]).normalized();
      // q - w_k = -alpha d_in + beta d_out with alpha, beta >= 0, alpha + beta <= l.
      Eigen::Matrix<double, kDof, 2> A;
      A.col(0) = -d_in;
      A.col(1) = d_out;
      for (int i = 0; i <= 50; ++i) {
        const JointVector q = path->at(piece.s0 + (piece.s1 - piece.s0) * i / 50).q;
        const Eigen::Vector2d ab = A.colPivHouseholderQr().solve(q - w[k]);
        EXPECT_LT((A * ab - (q - w[k])).norm(), 1e-12);
        EXPECT_GE(ab[0], -1e-12);
        EXPECT_GE(ab[1], -1e-12);
        EXPECT_LE(ab[0] + ab[1], blend[k] * (1 + 1e-12));
      }
    }
  }
}

TEST(CornerPath, RefusesOverlappingBlendsAndASharpTurn) {
  const std::vector<JointVector> w{JointVector::Zero(), JointVector::Unit(0),
                                   JointVector::Unit(0) + JointVector::Unit(1),
                                   JointVector::Unit(1)};
  EXPECT_TRUE(CornerPath::create(w, {0, 0.5, 0.5, 0}));
  auto overlap = CornerPath::create(w, {0, 0.6, 0.5, 0});
  ASSERT_FALSE(overlap);
  EXPECT_EQ(overlap.error().message, "the blends at waypoints 2 and 3 overlap on their segment");
  auto sharp = CornerPath::create(w, {0, 0.5, 0, 0});
  ASSERT_FALSE(sharp);
  EXPECT_EQ(sharp.error().message, "the path turns at waypoint 3 without a blend");
}

/// Every 1 ms and at 4000 random instants: within the limits (to rounding), continuous.
void expectWithinLimits(const PathMove& move, const JointVector& v, const JointVector& a,
                        std::mt19937_64& rng) {
  std::uniform_real_distribution<double> when(0, move.duration());
  std::vector<double> times;
  for (double t = 0; t <= move.duration(); t += 1e-3) times.push_back(t);
  for (int i = 0; i < 4000; ++i) times.push_back(when(rng));
  for (double t : times) {
    const JointState s = move.at(t);
    ASSERT_TRUE((s.qd.cwiseAbs().array() <= v.array() * (1 + 1e-9)).all())
        << t << ": " << (s.qd.cwiseAbs().array() / v.array()).maxCoeff();
    ASSERT_TRUE((s.qdd.cwiseAbs().array() <= a.array() * (1 + 1e-9)).all())
        << t << ": " << (s.qdd.cwiseAbs().array() / a.array()).maxCoeff() << " of "
        << move.duration() << " s, slowed " << move.slowdown();
  }
}

TEST(PathMove, RandomRoundedPathsKeepTheLimitsAtEverySampleAndEndAtRest) {
  const RobotModel robot = test::robot("seed6r");
  std::mt19937_64 rng(13);
  for (int c = 0; c < test::caseCount(60); ++c) {
    const std::vector<JointVector> w = randomPolyline(rng);
    auto path = CornerPath::create(w, randomBlends(w, rng));
    ASSERT_TRUE(path);
    const double speed = std::uniform_real_distribution<double>(0.1, 1.0)(rng);
    const JointVector v = robot.maxVelocities() * speed;
    const JointVector a = robot.maxAccelerations() * speed * speed;
    auto move = PathMove::create(std::make_shared<const CornerPath>(*path), v, a);
    ASSERT_TRUE(move) << move.error().message;
    expectWithinLimits(*move, v, a, rng);
    EXPECT_EQ(move->at(0).q, w.front());
    EXPECT_EQ(move->at(move->duration()).q, w.back());
    EXPECT_EQ(move->at(0).qd, JointVector::Zero());
    EXPECT_EQ(move->at(move->duration()).qd, JointVector::Zero());
    // Just inside the ends the arm is all but at rest and at the ends (continuity).
    EXPECT_LT((move->at(1e-7).q - w.front()).norm(), 1e-9);
    EXPECT_LT((move->at(move->duration() - 1e-7).q - w.back()).norm(), 1e-9);
    EXPECT_LT(move->at(move->duration() - 1e-7).qd.norm(), 1e-4);
    // Something binds: a time-optimal timing is at a limit somewhere.
    bool binds = false;
    for (const PathBindingSpan& span : move->bindings())
      binds |= span.binding.kind == PathBinding::Kind::JointVelocity ||
               span.binding.kind == PathBinding::Kind::JointAcceleration;
    EXPECT_TRUE(binds);
  }
}

TEST(PathMove, AStraightLineTakesTheBangCoastBangTime) {
  // One segment: the time-optimal rest-to-rest time of the leading joint under v and a,
  // d / v + v / a (coasting) or 2 sqrt(d / a), within the grid's 0.2 % margin and a step.
  const RobotModel robot = test::robot("seed6r");
  for (const double d : {0.05, 0.5, 2.0}) {
    const JointVector delta = JointVector::Unit(0) * d;
    auto path = CornerPath::create({JointVector::Zero(), delta}, {0, 0});
    ASSERT_TRUE(path);
    const double v = robot.limits(0).max_velocity, a = robot.limits(0).max_acceleration;
    auto move = PathMove::create(std::make_shared<const CornerPath>(*path), robot.maxVelocities(),
                                 robot.maxAccelerations());
    ASSERT_TRUE(move);
    const double optimum = d * a > v * v ? d / v + v / a : 2 * std::sqrt(d / a);
    EXPECT_GE(move->duration(), optimum * (1 - 1e-9)) << d;
    EXPECT_LE(move->duration(), optimum * 1.01) << d;
  }
}

/// The route's executed curve, free by the continuous check: the speed bound is the scaled
/// velocity limits (held at every sample, tested above and below).
double routeContact(const Route& route, const ConfigurationValidity& validity,
                    const JointVector& v_max, const ContinuousCheck& check) {
  return firstContact(
      validity, [&](double t) { return route.at(t).q; }, route.duration(), v_max, check);
}

/// s: the route searches' time limit in these tests (see expectRoutesTimedAsOnePath).
constexpr double kSearchTimeLimit = 60;

void expectRoutesTimedAsOnePath(const Problem& p) {
  const RobotModel& robot = p.task.robot;
  const JointVector v = robot.maxVelocities() * p.speed;
  const JointVector a = robot.maxAccelerations() * p.speed * p.speed;
  std::mt19937_64 rng(14);
  double sum_ours = 0, sum_old = 0;
  for (int seed = 1; seed <= test::caseCount(30); ++seed) {
    RouteRequest request;
    request.from = p.from;
    request.to = p.to;
    request.profile = p.profile;
    request.speed = p.speed;
    request.path.seed = static_cast<std::uint32_t>(seed);
    // The seeded search gives the same path however long it takes: the limit only guards
    // against a hang (a sanitizer build on a busy machine takes well over the default 1 s).
    request.path.time_limit = kSearchTimeLimit;
    auto route = routeJointMove(robot, *p.validity, request);
    ASSERT_TRUE(route) << seed << ": " << route.error().message;
    ASSERT_FALSE(route->path.direct) << "the straight move must collide for this test";
    ASSERT_EQ(route->paths.size(), static_cast<size_t>(route->stops + 1));
    EXPECT_TRUE(route->moves.empty());
    // Free by the continuous bound along what runs, and at rest exactly at from and to.
    EXPECT_LT(routeContact(*route, *p.validity, v, request.path.check), 0) << seed;
    EXPECT_EQ(route->at(0).q, p.from);
    EXPECT_EQ(route->at(route->duration()).q, p.to);
    EXPECT_EQ(route->at(0).qd, JointVector::Zero());
    EXPECT_EQ(route->at(route->duration()).qd, JointVector::Zero());
    for (const PathMove& m : route->paths) expectWithinLimits(m, v, a, rng);
    // Never longer than the per-segment timing of the same path.
    auto old = timeRouteBySegments(robot, *p.validity, route->path.waypoints, request, nullptr);
    ASSERT_TRUE(old);
    double old_duration = 0;
    for (const JointMove& m : *old) old_duration += m.duration;
    EXPECT_LE(route->duration(), old_duration) << seed;
    sum_ours += route->duration();
    sum_old += old_duration;
    // The same seed, the same route.
    auto again = routeJointMove(robot, *p.validity, request);
    ASSERT_TRUE(again);
    ASSERT_EQ(again->duration(), route->duration());
    for (int i = 0; i <= 200; ++i) {
      const double t = route->duration() * i / 200;
      ASSERT_EQ(again->at(t).q, route->at(t).q);
      ASSERT_EQ(again->at(t).qd, route->at(t).qd);
    }
  }
  ::testing::Test::RecordProperty("duration_ratio", std::to_string(sum_ours / sum_old));
  std::printf("duration ours / per segment: %.4f\n", sum_ours / sum_old);
}

TEST(RouteTiming, PostRoutesAreFreeWithinTheLimitsAndFasterThanPerSegment) {
  expectRoutesTimedAsOnePath(postProblem());
}

TEST(RouteTiming, ShelfRoutesAreFreeWithinTheLimitsAndFasterThanPerSegment) {
  expectRoutesTimedAsOnePath(shelfProblem());
}

TEST(RouteTiming, TheShelfExampleRoutesAroundTheTable) {
  expectRoutesTimedAsOnePath(exampleProblem("shelf_cell.yaml", "movej 'in_front'"));
}

TEST(RouteTiming, AnScurveKeepsThePerSegmentTimingWithinItsJerkLimits) {
  Problem p = postProblem();
  RouteRequest request;
  request.from = p.from;
  request.to = p.to;
  request.profile = ProfileType::SCurve;
  request.speed = p.speed;
  request.path.time_limit = kSearchTimeLimit;
  auto route = routeJointMove(p.task.robot, *p.validity, request);
  ASSERT_TRUE(route) << route.error().message;
  EXPECT_TRUE(route->paths.empty());
  ASSERT_EQ(route->moves.size(), route->path.waypoints.size() - 1);
  for (const JointMove& m : route->moves) {
    EXPECT_LT(firstContact(*p.validity, m, request.path.check), 0);
    for (int i = 0; i < kDof; ++i) {
      const double s3 = p.speed * p.speed * p.speed;
      EXPECT_LE(m.joints[static_cast<size_t>(i)].peaks().jerk,
                p.task.robot.limits(i).max_jerk * s3 * (1 + 1e-9));
    }
  }
}

}  // namespace
}  // namespace pickplace
