// The analytic IK: the report's checks, seeded FK -> IK round trips, branch labels against the
// geometry, singularities, unreachable and invalid poses, joint limits and 2 pi representatives.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "kinematics/analytic_ik_general.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using test::robot;

double angleDiff(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * kPi));
}

/// Every solution reproduces the pose to 1e-9 m and 1e-9 rad and is finite.
void expectAllReproduce(const RobotModel& model, const IkResult& result, const Pose& X,
                        double tol = 1e-9) {
  for (const IkSolution& s : result) {
    ASSERT_TRUE(s.q.allFinite());
    const Pose Y = forwardKinematics(model, s.q);
    EXPECT_LT((Y.translation() - X.translation()).norm(), tol) << branchLabel(s.branch);
    EXPECT_LT(rotationAngleBetween(Y.linear(), X.linear()), tol) << branchLabel(s.branch);
    EXPECT_TRUE(std::isfinite(s.singularity.wrist) && std::isfinite(s.singularity.shoulder) &&
                std::isfinite(s.singularity.elbow));
    EXPECT_EQ(s.within_limits, model.withinLimits(s.q));
  }
}

/// The smallest max-norm distance of q from a returned solution [rad].
double distanceToSolutions(const IkResult& result, const JointVector& q) {
  double best = INFINITY;
  for (const IkSolution& s : result) best = std::min(best, (s.q - q).cwiseAbs().maxCoeff());
  return best;
}

TEST(AnalyticIk, ClassDetection) {
  EXPECT_TRUE(IkSolver(robot("seed6r")).isAnalytic());
  EXPECT_TRUE(IkSolver(robot("puma560")).isAnalytic());
  // Both have perpendicular wrists: the ZXZ fast path.
  EXPECT_TRUE(AnalyticIk::create(robot("seed6r"))->geometry().zxz_wrist);
  EXPECT_TRUE(AnalyticIk::create(robot("puma560"))->geometry().zxz_wrist);
  // ur5 has no spherical wrist: the UR class (ur_ik_test.cpp), not this one.
  const IkSolver ur5(robot("ur5"));
  EXPECT_TRUE(ur5.isAnalytic()) << ur5.whyNotAnalytic();
  EXPECT_EQ(AnalyticIk::create(robot("ur5"))->ikClass(), AnalyticIkClass::UrWrist);
  // Tilt axis 3: not of the class any more, and the message says so.
  RobotSpec spec = robot("seed6r").spec();
  spec.joints[2].dh.alpha = 0.2;
  const IkSolver tilted(*RobotModel::create(spec));
  EXPECT_FALSE(tilted.isAnalytic());
  EXPECT_NE(tilted.whyNotAnalytic().find("axes 2 and 3 are not parallel"), std::string::npos)
      << tilted.whyNotAnalytic();
  // An offset between axes 5 and 6: no spherical wrist.
  spec = robot("seed6r").spec();
  spec.joints[5].dh.a = 0.01;
  const IkSolver offset(*RobotModel::create(spec));
  EXPECT_FALSE(offset.isAnalytic());
  EXPECT_NE(offset.whyNotAnalytic().find("spherical wrist"), std::string::npos)
      << offset.whyNotAnalytic();
}

TEST(AnalyticIk, ReportChecks) {
  const RobotModel model = robot("seed6r");
  const IkSolver solver(model);
  const double table[4][6] = {{-2.3939, -0.0103, -1.0029, 0.5358, -1.7353, 2.8887},
                              {1.2946, -2.9416, -1.4016, -2.8515, -2.5313, 2.0323},
                              {1.2241, -1.1492, 2.8288, -2.9252, -0.3849, -0.7442},
                              {1.1230, 1.6194, 1.5276, -0.6772, 0.9769, -2.0660}};
  for (const auto& row : table) {
    JointVector q;
    for (int i = 0; i < kDof; ++i) q[i] = row[i];
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, JointVector::Zero());
    ASSERT_EQ(result.diagnostics.failure, IkFailure::None) << result.describe();
    EXPECT_EQ(result.solutions.size(), 16u);  // 8 branches, joint 6 twice (+-360 deg)
    EXPECT_LT(distanceToSolutions(result, q), 1e-9) << q.transpose();
    expectAllReproduce(model, result, X);
    const auto nearest = solver.solveNearest(X, q);
    ASSERT_TRUE(nearest);
    EXPECT_LT((nearest->q - q).cwiseAbs().maxCoeff(), 1e-9);
  }
}

