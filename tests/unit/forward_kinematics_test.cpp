#include "pickplace/kinematics/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using test::robot;

void expectPose(const Pose& X, const Eigen::Matrix<double, 3, 4>& expected_mm, double rot_tol,
                double pos_tol_mm) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(X.matrix()(r, c), expected_mm(r, c), rot_tol) << r << "," << c;
    EXPECT_NEAR(X.translation()[r] * 1e3, expected_mm(r, 3), pos_tol_mm) << "row " << r;
  }
}

TEST(ForwardKinematics, Seed6rHomeMatchesReport) {
  const RobotModel model = robot("seed6r");
  Eigen::Matrix<double, 3, 4> expected;
  expected << 0, 0, 1, 20, 0, -1, 0, 0, 1, 0, 0, 340;
  expectPose(forwardKinematics(model, JointVector::Zero()), expected, 1e-12, 1e-9);
}

TEST(ForwardKinematics, Seed6rReportCheck1) {
  const RobotModel model = robot("seed6r");
  JointVector q;
  q << 0.1, 0.1, 0.0193, 0.1193, 0, 0;
  Eigen::Matrix<double, 3, 4> expected;
  expected << 0.1184, 0.2167, 0.9690, 48.352424, 0.0119, -0.9761, 0.2168, 15.616755, 0.9929,
      -0.0142, -0.1182, 336.022401;
  expectPose(forwardKinematics(model, q), expected, 5e-5, 1e-6);  // printed digits are truncated
}

TEST(ForwardKinematics, Seed6rReportCheck2) {
  const RobotModel model = robot("seed6r");
  JointVector q;
  q << 1, -0.5, 0.5, 0.66, -0.9, 1.5;
  Eigen::Matrix<double, 3, 4> expected;
  expected << 0.9985, 0.0008, -0.0554, -81.660244, 0.0337, 0.7846, 0.6191, -63.693911, 0.0440,
      -0.6201, 0.7833, 392.136806;
  expectPose(forwardKinematics(model, q), expected, 5e-5, 1e-6);  // printed digits are truncated
}

TEST(ForwardKinematics, Puma560ToolboxPoses) {
  const RobotModel model = robot("puma560");
  Pose X = forwardKinematics(model, JointVector::Zero());
  EXPECT_NEAR(X.translation().x(), 0.4521, 1e-12);
  EXPECT_NEAR(X.translation().y(), -0.15005, 1e-12);
  EXPECT_NEAR(X.translation().z(), 1.10363, 1e-12);
  EXPECT_TRUE(X.linear().isApprox(Rotation::Identity(), 1e-12));
  JointVector q;
  q << 0, kPi / 2, -kPi / 2, 0, 0, 0;
  X = forwardKinematics(model, q);
  EXPECT_NEAR(X.translation().x(), 0.0203, 1e-12);
  EXPECT_NEAR(X.translation().y(), -0.15005, 1e-12);
  EXPECT_NEAR(X.translation().z(), 1.53543, 1e-12);
}

}  // namespace
}  // namespace pickplace
