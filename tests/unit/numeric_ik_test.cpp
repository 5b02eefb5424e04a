// The numeric IK: success rate and accuracy from random seeds, limits, position-only mode, the
// fallback through IkSolver (ur5 with IkOptions::force_numeric, the UR closed form's peer; an arm
// outside every closed-form class), and its failures.
#include <gtest/gtest.h>

#include <random>

#include "allocation_counter.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/kinematics/numeric_ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using test::robot;

void successRate(const RobotModel& model, int cases, std::uint64_t seed, double min_rate) {
  std::mt19937_64 rng(seed);
  NumericIkOptions options;
  int successes = 0, restarts = 0;
  for (int n = 0; n < cases; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const JointVector start = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    options.seed = static_cast<std::uint64_t>(n) + 1;
    const NumericIkResult r = solveNumericIk(model, X, start, options);
    ASSERT_TRUE(r.q.allFinite());
    EXPECT_TRUE(model.withinLimits(r.q));
    if (!r.success) continue;
    ++successes;
    restarts += r.restarts;
    const Pose Y = forwardKinematics(model, r.q);
    EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9);
    EXPECT_LT(rotationAngleBetween(Y.linear(), X.linear()), 1e-9);
    EXPECT_NEAR(r.position_error, (Y.translation() - X.translation()).norm(), 1e-15);
    EXPECT_GT(r.iterations, 0);
  }
  const double rate = static_cast<double>(successes) / cases;
  EXPECT_GE(rate, min_rate) << model.name() << ": " << successes << " of " << cases;
  ::testing::Test::RecordProperty("success_rate", std::to_string(rate));
  ::testing::Test::RecordProperty("mean_restarts",
                                  std::to_string(static_cast<double>(restarts) / cases));
}

TEST(NumericIk, Ur5SuccessRateFromRandomSeeds) {
  successRate(robot("ur5"), test::caseCount(10000), 11, 0.999);
}
TEST(NumericIk, Seed6rSuccessRateFromRandomSeeds) {
  successRate(robot("seed6r"), test::caseCount(10000), 12, 0.999);
}
TEST(NumericIk, Puma560SuccessRateFromRandomSeeds) {
  // Narrow joint limits (joint 2: +-110 deg, joint 5: +-100 deg): poses whose only solution
  // within the limits lies next to one have small basins; measured 99.95% (2000 cases).
  successRate(robot("puma560"), test::caseCount(2000), 13, 0.99);
}

TEST(NumericIk, ConvergesFromANearbySeedWithoutRestarts) {
  const RobotModel model = robot("ur5");
  std::mt19937_64 rng(14);
  std::normal_distribution<double> noise(0.0, 0.05);
  int same = 0;
  for (int n = 0; n < 100; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    JointVector seed = q;
    for (int i = 0; i < kDof; ++i) seed[i] += noise(rng);
    const NumericIkResult r = solveNumericIk(model, forwardKinematics(model, q), seed);
    ASSERT_TRUE(r.success);
    EXPECT_EQ(r.restarts, 0);
    EXPECT_LT(r.iterations, 20);
    same += (r.q - q).norm() < 1e-6 ? 1 : 0;  // the solution nearby, not another branch
  }
  EXPECT_GE(same, 95);  // the rest: next to a singularity, where another solution is as near
}

TEST(NumericIk, PositionOnly) {
  const RobotModel model = robot("ur5");
  NumericIkOptions options;
  options.position_only = true;
  std::mt19937_64 rng(15);
  for (int n = 0; n < 50; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const NumericIkResult r = solveNumericIk(model, X, JointVector::Zero(), options);
    ASSERT_TRUE(r.success);
    EXPECT_LT((forwardKinematics(model, r.q).translation() - X.translation()).norm(), 1e-9);
    EXPECT_EQ(r.orientation_error, 0.0);
  }
}

TEST(NumericIk, UnreachableReportsItsBestAttempt) {
  const RobotModel model = robot("ur5");
  Pose X = Pose::Identity();
  X.translation() = Vector3(0.7, 0.7, 0.3);  // ~1 m away: the UR5 reaches ~0.95 m
  NumericIkOptions options;
  options.max_restarts = 5;
  const NumericIkResult r = solveNumericIk(model, X, JointVector::Zero(), options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.restarts, 5);
  EXPECT_GT(r.position_error, 0.01);
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_TRUE(model.withinLimits(r.q));
}

TEST(NumericIk, ProjectToLimitsWrapsThenClamps) {
  const RobotModel model = robot("puma560");  // joint 1: +-160 deg, joint 4: +-266 deg
  JointVector q;
  q << 170 * kDegToRad, 0, 0, 300 * kDegToRad, 0, -400 * kDegToRad;
  const JointVector p = projectToLimits(model, q);
  EXPECT_NEAR(p[0], 160 * kDegToRad, 1e-12);  // 170 - 360 = -190 is outside too: clamped
  EXPECT_NEAR(p[3], -60 * kDegToRad, 1e-12);  // the same angle, within the limits
  EXPECT_NEAR(p[5], -40 * kDegToRad, 1e-12);
  EXPECT_TRUE(model.withinLimits(p));
}