/// 1e-9 rad, or more where the pose cannot pin the joints down that far: next to a singularity
/// a pose error of 1e-15 allows a joint error of 1e-15 / sigma_min(J).
double conditionedTolerance(const RobotModel& model, const JointVector& q) {
  const Eigen::JacobiSVD<Jacobian> svd(jacobian(model, q));
  const double sigma_min = svd.singularValues()[kDof - 1];
  return std::max(1e-9, 1e-15 / sigma_min);
}

/// How far two solutions of the same branch found by two computations that differ only in
/// rounding (FMA, order of operations) may differ [rad]: both reproduce the pose to about 1e-15,
/// which pins the joints down to 1e-15 / sigma_min(J); ten times that, and 1e-12.
double agreementTolerance(const RobotModel& model, const JointVector& q) {
  const Eigen::JacobiSVD<Jacobian> svd(jacobian(model, q));
  return 1e-12 + 1e-14 / svd.singularValues()[kDof - 1];
}

/// a and b (angles modulo 2 pi) within agreementTolerance at b; the SVD only when 1e-12 is not
/// enough, since one per solution would dominate the test.
::testing::AssertionResult solutionsAgree(const RobotModel& model, const JointVector& a,
                                          const JointVector& b) {
  double worst = 0;
  for (int j = 0; j < kDof; ++j) worst = std::max(worst, angleDiff(a[j], b[j]));
  if (worst < 1e-12) return ::testing::AssertionSuccess();
  const double tol = agreementTolerance(model, b);
  if (worst < tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "joints differ by " << worst << " rad (tolerance " << tol
                                       << "): " << a.transpose() << " vs " << b.transpose();
}

void roundTrips(const RobotModel& model, int cases, std::uint64_t seed) {
  const IkSolver solver(model);
  ASSERT_TRUE(solver.isAnalytic()) << solver.whyNotAnalytic();
  std::mt19937_64 rng(seed);
  int failures = 0;
  for (int n = 0; n < cases && failures < 10; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, test::randomConfiguration(model, rng));
    EXPECT_EQ(result.diagnostics.failure, IkFailure::None) << result.describe();
    const double d = distanceToSolutions(result, q);
    EXPECT_LT(d, conditionedTolerance(model, q)) << "case " << n << " q = " << q.transpose();
    for (const IkSolution& s : result) {
      const Pose Y = forwardKinematics(model, s.q);
      const double ep = (Y.translation() - X.translation()).norm();
      const double eo = rotationAngleBetween(Y.linear(), X.linear());
      EXPECT_LT(ep, 1e-9) << "case " << n;
      EXPECT_LT(eo, 1e-9) << "case " << n;
      EXPECT_TRUE(s.q.allFinite());
      EXPECT_EQ(s.within_limits, model.withinLimits(s.q));
      if (!(ep < 1e-9 && eo < 1e-9 && s.q.allFinite())) ++failures;
    }
    if (!(d < conditionedTolerance(model, q))) ++failures;
  }
}

TEST(AnalyticIk, Seed6rRoundTrips) {
  roundTrips(robot("seed6r"), test::caseCount(100000), 1);
}
TEST(AnalyticIk, Puma560RoundTrips) {
  roundTrips(robot("puma560"), test::caseCount(100000), 2);
}

TEST(AnalyticIk, ObliqueWristRoundTrips) {
  // Axes 4 and 5 at 60 deg instead of 90: still spherical, but not a perpendicular wrist, so
  // the general wrist solution (not the ZXZ one) with both wrist branches solved apart.
  RobotSpec spec = robot("seed6r").spec();
  spec.joints[4].dh.alpha = 60 * kDegToRad;
  const RobotModel model = *RobotModel::create(spec);
  ASSERT_TRUE(AnalyticIk::create(model));
  EXPECT_FALSE(AnalyticIk::create(model)->geometry().perpendicular_wrist);
  EXPECT_FALSE(AnalyticIk::create(model)->geometry().zxz_wrist);
  roundTrips(model, test::caseCount(20000), 4);
}

