// The UR-class closed form: class detection from the geometry, seeded FK -> IK round trips (10^4
// poses per arm in CI, 10^6 with PICKPLACE_DEEP=1), the numeric solver's solutions all among the
// eight, branch labels against the geometry, singular poses, unreachable poses, joint limits.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <random>
#include <utility>

#include "kinematics/analytic_ik_geometry.hpp"
#include "kinematics/analytic_ik_lanes.hpp"
#include "kinematics/analytic_ik_ur.hpp"
#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using test::robot;

constexpr const char* kUrRobots[] = {"ur5", "ur3e", "ur5e", "ur10e"};

bool deep() {
  const char* d = std::getenv("PICKPLACE_DEEP");
  return d != nullptr && std::string(d) == "1";
}

double angleDiff(double a, double b) {
  return std::abs(std::remainder(a - b, 2 * kPi));
}

double jointGap(const JointVector& a, const JointVector& b) {
  double worst = 0;
  for (int j = 0; j < kDof; ++j) worst = std::max(worst, angleDiff(a[j], b[j]));
  return worst;
}

/// 1e-9 rad, or 1e-15 / sigma_min(J) where the pose pins the joints down less than that.
double conditionedTolerance(const RobotModel& model, const JointVector& q) {
  const Eigen::JacobiSVD<Jacobian> svd(jacobian(model, q));
  return std::max(1e-9, 1e-15 / svd.singularValues()[kDof - 1]);
}

/// The flange pose in the base frame (no base or tool frame in these models).
AnalyticIkSolutions rawSolve(const AnalyticIk& ik, const Pose& X, const JointVector& reference) {
  AnalyticIkSolutions out;
  ik.solve(X, reference, out);
  return out;
}

/// Every valid branch finite and reproducing X to 1e-9 m and 1e-9 rad; counts the failures.
int reproduceFailures(const RobotModel& model, const AnalyticIkSolutions& raw, const Pose& X) {
  int failures = 0;
  for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
    if (!raw.valid[b]) continue;
    const IkSolution& s = raw.solutions[b];
    const bool finite = s.q.allFinite() && std::isfinite(s.singularity.wrist) &&
                        std::isfinite(s.singularity.shoulder) && std::isfinite(s.singularity.elbow);
    if (!finite) {
      ADD_FAILURE() << "branch " << b << " not finite: " << s.q.transpose();
      ++failures;
      continue;
    }
    const Pose Y = forwardKinematics(model, s.q);
    const double ep = (Y.translation() - X.translation()).norm();
    const double eo = rotationAngleBetween(Y.linear(), X.linear());
    if (!(ep <= 1e-9 && eo <= 1e-9)) {
      ADD_FAILURE() << branchLabel(s.branch) << " misses by " << ep << " m, " << eo
                    << " rad: q = " << s.q.transpose();
      ++failures;
    }
  }
  return failures;
}

double distanceToRaw(const AnalyticIkSolutions& raw, const JointVector& q) {
  double best = INFINITY;
  for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
    if (raw.valid[b]) best = std::min(best, jointGap(raw.solutions[b].q, q));
  }
  return best;
}

