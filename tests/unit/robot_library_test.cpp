// The built-in library of industrial arms (robots/*.yaml): each loads, gets the closed form its
// geometry calls for, puts the flange where the maker's dimensions say at the zero pose, agrees
// with an independent product-of-exponentials model built from those dimensions and the joint
// directions its comment names (to 1e-12 m), reaches as far as the data sheet says, and its IK
// round-trips.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/formats/robot_file.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using test::robot;

/// A joint axis at q = 0 in the world: direction and a point [m].
struct Axis {
  Vector3 w, p;
};

/// An arm as its data sheet draws it: the axes at the zero pose and the flange there.
struct DataSheetArm {
  const char* name;
  const char* solver;  ///< the closed form the geometry calls for
  std::vector<Axis> axes;
  Pose flange;      ///< X_WF at q = 0
  double reach_mm;  ///< the data sheet's reach, when it is the wrist centre's; 0 otherwise
};

Pose poseAt(const Vector3& p, const Rotation& R) {
  Pose X = Pose::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

/// Tool z out of the flange along +x, tool x down (ABB's tool0 and ROS-Industrial's).
Rotation forwardFlange() {
  Rotation R;
  R << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  return R;
}

Pose poe(const DataSheetArm& arm, const JointVector& q) {
  Pose X = Pose::Identity();
  for (int i = 0; i < kDof; ++i) {
    const Axis& a = arm.axes[static_cast<size_t>(i)];
    const Rotation R = Eigen::AngleAxisd(q[i], a.w.normalized()).toRotationMatrix();
    Pose E = Pose::Identity();
    E.linear() = R;
    E.translation() = a.p - R * a.p;
    X = X * E;
  }
  return X * arm.flange;
}

std::vector<DataSheetArm> dataSheetArms() {
  const Vector3 x = Vector3::UnitX(), y = Vector3::UnitY(), z = Vector3::UnitZ();
  std::vector<DataSheetArm> arms;
  // ABB IRB 120: 290 / 270 / 70 / 302 / 72 mm; axes 2, 3, 5 about +y, 4 and 6 about +x.
  arms.push_back({"abb_irb120",
                  "opw",
                  {{z, {0, 0, 0}},
                   {y, {0, 0, 0.29}},
                   {y, {0, 0, 0.56}},
                   {x, {0, 0, 0.63}},
                   {y, {0.302, 0, 0.63}},
                   {x, {0.302, 0, 0.63}}},
                  poseAt({0.374, 0, 0.63}, forwardFlange()),
                  580});
  // ABB IRB 2400: 100 forward, 615 up / 705 / 135 / 755 / 85 mm.
  arms.push_back({"abb_irb2400",
                  "opw",
                  {{z, {0, 0, 0}},
                   {y, {0.1, 0, 0.615}},
                   {y, {0.1, 0, 1.32}},
                   {x, {0.1, 0, 1.455}},
                   {y, {0.855, 0, 1.455}},
                   {x, {0.855, 0, 1.455}}},
                  poseAt({0.94, 0, 1.455}, forwardFlange()),
                  0});
  // KUKA KR 6 R900 sixx: 25 forward, 400 up / 455 / 35 / 420 / 80 mm; the arm stretched out
  // forward at zero; A1, A4, A6 turn about -z, -x, -x.
  arms.push_back({"kuka_kr6_r900",
                  "opw",
                  {{-z, {0, 0, 0}},
                   {y, {0.025, 0, 0.4}},
                   {y, {0.48, 0, 0.4}},
                   {-x, {0.48, 0, 0.435}},
                   {y, {0.9, 0, 0.435}},
                   {-x, {0.9, 0, 0.435}}},
                  poseAt({0.98, 0, 0.435}, forwardFlange()),
                  901.5});
  // FANUC LR Mate 200iD: 50 forward, 330 up / 330 / 35 / 335 / 80 mm; J3, J5 about -y, J4, J6
  // about -x.
  arms.push_back({"fanuc_lrmate200id",
                  "opw",
                  {{z, {0, 0, 0}},
                   {y, {0.05, 0, 0.33}},
                   {-y, {0.05, 0, 0.66}},
                   {-x, {0.05, 0, 0.695}},
                   {-y, {0.385, 0, 0.695}},
                   {-x, {0.385, 0, 0.695}}},
                  poseAt({0.465, 0, 0.695}, forwardFlange()),
                  717});
  // Staubli TX2-60: 375 up, 20 mm shoulder offset / 290 / 310 / 70 mm, upright at zero.
  arms.push_back({"staubli_tx2_60",
                  "opw",
                  {{z, {0, 0, 0}},
                   {y, {0, 0, 0.375}},
                   {y, {0, 0.02, 0.665}},
                   {z, {0, 0.02, 0.665}},
                   {y, {0, 0.02, 0.975}},
                   {z, {0, 0.02, 0.975}}},
                  poseAt({0, 0.02, 1.045}, Rotation::Identity()),
                  0});
  // Universal Robots, from UR's DH table: stretched out along -x at zero; axis 1 about +z,
  // axes 2, 3, 4 and 6 about -y, axis 5 about -z; tool z along -y, tool y up.
  const auto ur = [&](const char* name, double d1, double a2, double a3, double d4, double d5,
                      double d6) {
    const double x3 = a2 + a3;
    Rotation R;
    R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    return DataSheetArm{name,
                        "ur",
                        {{z, {0, 0, 0}},
                         {-y, {0, 0, d1}},
                         {-y, {a2, 0, d1}},
                         {-y, {x3, 0, d1}},
                         {-z, {x3, -d4, d1}},
                         {-y, {x3, -d4, d1 - d5}}},
                        poseAt({x3, -(d4 + d6), d1 - d5}, R),
                        0};
  };
  arms.push_back(ur("ur5", 0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823));
  arms.push_back(ur("ur3e", 0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921));
  arms.push_back(ur("ur5e", 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996));
  arms.push_back(ur("ur10e", 0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655));
  return arms;
}

TEST(RobotLibrary, EveryBuiltinLoadsWithItsClosedForm) {
  const std::vector<std::pair<std::string, std::string>> expected = {{"seed6r", "opw"},
                                                                     {"puma560", "opw"},
                                                                     {"ur5", "ur"},
                                                                     {"ur3e", "ur"},
                                                                     {"ur5e", "ur"},
                                                                     {"ur10e", "ur"},
                                                                     {"abb_irb120", "opw"},
                                                                     {"abb_irb2400", "opw"},
                                                                     {"kuka_kr6_r900", "opw"},
                                                                     {"fanuc_lrmate200id", "opw"},
                                                                     {"staubli_tx2_60", "opw"}};
  const std::vector<std::string> names = builtinRobotNames();
  EXPECT_EQ(names.size(), expected.size());
  for (const auto& [name, solver] : expected) {
    ASSERT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    const IkSolver ik(robot(name));
    EXPECT_STREQ(ik.solverClass(), solver.c_str()) << name << ": " << ik.whyNotAnalytic();
  }
}

TEST(RobotLibrary, AgreesWithTheDataSheetGeometry) {
  for (const DataSheetArm& arm : dataSheetArms()) {
    const RobotModel model = robot(arm.name);
    EXPECT_STREQ(IkSolver(model).solverClass(), arm.solver) << arm.name;
    // Zero pose: the flange where the data sheet's dimensions put it.
    const Pose X0 = forwardKinematics(model, JointVector::Zero());
    EXPECT_LT((X0.translation() - arm.flange.translation()).norm(), 1e-12)
        << arm.name << ": " << X0.translation().transpose() * 1e3 << " mm";
    EXPECT_LT(rotationAngleBetween(X0.linear(), arm.flange.linear()), 1e-12) << arm.name;
    // Any pose: the same as the independent model (joint directions and zero included).
    std::mt19937_64 rng(7);
    for (int n = 0; n < 2000; ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const Pose X = forwardKinematics(model, q), Y = poe(arm, q);
      ASSERT_LT((X.translation() - Y.translation()).norm(), 1e-12) << arm.name;
      ASSERT_LT(rotationAngleBetween(X.linear(), Y.linear()), 1e-12) << arm.name;
    }
    if (arm.reach_mm > 0) {
      EXPECT_NEAR(AnalyticIk::create(model)->wristCentreReach() * 1e3, arm.reach_mm, 0.5)
          << arm.name;
    }
  }
}

TEST(RobotLibrary, UrZeroPoseFromThePublishedTable) {
  // At q = 0 a UR arm is stretched out along -x: the flange at (a2 + a3, -(d4 + d6), d1 - d5).
  struct Ur {
    const char* name;
    double d1, a2, a3, d4, d5, d6;
  };
  for (const Ur& ur : {Ur{"ur3e", 0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921},
                       Ur{"ur5e", 0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996},
                       Ur{"ur10e", 0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655}}) {
    const Pose X0 = forwardKinematics(robot(ur.name), JointVector::Zero());
    const Vector3 expected(ur.a2 + ur.a3, -(ur.d4 + ur.d6), ur.d1 - ur.d5);
    EXPECT_LT((X0.translation() - expected).norm(), 1e-12)
        << ur.name << ": " << X0.translation().transpose();
  }
}

TEST(RobotLibrary, InverseKinematicsRoundTrips) {
  for (const std::string& name : builtinRobotNames()) {
    const RobotModel model = robot(name);
    const IkSolver solver(model);
    ASSERT_TRUE(solver.isAnalytic()) << name << ": " << solver.whyNotAnalytic();
    std::mt19937_64 rng(11);
    for (int n = 0; n < test::caseCount(20000); ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const Pose X = forwardKinematics(model, q);
      const IkResult result = solver.solveAll(X, q);
      ASSERT_FALSE(result.empty()) << name << ": " << result.describe();
      double best = INFINITY;
      for (const IkSolution& s : result) {
        ASSERT_TRUE(s.q.allFinite()) << name;
        const Pose Y = forwardKinematics(model, s.q);
        ASSERT_LT((Y.translation() - X.translation()).norm(), 1e-9) << name;
        ASSERT_LT(rotationAngleBetween(Y.linear(), X.linear()), 1e-9) << name;
        ASSERT_EQ(s.within_limits, model.withinLimits(s.q)) << name;
        best = std::min(best, (s.q - q).cwiseAbs().maxCoeff());
      }
      // The representative nearest to the reference q is q itself (random q is within the
      // limits), to 1e-9 rad unless the pose is within 1e-6 of a singularity.
      if (!(best < 1e-9)) {
        const Eigen::JacobiSVD<Jacobian> svd(jacobian(model, q));
        EXPECT_LT(best, 1e-15 / svd.singularValues()[kDof - 1] + 1e-9) << name << " " << n;
      }
    }
  }
}

}  // namespace
}  // namespace pickplace