/// Arms of the class with random joint signs (alpha + pi: the axis reversed), joint offsets,
/// link lengths, shoulder and elbow offsets, in both DH conventions: detected, solved in lanes
/// where regular, and every round trip holds. The signs the solver reads from the geometry
/// (axis 3 against axis 2, the forward side, the noflip side) must each come out both ways.
TEST(AnalyticIk, RandomArmsOfTheClassRoundTrip) {
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> angle(-kPi, kPi), scale(0.5, 1.5), unit(0, 1);
  std::array<int, 2> s3_seen{}, forward_seen{}, noflip_seen{};
  for (int variant = 0; variant < 24; ++variant) {
    RobotSpec spec = robot(variant % 2 == 0 ? "seed6r" : "puma560").spec();
    for (size_t j = 0; j < spec.joints.size(); ++j) {
      DhRow& dh = spec.joints[j].dh;
      if (unit(rng) < 0.5) dh.alpha = std::remainder(dh.alpha + kPi, 2 * kPi);
      dh.theta_offset = angle(rng);
      if (j < 4 || j == 5) {  // the wrist's own rows stay spherical
        dh.a *= scale(rng);
        dh.d *= scale(rng);
      }
    }
    if (variant % 3 == 0) spec.joints[2].dh.d += 0.05 * (unit(rng) - 0.5);  // shoulder offset
    const RobotModel model = *RobotModel::create(spec);
    const auto solver = AnalyticIk::create(model);
    ASSERT_TRUE(solver) << "variant " << variant << ": " << solver.error().message;
    const AnalyticIkGeometry& g = solver->geometry();
    ASSERT_TRUE(g.zxz_wrist) << "variant " << variant;
    ++s3_seen[g.s3 > 0 ? 1 : 0];
    ++forward_seen[g.forward_sign > 0 ? 1 : 0];
    ++noflip_seen[g.noflip_sign > 0 ? 1 : 0];
    roundTrips(model, test::caseCount(4000), static_cast<std::uint64_t>(100 + variant));
    // The lanes against the general path on this geometry.
    std::mt19937_64 poses(static_cast<std::uint64_t>(200 + variant));
    for (int n = 0; n < test::caseCount(2000); ++n) {
      const JointVector q = test::randomConfiguration(model, poses);
      const Pose X = chainPose(model, q);
      AnalyticIkSolutions lanes, general;
      solver->solve(X, q, lanes);
      solveGeneral(solver->geometry(), X, q, general);
      ASSERT_EQ(lanes.valid, general.valid) << "variant " << variant << " case " << n;
      for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
        if (!lanes.valid[b]) continue;
        ASSERT_TRUE(solutionsAgree(model, lanes.solutions[b].q, general.solutions[b].q))
            << "variant " << variant << " case " << n << " branch " << b;
      }
    }
  }
  for (const auto& seen : {s3_seen, forward_seen, noflip_seen}) {
    EXPECT_GT(seen[0], 0);
    EXPECT_GT(seen[1], 0);
  }
}

TEST(AnalyticIk, BaseAndToolFramesRoundTrips) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const char* name : {"seed6r", "puma560"}) {
    const Pose X_WB = poseFromXyzRpy(Vector3(0.3, -0.2, 0.5), {0.3, -0.2, 1.0});
    const Pose X_FT = poseFromXyzRpy(Vector3(0.01, 0.02, 0.12), {0.5, 0.1, -0.7});
    const RobotModel model = *robot(name).withFrames(X_WB, X_FT);
    roundTrips(model, test::caseCount(10000), 4);
  }
}