TEST(UrIk, ClassDetectedFromTheGeometry) {
  for (const char* name : kUrRobots) {
    const IkSolver solver(robot(name));
    EXPECT_TRUE(solver.isAnalytic()) << name << ": " << solver.whyNotAnalytic();
    EXPECT_STREQ(solver.solverClass(), "ur") << name;
    EXPECT_EQ(AnalyticIk::create(robot(name))->ikClass(), AnalyticIkClass::UrWrist);
  }
  for (const char* name : {"seed6r", "puma560"}) {
    EXPECT_STREQ(IkSolver(robot(name)).solverClass(), "opw") << name;
  }
  // ur5 written in modified DH (the same axes): still the UR class.
  {
    RobotSpec spec = robot("ur5").spec();
    const RobotModel standard = robot("ur5");
    spec.convention = DhConvention::Modified;
    // Modified row i: alpha_{i-1}, a_{i-1}, d_i. Shift alpha and a down by one row.
    for (int i = kDof - 1; i >= 0; --i) {
      const auto k = static_cast<size_t>(i);
      spec.joints[k].dh.alpha = i == 0 ? 0.0 : standard.dh(i - 1).alpha;
      spec.joints[k].dh.a = i == 0 ? 0.0 : standard.dh(i - 1).a;
    }
    const RobotModel modified = *RobotModel::create(spec);
    EXPECT_STREQ(IkSolver(modified).solverClass(), "ur");
  }
  // Tilt axis 4 by 5 deg: neither class, the numeric solver, and the message says why.
  RobotSpec spec = robot("ur5").spec();
  spec.joints[2].dh.alpha = 5 * kDegToRad;
  const IkSolver tilted(*RobotModel::create(spec));
  EXPECT_FALSE(tilted.isAnalytic());
  EXPECT_STREQ(tilted.solverClass(), "numeric");
  EXPECT_NE(tilted.whyNotAnalytic().find("no spherical wrist"), std::string::npos)
      << tilted.whyNotAnalytic();
  EXPECT_NE(tilted.whyNotAnalytic().find("nor of the UR class: axis 4 is not parallel"),
            std::string::npos)
      << tilted.whyNotAnalytic();
  // Axis 6 moved off axis 5 (an offset along x of the last row): axes 5 and 6 do not meet.
  spec = robot("ur5").spec();
  spec.joints[4].dh.a = 0.01;  // frame 5, and so axis 6, moved along the common normal
  const IkSolver offset(*RobotModel::create(spec));
  EXPECT_FALSE(offset.isAnalytic());
  EXPECT_NE(offset.whyNotAnalytic().find("axes 5 and 6 do not meet (10 mm apart)"),
            std::string::npos)
      << offset.whyNotAnalytic();
}