/// ur5 has the UR closed form now: the numeric solver through IkSolver on request.
IkSolver numericSolver(const RobotModel& model, IkOptions options = {}) {
  options.force_numeric = true;
  return IkSolver(model, options);
}

TEST(NumericIk, IkSolverNumericForUr5) {
  const RobotModel model = robot("ur5");
  const IkSolver solver = numericSolver(model);
  ASSERT_FALSE(solver.isAnalytic());
  std::mt19937_64 rng(16);
  for (int n = 0; n < 50; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const IkResult r = solver.solveAll(X, model.home());
    ASSERT_EQ(r.diagnostics.failure, IkFailure::None) << r.describe();
    EXPECT_FALSE(r.diagnostics.analytic);
    ASSERT_GE(r.solutions.size(), 1u);
    EXPECT_FALSE(r.solutions[0].has_branch);
    EXPECT_TRUE(r.solutions[0].within_limits);
    EXPECT_GT(r.diagnostics.iterations, 0);
    EXPECT_LT(r.diagnostics.position_error, 1e-10);
    EXPECT_LT(r.diagnostics.orientation_error, 1e-10);
    const auto nearest = solver.solveNearest(X, q);
    ASSERT_TRUE(nearest);
    EXPECT_LT((nearest->q - q).norm(), 1e-6);  // from q itself: q
  }
  EXPECT_FALSE(solver.solveBranch(forwardKinematics(model, model.home()), Branch{}, model.home()));
}

TEST(NumericIk, IkSolverCollectsDistinctSolutions) {
  const RobotModel model = robot("ur5");
  IkOptions options;
  options.numeric_solutions = 8;
  options.max_restarts = 200;
  const IkSolver solver = numericSolver(model, options);
  JointVector q;
  q << 0.3, -1.2, 1.4, -0.8, 1.1, 0.4;
  const Pose X = forwardKinematics(model, q);
  const IkResult r = solver.solveAll(X, q);
  EXPECT_GE(r.solutions.size(), 4u) << r.describe();
  for (const IkSolution& s : r) {
    const Pose Y = forwardKinematics(model, s.q);
    EXPECT_LT((Y.translation() - X.translation()).norm(), 1e-9);
    for (const IkSolution& t : r) {
      if (&s != &t) {
        EXPECT_GT((s.q - t.q).norm(), 1e-6);
      }
    }
  }
  // Reproducible: the same call gives the same answer.
  const IkResult again = solver.solveAll(X, q);
  ASSERT_EQ(again.solutions.size(), r.solutions.size());
  for (size_t i = 0; i < r.solutions.size(); ++i) {
    EXPECT_EQ(again.solutions[i].q, r.solutions[i].q);
  }
}

TEST(NumericIk, IkSolverFailuresExplainThemselves) {
  const IkSolver solver = numericSolver(robot("ur5"));
  Pose X = Pose::Identity();
  X.translation() = Vector3(2.0, 0, 0);
  IkResult r = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_NE(r.describe().find("out of reach by"), std::string::npos) << r.describe();
  X.translation() = Vector3(0.7, 0.7, 0.3);  // within the link-length bound, still unreachable
  r = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::NoConvergence);
  EXPECT_NE(r.describe().find("out of reach"), std::string::npos) << r.describe();
  X.matrix()(1, 1) = NAN;
  EXPECT_EQ(solver.solveAll(X, JointVector::Zero()).diagnostics.failure, IkFailure::InvalidPose);
}

TEST(NumericIk, FallbackForAnArmOutsideTheClass) {
  RobotSpec spec = robot("seed6r").spec();
  spec.joints[2].dh.alpha = 0.2;  // axes 2 and 3 no longer parallel
  const RobotModel model = *RobotModel::create(spec);
  const IkSolver solver(model);
  ASSERT_FALSE(solver.isAnalytic());
  JointVector q;
  q << 0.2, 0.3, -0.4, 0.5, 0.6, 0.7;
  const auto s = solver.solveNearest(forwardKinematics(model, q), JointVector::Zero());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_LT(
      (forwardKinematics(model, s->q).translation() - forwardKinematics(model, q).translation())
          .norm(),
      1e-9);
}

TEST(NumericIk, NoHeapAllocation) {
  const RobotModel model = robot("ur5");
  const Pose X = forwardKinematics(model, model.home());
  JointVector seed = model.home();
  seed[0] += 0.3;
  NumericIkResult r;
  {
    test::ScopedAllocationCount count;
    r = solveNumericIk(model, X, seed);
    EXPECT_EQ(count.count(), 0);
  }
  EXPECT_TRUE(r.success);
}

TEST(AnalyticIk, NoHeapAllocation) {
  const RobotModel model = robot("seed6r");
  const IkSolver solver(model);
  JointVector q;
  q << 0.5, -0.3, 0.8, 1.0, -0.4, 2.5;
  const Pose X = forwardKinematics(model, q);
  IkResult r;
  {
    test::ScopedAllocationCount count;
    r = solver.solveAll(X, q);
    const IkSolution* best = nearestSolution(r, q);
    EXPECT_NE(best, nullptr);
    EXPECT_EQ(count.count(), 0);
  }
  EXPECT_EQ(r.solutions.size(), 16u);
}

}  // namespace
}  // namespace pickplace