/// Front: the wrist centre on the side of axis 1 that frame 1's x axis points to. Up: the elbow
/// (axis 3) above the line from the shoulder (axis 2) to the wrist centre.
TEST(AnalyticIk, BranchLabelsMatchTheGeometry) {
  for (const char* name : {"seed6r", "puma560"}) {
    const RobotModel model = robot(name);
    const IkSolver solver(model);
    const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
    std::mt19937_64 rng(5);
    int checked_shoulder = 0, checked_elbow = 0;
    for (int n = 0; n < test::caseCount(20000); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const IkResult result = solver.solveAll(forwardKinematics(model, q), q);
      for (const IkSolution& s : result) {
        const LinkFrames F = linkFrames(model, s.q);
        const Vector3 c = F.flange() * g.c_F;
        const Vector3 z1 = F.axis_direction[0];
        const Vector3 x1 = F.X_W[1].linear().col(0);
        const Vector3 fwd = (x1 - x1.dot(z1) * z1).normalized();
        const double side = (c - F.axis_point[0]).dot(fwd);
        if (std::abs(side) > 1e-3) {
          EXPECT_EQ(s.branch.shoulder, side > 0 ? Shoulder::Front : Shoulder::Back) << name;
          ++checked_shoulder;
        }
        // The arm plane: fwd and z1. Shoulder A on axis 2, elbow B on axis 3.
        const Vector3 u = F.axis_direction[1];
        const auto plane = [&](const Vector3& p) {
          const Vector3 v = p - F.axis_point[0];
          return Eigen::Vector2d(v.dot(fwd), v.dot(z1));
        };
        const Eigen::Vector2d A = plane(F.axis_point[1] - (F.axis_point[1] - c).dot(u) * u);
        const Eigen::Vector2d B = plane(F.axis_point[2] - (F.axis_point[2] - c).dot(u) * u);
        const Eigen::Vector2d C = plane(c);
        const Eigen::Vector2d AC = C - A, AB = B - A;
        if (std::abs(AC.x()) > 0.3 * AC.norm() && s.singularity.elbow > 1e-2) {
          const double cross = AC.x() * AB.y() - AC.y() * AB.x();
          const bool above = cross * (AC.x() > 0 ? 1 : -1) > 0;
          EXPECT_EQ(s.branch.elbow, above ? Elbow::Up : Elbow::Down)
              << name << " " << branchLabel(s.branch) << " q " << s.q.transpose();
          ++checked_elbow;
        }
      }
    }
    EXPECT_GT(checked_shoulder, 1000);
    EXPECT_GT(checked_elbow, 1000);
  }
}

TEST(AnalyticIk, WristLabelsSideOfTheSingularity) {
  // seed6r: axes 4 and 6 align at q5 = -pi/2; noflip is the side of q5 = 0, |q5| < pi/2.
  const RobotModel model = robot("seed6r");
  const IkSolver solver(model);
  JointVector q;
  q << 0.2, 0.3, 0.4, 0.5, 0.6, 0.7;
  const IkResult result = solver.solveAll(forwardKinematics(model, q), q);
  for (const IkSolution& s : result) {
    EXPECT_EQ(s.branch.wrist, std::cos(s.q[4]) > 0 ? Wrist::NoFlip : Wrist::Flip);
    EXPECT_NEAR(s.singularity.wrist, std::abs(std::cos(s.q[4])), 1e-12);
  }
  // puma560: aligned at q5 = 0; noflip is q5 > 0.
  const RobotModel puma = robot("puma560");
  const IkResult rp = IkSolver(puma).solveAll(forwardKinematics(puma, q), q);
  for (const IkSolution& s : rp) {
    EXPECT_EQ(s.branch.wrist, s.q[4] > 0 ? Wrist::NoFlip : Wrist::Flip);
    EXPECT_NEAR(s.singularity.wrist, std::abs(std::sin(s.q[4])), 1e-12);
  }
}

TEST(AnalyticIk, EightDistinctBranchesForAGenericPose) {
  const RobotModel model = robot("puma560");
  JointVector q;
  q << 0.3, -0.4, 0.5, 0.6, 0.7, 0.8;
  const IkResult result =
      IkSolver(model).solveAll(forwardKinematics(model, q), JointVector::Zero());
  std::array<int, kIkBranches> seen{};
  for (const IkSolution& s : result) ++seen[static_cast<size_t>(branchIndex(s.branch))];
  for (int n : seen) EXPECT_GE(n, 1);
}

TEST(AnalyticIk, OneBranchEqualsThatBranchOfTheFullSolve) {
  for (const char* name : {"seed6r", "puma560"}) {
    const RobotModel model = robot(name);
    const AnalyticIk solver = *AnalyticIk::create(model);
    std::mt19937_64 rng(31);
    for (int n = 0; n < 500; ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const Pose X = chainPose(model, q);
      AnalyticIkSolutions all, one;
      solver.solve(X, q, all);
      const int b = n % kIkBranches;
      solver.solve(X, q, one, b);
      ASSERT_EQ(one.valid[static_cast<size_t>(b)], all.valid[static_cast<size_t>(b)]) << n;
      for (int i = 0; i < kIkBranches; ++i) {
        const auto k = static_cast<size_t>(i);
        if (i / 2 != b / 2) {
          EXPECT_FALSE(one.valid[k]) << name << " case " << n << " branch " << i;
        } else if (one.valid[k]) {
          EXPECT_EQ(one.solutions[k].q, all.solutions[k].q) << name << " case " << n;
          EXPECT_EQ(one.solutions[k].branch, all.solutions[k].branch);
        }
      }
    }
  }
}