/// FK -> raw closed form on random configurations: no NaN, every branch reproduces the pose to
/// 1e-9 m and 1e-9 rad, the generating configuration among them.
void roundTrips(const RobotModel& model, int cases, std::uint64_t seed) {
  const AnalyticIk ik = *AnalyticIk::create(model);
  std::mt19937_64 rng(seed);
  int failures = 0, eight = 0;
  for (int n = 0; n < cases && failures < 10; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const AnalyticIkSolutions raw = rawSolve(ik, X, test::randomConfiguration(model, rng));
    ASSERT_EQ(raw.failure, IkFailure::None) << "case " << n;
    eight += raw.valid_count == 8 ? 1 : 0;
    failures += reproduceFailures(model, raw, X);
    const double d = distanceToRaw(raw, q);
    if (!(d < 1e-9) && !(d < conditionedTolerance(model, q))) {
      ADD_FAILURE() << model.name() << " case " << n << ": q not found (" << d
                    << " rad away): " << q.transpose();
      ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
  // Most random poses of a UR have all eight solutions (the rest lose some to the reach).
  EXPECT_GT(eight, cases / 2) << model.name();
}

TEST(UrIk, RoundTripsOnRandomPoses) {
  const int cases = deep() ? 1000000 : 10000;
  std::uint64_t seed = 1;
  for (const char* name : kUrRobots) roundTrips(robot(name), cases, seed++);
}

TEST(UrIk, RoundTripsWithBaseAndToolFrames) {
  const Pose X_WB = poseFromXyzRpy(Vector3(0.3, -0.2, 0.5), {0.3, -0.2, 1.0});
  const Pose X_FT = poseFromXyzRpy(Vector3(0.01, 0.02, 0.12), {0.5, 0.1, -0.7});
  const RobotModel model = *robot("ur5e").withFrames(X_WB, X_FT);
  const IkSolver solver(model);
  std::mt19937_64 rng(9);
  for (int n = 0; n < test::caseCount(5000); ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const IkResult result = solver.solveAll(X, q);
    ASSERT_FALSE(result.empty()) << result.describe();
    double best = INFINITY;
    for (const IkSolution& s : result) {
      const Pose Y = forwardKinematics(model, s.q);
      ASSERT_LT((Y.translation() - X.translation()).norm(), 1e-9);
      ASSERT_LT(rotationAngleBetween(Y.linear(), X.linear()), 1e-9);
      ASSERT_EQ(s.within_limits, model.withinLimits(s.q));
      best = std::min(best, (s.q - q).cwiseAbs().maxCoeff());
    }
    // +-360 deg limits: the representative nearest to the reference is q itself.
    EXPECT_LT(best, std::max(1e-9, conditionedTolerance(model, q))) << q.transpose();
  }
}

/// Every solution the numeric solver finds from random seeds is one of the eight, and it finds
/// the eight.
TEST(UrIk, NumericSolutionsAreAmongTheEight) {
  for (const char* name : {"ur5e", "ur10e"}) {
    const RobotModel model = robot(name);
    const AnalyticIk ik = *AnalyticIk::create(model);
    IkOptions options;
    options.force_numeric = true;
    options.numeric_solutions = 16;
    options.max_restarts = 60;
    std::mt19937_64 rng(21);
    int numeric_found = 0, closed_form = 0, closed_form_found = 0;
    for (int n = 0; n < test::caseCount(600); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const Pose X = forwardKinematics(model, q);
      options.seed = static_cast<std::uint64_t>(n + 1);
      const IkSolver numeric(model, options);
      const IkResult found = numeric.solveAll(X, test::randomConfiguration(model, rng));
      const AnalyticIkSolutions raw = rawSolve(ik, X, q);
      for (const IkSolution& s : found) {
        ++numeric_found;
        // Near a singularity the numeric answer is pinned down only to 1e-10 / sigma_min.
        const Eigen::JacobiSVD<Jacobian> svd(jacobian(model, s.q));
        const double tol = std::max(1e-6, 1e-9 / svd.singularValues()[kDof - 1]);
        EXPECT_LT(distanceToRaw(raw, s.q), tol)
            << name << " case " << n << ": numeric " << s.q.transpose();
      }
      // And the other way: which of the eight the numeric solver found (modulo 2 pi).
      for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
        if (!raw.valid[b]) continue;
        ++closed_form;
        for (const IkSolution& s : found) {
          if (jointGap(s.q, raw.solutions[b].q) < 1e-6) {
            ++closed_form_found;
            break;
          }
        }
      }
    }
    EXPECT_GT(numeric_found, 4 * test::caseCount(600)) << name;
    // The two solution sets agree: from enough seeds the numeric solver finds the closed
    // form's solutions (all but those its restarts miss).
    EXPECT_GT(closed_form_found, 0.9 * closed_form)
        << name << ": " << closed_form_found << " of " << closed_form;
  }
}

/// Front: the wrist centre on the side of axis 1 that frame 1's x axis points to. Up: the elbow
/// (axis 3) above the line from the shoulder (axis 2) to axis 4, seen from where the arm
/// reaches. Noflip: sin q5 > 0 (q5 = 0 is the wrist singularity of a UR).
TEST(UrIk, BranchLabelsMatchTheGeometry) {
  for (const char* name : {"ur5e", "ur3e"}) {
    const RobotModel model = robot(name);
    const AnalyticIk ik = *AnalyticIk::create(model);
    const AnalyticIkGeometry& g = ik.geometry();
    EXPECT_NEAR(g.psi5, 0.0, 1e-12);
    std::mt19937_64 rng(5);
    int checked_shoulder = 0, checked_elbow = 0, checked_wrist = 0;
    for (int n = 0; n < test::caseCount(20000); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const AnalyticIkSolutions raw = rawSolve(ik, forwardKinematics(model, q), q);
      for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
        if (!raw.valid[b]) continue;
        const IkSolution& s = raw.solutions[b];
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
        const auto plane = [&](const Vector3& p) {
          const Vector3 v = p - F.axis_point[0];
          return Eigen::Vector2d(v.dot(fwd), v.dot(z1));
        };
        const Eigen::Vector2d A = plane(F.axis_point[1]);
        const Eigen::Vector2d B = plane(F.axis_point[2]);
        const Eigen::Vector2d C = plane(F.axis_point[3]);
        const Eigen::Vector2d AC = C - A, AB = B - A;
        // Seen from the side the shoulder reaches to; only where axis 4 lies on that side too.
        const double reach = s.branch.shoulder == Shoulder::Front ? 1.0 : -1.0;
        if (AC.x() * reach > 0.3 * AC.norm() && s.singularity.elbow > 1e-2) {
          const double cross = AC.x() * AB.y() - AC.y() * AB.x();
          const bool above = cross * reach > 0;
          EXPECT_EQ(s.branch.elbow, above ? Elbow::Up : Elbow::Down)
              << name << " " << branchLabel(s.branch) << " q " << s.q.transpose();
          ++checked_elbow;
        }
        if (s.singularity.wrist > 1e-6) {
          EXPECT_EQ(s.branch.wrist, std::sin(s.q[4]) > 0 ? Wrist::NoFlip : Wrist::Flip);
          EXPECT_NEAR(s.singularity.wrist, std::abs(std::sin(s.q[4])), 1e-9);
          ++checked_wrist;
        }
      }
    }
    EXPECT_GT(checked_shoulder, 1000);
    EXPECT_GT(checked_elbow, 1000);
    EXPECT_GT(checked_wrist, 1000);
  }
}