/// The lane path (four arm solutions at once; baseline and AVX2 kernels) against the general
/// one, branch by branch, on random poses and on poses moved in or out so that some arm
/// solutions are out of reach. FMA in the AVX2 kernel changes the rounding, hence
/// agreementTolerance, and angles are compared modulo 2 pi (-pi and pi are the same angle).
TEST(AnalyticIk, LanePathAgreesWithTheGeneralPath) {
  std::vector<std::pair<const char*, detail::IkLaneKernel>> kernels = {
      {"baseline", &detail::solveIkLanesBaseline}};
  if (detail::cpuHasAvx2Fma()) kernels.emplace_back("avx2", detail::solveIkLanesAvx2);
  for (const char* name : {"seed6r", "puma560"}) {
    const RobotModel model = robot(name);
    const AnalyticIk solver = *AnalyticIk::create(model);
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> stretch(0.9, 1.3);
    int regular = 0;
    for (int n = 0; n < test::caseCount(50000); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      Pose X = chainPose(model, q);
      // Every third pose pushed outwards or inwards: some arm solutions out of reach.
      if (n % 3 == 0) X.translation() *= stretch(rng);
      AnalyticIkSolutions general;
      solveGeneral(solver.geometry(), X, q, general);
      for (const auto& [kernel_name, kernel] : kernels) {
        AnalyticIkSolutions lanes;
        solveWith(kernel, solver.geometry(), X, q, lanes);
        ASSERT_EQ(lanes.valid_count, general.valid_count) << name << " " << kernel_name << " " << n;
        ASSERT_EQ(lanes.failure, general.failure);
        for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
          ASSERT_EQ(lanes.valid[b], general.valid[b]) << name << " " << n << " branch " << b;
          if (!lanes.valid[b]) continue;
          const IkSolution &l = lanes.solutions[b], &g = general.solutions[b];
          EXPECT_EQ(l.branch, g.branch);
          ASSERT_TRUE(solutionsAgree(model, l.q, g.q))
              << name << " " << kernel_name << " case " << n << " branch " << b << " (elbow "
              << g.singularity.elbow << ", wrist " << g.singularity.wrist << ")";
          // Next to a singularity its distance is as sensitive as the angles.
          const double tol = 1e-12 + 1e-14 / g.singularity.elbow + 1e-14 / g.singularity.wrist;
          EXPECT_NEAR(l.singularity.wrist, g.singularity.wrist, tol);
          EXPECT_NEAR(l.singularity.shoulder, g.singularity.shoulder, 1e-15);
          EXPECT_NEAR(l.singularity.elbow, g.singularity.elbow, tol);
        }
      }
      // solve() takes this processor's kernel: the same numbers bit for bit.
      AnalyticIkSolutions fast, best;
      solver.solve(X, q, fast);
      solveWith(detail::bestIkLaneKernel(), solver.geometry(), X, q, best);
      for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
        ASSERT_EQ(fast.valid[b], best.valid[b]);
        if (fast.valid[b]) {
          ASSERT_EQ(fast.solutions[b].q, best.solutions[b].q);
        }
      }
      regular += general.valid_count == kIkBranches ? 1 : 0;
    }
    EXPECT_GT(regular, test::caseCount(50000) / 3) << name;  // all 8 branches: lanes in use
  }
}

// --- Singularities -------------------------------------------------------------------------

void expectWristSingularity(const RobotModel& model, double q5_singular) {
  const IkSolver solver(model);
  for (double away : {0.0, 1e-9, -1e-9, 1e-6, -1e-6}) {
    JointVector q;
    q << 0.3, -0.2, 0.4, 0.7, q5_singular + away, -0.5;
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, q);
    ASSERT_EQ(result.diagnostics.failure, IkFailure::None) << result.describe();
    expectAllReproduce(model, result, X);
    EXPECT_LT(distanceToSolutions(result, q), away == 0 ? 1e-9 : 1e-6) << "away " << away;
    for (const IkSolution& s : result) {
      // The solutions of the generating arm (joints 1-3) are the singular ones.
      if ((s.q.head<3>() - q.head<3>()).cwiseAbs().maxCoeff() < 1e-6) {
        EXPECT_NEAR(s.singularity.wrist, std::abs(away), 1e-12);
      }
    }
    if (away == 0) {
      // From another reference: q4 and q6 move by the same amount (the nearest split).
      JointVector ref = q;
      ref[3] += 0.4;
      ref[5] += 0.1;
      const auto s = solver.solveNearest(X, ref);
      ASSERT_TRUE(s);
      EXPECT_NEAR(std::abs(angleDiff(s->q[3], ref[3])), std::abs(angleDiff(s->q[5], ref[5])), 1e-9);
      EXPECT_NEAR(std::abs(angleDiff(s->q[3], ref[3])), 0.25, 1e-9);
      EXPECT_EQ(s->singularity.wrist, s->singularity.wrist);
      EXPECT_LT(s->singularity.wrist, 1e-10);
    }
  }
}

TEST(AnalyticIk, WristSingularitySeed6r) {
  expectWristSingularity(robot("seed6r"), -kPi / 2);
}
TEST(AnalyticIk, WristSingularityPuma560) {
  expectWristSingularity(robot("puma560"), 0.0);
}

TEST(AnalyticIk, ShoulderSingularityWristCentreOnAxis1) {
  const RobotModel model = robot("seed6r");  // no shoulder offset
  const IkSolver solver(model);
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  ASSERT_NEAR(g.beta, 0.0, 1e-15);
  const Rotation R = rotationFromRpy({0.3, -0.4, 0.5});
  for (double away : {0.0, 1e-9, 1e-6}) {
    const Vector3 c(away, 0.0, 0.25);
    Pose X = Pose::Identity();
    X.linear() = R;
    X.translation() = c - R * g.c_F;
    JointVector ref;
    ref << 0.7, 0, 0, 0, 0, 0;
    const IkResult result = solver.solveAll(X, ref);
    ASSERT_EQ(result.diagnostics.failure, IkFailure::None) << result.describe();
    EXPECT_GE(result.solutions.size(), 16u);
    expectAllReproduce(model, result, X);
    for (const IkSolution& s : result) EXPECT_NEAR(s.singularity.shoulder, away, 1e-12);
    if (away == 0) {
      for (const IkSolution& s : result) {
        EXPECT_NEAR(angleDiff(s.q[0], s.branch.shoulder == Shoulder::Front ? 0.7 : 0.7 + kPi), 0.0,
                    1e-12);
      }
    }
  }
}

TEST(AnalyticIk, ShoulderSingularityWithShoulderOffset) {
  // puma560: the wrist centre at the shoulder offset's distance from axis 1: front = back.
  const RobotModel model = robot("puma560");
  const IkSolver solver(model);
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  ASSERT_GT(std::abs(g.beta), 0.1);
  for (double away : {0.0, 1e-9, 1e-6, -0.5 * kReachTolerance}) {
    const double radius = std::abs(g.beta) + away;
    const Vector3 c = g.o1 + radius * Vector3(0.6, 0.8, 0) + 0.3 * g.z1;
    const Rotation R = rotationFromRpy({1.0, 0.2, -0.3});
    Pose X = Pose::Identity();
    X.linear() = R;
    X.translation() = c - R * g.c_F;
    const IkResult result = solver.solveAll(X, JointVector::Zero());
    ASSERT_GT(result.solutions.size(), 0u) << result.describe() << " away " << away;
    expectAllReproduce(model, result, X);
    for (const IkSolution& s : result) {
      // sqrt(rho^2 - beta^2): the wrist centre's distance from the plane of axis 1 and the
      // shoulder offset.
      const double rho = std::abs(g.beta) + std::max(away, 0.0);
      EXPECT_NEAR(s.singularity.shoulder, std::sqrt(rho * rho - g.beta * g.beta), 1e-12);
      EXPECT_TRUE(std::isfinite(s.singularity.shoulder));
    }
  }
  // Nearer to axis 1 than the offset: out of reach, by how much.
  const Vector3 c = g.o1 + (std::abs(g.beta) - 0.01) * Vector3(1, 0, 0) + 0.3 * g.z1;
  Pose X = Pose::Identity();
  X.translation() = c - g.c_F;
  const IkResult result = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(result.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(result.diagnostics.reach_bound, ReachBound::ShoulderOffset);
  EXPECT_NEAR(result.diagnostics.out_of_reach_by, 0.01, 1e-12);
  EXPECT_NE(result.describe().find("out of reach by 10.000 mm"), std::string::npos)
      << result.describe();
}

void expectElbowSingularity(const RobotModel& model, double theta) {
  const IkSolver solver(model);
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  // theta = angle from upper arm to forearm: 0 stretched, pi folded.
  const double q3 = g.s3 * std::remainder(theta - std::atan2(g.sin_psi, g.cos_psi), 2 * kPi);
  for (double away : {0.0, 1e-9, -1e-9, 1e-6, -1e-6}) {
    JointVector q;
    q << 0.4, 0.3, q3 + away, 0.2, 0.9, -0.3;
    if (!model.withinLimits(q)) continue;
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, q);
    ASSERT_EQ(result.diagnostics.failure, IkFailure::None) << result.describe();
    expectAllReproduce(model, result, X);
    EXPECT_LT(distanceToSolutions(result, q), 1e-6) << "away " << away;
    for (const IkSolution& s : result) EXPECT_LT(s.singularity.elbow, 2e-6);
  }
}