/// Exactly singular and 1e-6 and 1e-9 away: finite, reproducing, the generating configuration
/// found (with the reference at it), the distance reported.
void expectSingularHandled(const RobotModel& model, const JointVector& q, const char* what,
                           double expected_distance, double (*distance)(const IkSolution&)) {
  const AnalyticIk ik = *AnalyticIk::create(model);
  const Pose X = forwardKinematics(model, q);
  const AnalyticIkSolutions raw = rawSolve(ik, X, q);
  ASSERT_GT(raw.valid_count, 0) << what;
  EXPECT_EQ(reproduceFailures(model, raw, X), 0) << what;
  EXPECT_LT(distanceToRaw(raw, q), std::max(1e-6, conditionedTolerance(model, q)))
      << what << ": " << q.transpose();
  double nearest = INFINITY;
  for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
    if (raw.valid[b]) nearest = std::min(nearest, distance(raw.solutions[b]));
  }
  EXPECT_NEAR(nearest, expected_distance, 1e-6 + 1e-3 * expected_distance) << what;
  // Through IkSolver too: limits and representatives on top stay finite.
  const IkResult result = IkSolver(model).solveAll(X, q);
  ASSERT_FALSE(result.empty()) << what;
  for (const IkSolution& s : result) EXPECT_TRUE(s.q.allFinite()) << what;
}

TEST(UrIk, WristSingularity) {
  const RobotModel model = robot("ur5e");
  const auto wrist = [](const IkSolution& s) { return s.singularity.wrist; };
  std::mt19937_64 rng(12);
  for (int n = 0; n < 50; ++n) {
    JointVector q = test::randomConfiguration(model, rng);
    for (const double q5 : {0.0, kPi, -kPi}) {
      for (const double off : {0.0, 1e-9, -1e-9, 1e-6}) {
        q[4] = q5 + off;
        expectSingularHandled(model, q, "wrist", std::abs(std::sin(q[4])), wrist);
      }
    }
  }
  // Exactly singular with the reference at q: q itself comes back (q6 from the reference).
  JointVector q;
  q << 0.3, -1.1, 1.2, -0.4, 0.0, 0.7;
  const AnalyticIk ik = *AnalyticIk::create(model);
  const AnalyticIkSolutions raw = rawSolve(ik, forwardKinematics(model, q), q);
  EXPECT_LT(distanceToRaw(raw, q), 1e-9);
}