TEST(AnalyticIk, ElbowStretched) {
  expectElbowSingularity(robot("seed6r"), 0.0);
  expectElbowSingularity(robot("puma560"), 0.0);
}
TEST(AnalyticIk, ElbowFolded) {
  expectElbowSingularity(robot("seed6r"), kPi);
}

// --- Failures --------------------------------------------------------------------------------

TEST(AnalyticIk, OutOfReachSaysByHowMuch) {
  const RobotModel model = robot("seed6r");
  const IkSolver solver(model);
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  // Wrist centre 1 m in front of the shoulder (axis 2 at 60 mm height).
  const Vector3 c(1.0, 0.0, 0.06);
  Pose X = Pose::Identity();
  X.translation() = c - g.c_F;
  const IkResult far = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(far.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(far.diagnostics.reach_bound, ReachBound::TooFar);
  EXPECT_TRUE(far.empty());
  EXPECT_NEAR(far.diagnostics.out_of_reach_by, 1.0 - (g.upper_arm + g.forearm), 1e-12);
  EXPECT_NE(far.describe().find("out of reach by"), std::string::npos);
  EXPECT_FALSE(solver.solveNearest(X, JointVector::Zero()));
  EXPECT_NE(solver.solveNearest(X, JointVector::Zero()).error().message.find("out of reach"),
            std::string::npos);
  // On the shoulder: inside the folded arm (upper arm 150 mm, forearm 147.6 mm).
  X.translation() = Vector3(0, 0, 0.06) - g.c_F;
  const IkResult near = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(near.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(near.diagnostics.reach_bound, ReachBound::TooNear);
  EXPECT_NEAR(near.diagnostics.out_of_reach_by, g.upper_arm - g.forearm, 1e-12);
  // Just beyond the stretched arm but within the tolerance: solved at the boundary.
  X.translation() = Vector3(g.upper_arm + g.forearm + 0.5 * kReachTolerance, 0, 0.06) - g.c_F;
  const IkResult edge = solver.solveAll(X, JointVector::Zero());
  EXPECT_EQ(edge.diagnostics.failure, IkFailure::None) << edge.describe();
}

TEST(AnalyticIk, InvalidPosesAreRefused) {
  const IkSolver solver(robot("seed6r"));
  Pose X = forwardKinematics(robot("seed6r"), JointVector::Zero());
  Pose bad = X;
  bad.matrix()(0, 3) = NAN;
  IkResult r = solver.solveAll(bad, JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::InvalidPose);
  EXPECT_EQ(r.diagnostics.invalid_reason, InvalidPoseReason::NotFinite);
  EXPECT_NE(r.describe().find("not finite"), std::string::npos);
  bad = X;
  bad.linear() *= 1.01;
  r = solver.solveAll(bad, JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::InvalidPose);
  EXPECT_EQ(r.diagnostics.invalid_reason, InvalidPoseReason::NotOrthonormal);
  EXPECT_NE(r.describe().find("not orthonormal"), std::string::npos);
  bad = X;
  bad.linear().col(0) *= -1;  // a reflection
  r = solver.solveAll(bad, JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::InvalidPose);
  // A NaN reference is not a crash either.
  JointVector nan_ref = JointVector::Constant(NAN);
  r = solver.solveAll(X, nan_ref);
  EXPECT_EQ(r.diagnostics.failure, IkFailure::None);
  for (const IkSolution& s : r) EXPECT_TRUE(s.q.allFinite());
}

TEST(AnalyticIk, OutsideLimitsNamesTheJoint) {
  RobotSpec spec = robot("seed6r").spec();
  spec.joints[0].limits.min = 0.0;
  spec.joints[0].limits.max = 0.5;
  const RobotModel model = *RobotModel::create(spec);
  const IkSolver solver(model);
  JointVector q;
  q << -1.5, 0.3, 0.4, 0.5, 0.6, 0.7;  // joint 1 at -1.5 (or +1.64 for the back branches)
  const IkResult r = solver.solveAll(forwardKinematics(model, q), JointVector::Zero());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::OutsideLimits);
  EXPECT_EQ(r.solutions.size(), 8u);
  EXPECT_EQ(r.diagnostics.limit_joint, 0);
  EXPECT_NEAR(r.diagnostics.limit_violation, kPi - 1.5 - 0.5, 1e-9);  // back: q1 = -1.5 + pi
  for (const IkSolution& s : r) EXPECT_FALSE(s.within_limits);
  EXPECT_NE(r.describe().find("joint 1"), std::string::npos) << r.describe();
  const auto nearest = solver.solveNearest(forwardKinematics(model, q), JointVector::Zero());
  ASSERT_FALSE(nearest);
  EXPECT_NE(nearest.error().message.find("none within the joint limits"), std::string::npos);
}

TEST(AnalyticIk, TwoPiRepresentativesWithinLimits) {
  const RobotModel model = robot("puma560");  // joints 4 and 6: +-266 deg
  const IkSolver solver(model);
  std::mt19937_64 rng(9);
  for (int n = 0; n < 200; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const IkResult r = solver.solveAll(forwardKinematics(model, q), q);
    for (const IkSolution& s : r) {
      if (!s.within_limits) continue;
      for (int j : {3, 5}) {
        // The other representative is listed whenever it lies within the limits too.
        const double other = s.q[j] + (s.q[j] > 0 ? -2 * kPi : 2 * kPi);
        if (std::abs(other) > 266 * kDegToRad) continue;
        JointVector alt = s.q;
        alt[j] = other;
        EXPECT_LT(distanceToSolutions(r, alt), 1e-12);
      }
    }
  }
}

TEST(AnalyticIk, NearestAndBranchSelection) {
  const RobotModel model = robot("seed6r");
  const IkSolver solver(model);
  JointVector q;
  q << 0.5, -0.3, 0.8, 1.0, -0.4, 2.5;
  const Pose X = forwardKinematics(model, q);
  const IkResult all = solver.solveAll(X, q);
  // Nearest: the brute-force minimum of the weighted distance.
  JointVector ref;
  ref << 0.4, -0.2, 0.7, 1.1, -0.3, -3.5;
  JointVector w;
  w << 1, 1, 1, 0.1, 0.1, 0.01;
  const auto nearest = solver.solveNearest(X, ref, w);
  ASSERT_TRUE(nearest);
  for (const IkSolution& s : all) {
    if (s.within_limits) {
      EXPECT_LE(jointDistance(nearest->q, ref, w), jointDistance(s.q, ref, w));
    }
  }
  EXPECT_LT(nearest->q[5], 0);  // the -2 pi representative of joint 6 is nearer to -3.5
  for (int b = 0; b < kIkBranches; ++b) {
    const auto s = solver.solveBranch(X, branchFromIndex(b), q);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_EQ(s->branch, branchFromIndex(b));
    EXPECT_LT((forwardKinematics(model, s->q).translation() - X.translation()).norm(), 1e-9);
  }
  const auto exact = solver.solveBranch(X, solver.solveNearest(X, q)->branch, q);
  EXPECT_LT((exact->q - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AnalyticIk, BranchLabelsParse) {
  for (int b = 0; b < kIkBranches; ++b) {
    const Branch branch = branchFromIndex(b);
    EXPECT_EQ(branchIndex(branch), b);
    EXPECT_EQ(*parseBranch(branchLabel(branch)), branch);
  }
  EXPECT_EQ(branchLabel(Branch{}), "front/up/noflip");
  EXPECT_FALSE(parseBranch("front/up"));
  EXPECT_FALSE(parseBranch("left/up/noflip"));
}

}  // namespace
}  // namespace pickplace