TEST(UrIk, ElbowStretched) {
  // q3 = 0: the upper arm and forearm in line (UR's a2 and a3 lie along one line).
  const RobotModel model = robot("ur10e");
  const auto elbow = [](const IkSolution& s) { return s.singularity.elbow; };
  std::mt19937_64 rng(13);
  for (int n = 0; n < 50; ++n) {
    JointVector q = test::randomConfiguration(model, rng);
    for (const double off : {0.0, 1e-9, -1e-6}) {
      q[2] = off;
      expectSingularHandled(model, q, "elbow", std::abs(std::sin(off)), elbow);
    }
  }
}

/// The wrist centre's distance from the plane of axis 1 and axis 2's direction, from FK.
double shoulderDistance(const RobotModel& model, const AnalyticIkGeometry& g,
                        const JointVector& q) {
  const LinkFrames F = linkFrames(model, q);
  const Vector3 r = F.flange() * g.c_F - F.axis_point[0];
  const Vector3 u = F.axis_direction[1];
  const Vector3 z1 = F.axis_direction[0];
  return (r - r.dot(u) * u - r.dot(z1) * z1).norm();
}

TEST(UrIk, ShoulderSingularity) {
  // UR arms have a shoulder offset: the singular poses have the wrist centre at that distance
  // from axis 1 (front and back coincide). Found by bisection on q2 for the sign change of the
  // wrist centre's position along the arm plane.
  const RobotModel model = robot("ur5e");
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  const auto shoulder = [](const IkSolution& s) { return s.singularity.shoulder; };
  const auto along = [&](JointVector q) {
    const LinkFrames F = linkFrames(model, q);
    const Vector3 r = F.flange() * g.c_F - F.axis_point[0];
    const Vector3 z1 = F.axis_direction[0], u = F.axis_direction[1];
    return r.dot(z1.cross(u));
  };
  std::mt19937_64 rng(14);
  int tested = 0;
  for (int n = 0; n < 200 && tested < 20; ++n) {
    JointVector q = test::randomConfiguration(model, rng);
    JointVector lo = q, hi = q;
    lo[1] = -kPi / 2 - 1.2;
    hi[1] = -kPi / 2 + 1.2;
    if (along(lo) * along(hi) > 0) continue;
    for (int it = 0; it < 200; ++it) {
      JointVector mid = lo;
      mid[1] = 0.5 * (lo[1] + hi[1]);
      (along(mid) * along(lo) > 0 ? lo : hi) = mid;
    }
    q = lo;
    ++tested;
    EXPECT_LT(shoulderDistance(model, g, q), 1e-12);
    expectSingularHandled(model, q, "shoulder", shoulderDistance(model, g, q), shoulder);
    for (const double off : {1e-9, 1e-6}) {
      JointVector p = q;
      p[1] += off;
      expectSingularHandled(model, p, "near the shoulder", shoulderDistance(model, g, p), shoulder);
    }
  }
  EXPECT_GE(tested, 10);

  // A UR-class arm without a shoulder offset (d4 = 0): the wrist centre on axis 1 leaves q1
  // free; it comes from the reference.
  RobotSpec spec = robot("ur5e").spec();
  spec.joints[3].dh.d = 0;
  const RobotModel no_offset = *RobotModel::create(spec);
  ASSERT_STREQ(IkSolver(no_offset).solverClass(), "ur");
  JointVector q;
  q << 0.4, -1.2, 1.9, 0.3, 0.8, -0.5;
  // q3 chosen so that the upper arm and forearm bring the wrist centre over axis 1: bisection.
  const AnalyticIkGeometry g0 = AnalyticIk::create(no_offset)->geometry();
  const auto along0 = [&](JointVector p) {
    const LinkFrames F = linkFrames(no_offset, p);
    const Vector3 r = F.flange() * g0.c_F - F.axis_point[0];
    return r.dot(F.axis_direction[0].cross(F.axis_direction[1]));
  };
  JointVector lo = q, hi = q;
  lo[1] = -kPi / 2 - 1.0;
  hi[1] = -kPi / 2 + 1.0;
  ASSERT_LT(along0(lo) * along0(hi), 0);
  for (int it = 0; it < 200; ++it) {
    JointVector mid = lo;
    mid[1] = 0.5 * (lo[1] + hi[1]);
    (along0(mid) * along0(lo) > 0 ? lo : hi) = mid;
  }
  EXPECT_LT(shoulderDistance(no_offset, g0, lo), 1e-12);
  expectSingularHandled(no_offset, lo, "wrist centre on axis 1",
                        shoulderDistance(no_offset, g0, lo), shoulder);
}

TEST(UrIk, UnreachablePosesSayWhy) {
  const RobotModel model = robot("ur5e");
  const IkSolver solver(model);
  // 2 m away: beyond the stretched arm.
  Pose far = Pose::Identity();
  far.translation() = Vector3(2.0, 0.3, 0.4);
  const IkResult r = solver.solveAll(far, JointVector::Zero());
  EXPECT_TRUE(r.empty());
  EXPECT_EQ(r.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(r.diagnostics.reach_bound, ReachBound::TooFar);
  EXPECT_GT(r.diagnostics.out_of_reach_by, 0.9);
  EXPECT_LT(r.diagnostics.out_of_reach_by, 1.2);
  EXPECT_NE(r.describe().find("out of reach by"), std::string::npos) << r.describe();
  EXPECT_EQ(r.errorKind(), ErrorKind::Unreachable);
  // The wrist centre nearer to axis 1 than the shoulder offset: the flange's axis 6 through the
  // base axis, tool pointing down.
  const AnalyticIkGeometry g = AnalyticIk::create(model)->geometry();
  Pose near = Pose::Identity();
  near.linear() = Eigen::AngleAxisd(kPi, Vector3::UnitX()).toRotationMatrix();
  near.translation() = Vector3(0.0, 0.0, 0.5) - near.linear() * g.c_F;
  const IkResult n = solver.solveAll(near, JointVector::Zero());
  EXPECT_TRUE(n.empty());
  EXPECT_EQ(n.diagnostics.failure, IkFailure::OutOfReach);
  EXPECT_EQ(n.diagnostics.reach_bound, ReachBound::ShoulderOffset);
  EXPECT_NEAR(n.diagnostics.out_of_reach_by, 0.1333, 1e-9);
}

TEST(UrIk, JointLimitsAndRepresentatives) {
  // +-360 deg on every joint: each branch has several representatives; the nearest comes first.
  const RobotModel model = robot("ur5e");
  const IkSolver solver(model);
  JointVector q;
  q << 0.3, -1.1, 1.2, -0.4, 0.9, 0.7;
  const IkResult all = solver.solveAll(forwardKinematics(model, q), q);
  EXPECT_EQ(all.solutions.size(), static_cast<size_t>(kMaxIkSolutions));
  EXPECT_TRUE(all.diagnostics.truncated);
  const auto nearest = solver.solveNearest(forwardKinematics(model, q), q);
  ASSERT_TRUE(nearest);
  EXPECT_LT((nearest->q - q).cwiseAbs().maxCoeff(), 1e-9);
  for (const IkSolution& s : all) EXPECT_EQ(s.within_limits, model.withinLimits(s.q));
  // Joint 1 limited to [1, 1.2] rad: no solution within the limits, and the message names it.
  RobotSpec spec = model.spec();
  spec.joints[0].limits.min = 1.0;
  spec.joints[0].limits.max = 1.2;
  spec.named_poses["home"][0] = 1.1;
  const RobotModel narrow = *RobotModel::create(spec);
  const IkResult limited = IkSolver(narrow).solveAll(forwardKinematics(model, q), q);
  EXPECT_EQ(limited.diagnostics.failure, IkFailure::OutsideLimits);
  EXPECT_EQ(limited.diagnostics.limit_joint, 0);
  EXPECT_EQ(limited.errorKind(), ErrorKind::Limit);
  // solveBranch follows a label.
  const auto branch = solver.solveBranch(forwardKinematics(model, q), nearest->branch, q);
  ASSERT_TRUE(branch);
  EXPECT_LT((branch->q - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(UrIk, OneBranchIsTheSameAsAll) {
  // The LIN planner asks for one branch: the same numbers as the full solve.
  const RobotModel model = robot("ur10e");
  const AnalyticIk ik = *AnalyticIk::create(model);
  std::mt19937_64 rng(17);
  for (int n = 0; n < test::caseCount(2000); ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Pose X = forwardKinematics(model, q);
    const AnalyticIkSolutions all = rawSolve(ik, X, q);
    for (int b = 0; b < kIkBranches; ++b) {
      AnalyticIkSolutions one;
      ik.solve(X, q, one, b);
      ASSERT_EQ(one.valid[static_cast<size_t>(b)], all.valid[static_cast<size_t>(b)]);
      if (!all.valid[static_cast<size_t>(b)]) continue;
      EXPECT_EQ(one.solutions[static_cast<size_t>(b)].q, all.solutions[static_cast<size_t>(b)].q);
    }
  }
}

/// The lane kernels (baseline and this processor's) against the scalar path, branch by branch,
/// on random poses and on poses pushed in or out so that some branches are out of reach. FMA
/// changes the rounding: the joints agree to 1e-12 rad, less next to a singularity.
TEST(UrIk, LanesAgreeWithTheScalarPath) {
  const std::pair<const char*, UrLaneKernel> kernels[] = {{"baseline", baselineUrLaneKernel()},
                                                          {"best", bestUrLaneKernel()}};
  if (kernels[0].second == nullptr) GTEST_SKIP() << "no vector code built";
  for (const char* name : {"ur5e", "ur10e", "ur3e"}) {
    const RobotModel model = robot(name);
    const AnalyticIk ik = *AnalyticIk::create(model);
    const AnalyticIkGeometry& g = ik.geometry();
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> stretch(0.8, 1.3);
    int in_lanes = 0;
    for (int n = 0; n < test::caseCount(20000); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      Pose X = forwardKinematics(model, q);
      if (n % 3 == 0) X.translation() *= stretch(rng);
      AnalyticIkSolutions scalar;
      solveUr(g, X, q, scalar);
      for (const auto& [kernel_name, kernel] : kernels) {
        AnalyticIkLanes lanes;
        if (!kernel(g, X, lanes)) continue;
        ++in_lanes;
        AnalyticIkSolutions out;
        lanesToSolutions(lanes, out);
        ASSERT_EQ(out.valid_count, scalar.valid_count) << name << " " << kernel_name << " " << n;
        for (size_t b = 0; b < static_cast<size_t>(kIkBranches); ++b) {
          ASSERT_EQ(out.valid[b], scalar.valid[b]) << name << " " << n << " branch " << b;
          if (!out.valid[b]) continue;
          const IkSolution &l = out.solutions[b], &s = scalar.solutions[b];
          EXPECT_EQ(l.branch, s.branch);
          // Next to a singularity the rounding is amplified by one over its distance.
          const double tol = 1e-12 + 1e-14 / s.singularity.elbow + 1e-14 / s.singularity.wrist;
          EXPECT_LT(jointGap(l.q, s.q), tol)
              << name << " " << kernel_name << " case " << n << " branch " << b << ": "
              << l.q.transpose() << " vs " << s.q.transpose();
          EXPECT_NEAR(l.singularity.wrist, s.singularity.wrist, tol);
          EXPECT_NEAR(l.singularity.shoulder, s.singularity.shoulder, 1e-15);
          EXPECT_NEAR(l.singularity.elbow, s.singularity.elbow, tol);
        }
      }
    }
    // Most poses are regular: the lanes are in use.
    EXPECT_GT(in_lanes, test::caseCount(20000)) << name;
  }
}

TEST(UrIk, ReachOfTheWristCentre) {
  // UR5e: sqrt((a2 + a3 + d5)^2 + d4^2), the stretched arm with wrist 2 in line.
  const double expected = std::hypot(0.425 + 0.3922 + 0.0997, 0.1333);
  EXPECT_NEAR(AnalyticIk::create(robot("ur5e"))->wristCentreReach(), expected, 1e-12);
}

}  // namespace
}  // namespace pickplace
