#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "pickplace/core/rotation.hpp"
#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/forward_kinematics.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

// Central differences of FK: linear velocity from the position, angular velocity from the
// rotation difference R(q+h) R(q-h)^T ~ I + 2h [w]x.
Jacobian numericJacobian(const RobotModel& model, const JointVector& q, double h) {
  Jacobian J;
  for (int i = 0; i < kDof; ++i) {
    JointVector plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    const Pose Xp = forwardKinematics(model, plus), Xm = forwardKinematics(model, minus);
    J.block<3, 1>(0, i) = (Xp.translation() - Xm.translation()) / (2 * h);
    const Eigen::AngleAxisd delta(Xp.linear() * Xm.linear().transpose());
    J.block<3, 1>(3, i) = delta.axis() * delta.angle() / (2 * h);
  }
  return J;
}

class JacobianTest : public ::testing::TestWithParam<std::string> {};

TEST_P(JacobianTest, MatchesCentralDifferencesOfFk) {
  RobotModel model = test::robot(GetParam());
  // A base and tool frame that are not the identity, so they are part of what is checked.
  model = *model.withFrames(poseFromXyzRpy(Vector3(0.1, -0.2, 0.3), {0.1, 0.2, 0.3}),
                            poseFromXyzRpy(Vector3(0.01, 0.02, 0.05), {0.3, -0.2, 0.1}));
  std::mt19937_64 rng(2024);
  for (int n = 0; n < 1000; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Jacobian J = jacobian(model, q);
    const Jacobian Jn = numericJacobian(model, q, 1e-6);
    ASSERT_LT((J - Jn).cwiseAbs().maxCoeff(), 1e-7) << "case " << n << " q = " << q.transpose();
  }
}

TEST_P(JacobianTest, ManipulabilityIsSqrtDetJJt) {
  const RobotModel model = test::robot(GetParam());
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const Jacobian J = jacobian(model, q);
    const double expected = std::sqrt(std::max(0.0, (J * J.transpose()).determinant()));
    EXPECT_NEAR(manipulability(model, q), expected, 1e-15);
    // For a square Jacobian it is also |det J|: an independent check of the definition.
    EXPECT_NEAR(manipulability(model, q), std::abs(J.determinant()), 1e-12);
  }
}

TEST_P(JacobianTest, DeterminantAgreesWithTheLuOfTheJacobian) {
  // seed6r and puma560 take the spherical-wrist factorisation, ur5 the LU; with a base and tool
  // frame so that the wrist point is not at a special place.
  const RobotModel model =
      *test::robot(GetParam())
           .withFrames(poseFromXyzRpy(Vector3(0.1, -0.2, 0.3), {0.1, 0.2, 0.3}),
                       poseFromXyzRpy(Vector3(0.01, 0.02, 0.05), {0.3, 0, 0}));
  std::mt19937_64 rng(8);
  for (int n = 0; n < 2000; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const LinkFrames frames = linkFrames(model, q);
    const double expected = jacobian(frames).determinant();
    ASSERT_NEAR(jacobianDeterminant(frames), expected, 1e-14 + 1e-12 * std::abs(expected))
        << "case " << n << " q = " << q.transpose();
  }
  // At the wrist singularity of seed6r it is zero.
  if (GetParam() == "seed6r") {
    JointVector q;
    q << 0.3, 0.2, -0.4, 0.5, -kPi / 2, 0.1;
    EXPECT_NEAR(jacobianDeterminant(linkFrames(model, q)), 0.0, 1e-15);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, JacobianTest, ::testing::Values("seed6r", "puma560", "ur5"));

TEST(Manipulability, ZeroAtTheWristSingularityOfSeed6r) {
  const RobotModel model = test::robot("seed6r");
  JointVector q;
  q << 0.3, 0.2, -0.4, 0.5, -kPi / 2, 0.1;  // q5 = -pi/2 aligns axes 4 and 6
  EXPECT_NEAR(manipulability(model, q), 0.0, 1e-12);
}

TEST(LinkFrames, TcpAndFlangeAgreeWithFk) {
  const RobotModel model = *test::robot("seed6r").withFrames(
      Pose::Identity(), poseFromXyzRpy(Vector3(0, 0, 0.04), {0, 0, 0}));
  std::mt19937_64 rng(3);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = test::randomConfiguration(model, rng);
    const LinkFrames frames = linkFrames(model, q);
    EXPECT_TRUE(frames.tcp().isApprox(forwardKinematics(model, q), 1e-12));
    EXPECT_TRUE(frames.flange().isApprox(chainPose(model, q), 1e-12));
    // The TCP sits 40 mm along the flange z axis.
    const Vector3 offset = frames.tcp().translation() - frames.flange().translation();
    EXPECT_NEAR(offset.dot(frames.flange().linear().col(2)), 0.04, 1e-12);
  }
}

/// computeAxesAndTcp gives the same axes, flange and TCP as computeLinkFrames, to the bit: for
/// both DH conventions (seed6r modified, ur5e standard) and a general chain, with a tool and
/// without one (where the TCP is the flange itself).
TEST(LinkFrames, AxesAndTcpAreThoseOfAllTheFrames) {
  const Pose tool = poseFromXyzRpy(Vector3(0.01, -0.02, 0.04), {0.1, 0.2, 0.3});
  std::vector<RobotModel> models;
  for (const char* name : {"seed6r", "ur5e"}) {
    const RobotModel bare = test::robot(name);
    models.push_back(bare);
    models.push_back(*bare.withFrames(Pose::Identity(), tool));
    RobotSpec chain = bare.spec();  // its chain is filled for DH models too
    chain.form = ChainForm::General;
    models.push_back(*RobotModel::create(chain));
  }
  std::mt19937_64 rng(11);
  for (const RobotModel& model : models) {
    for (int n = 0; n < 200; ++n) {
      const JointVector q = test::randomConfiguration(model, rng);
      const LinkFrames all = linkFrames(model, q);
      LinkFrames some;
      computeAxesAndTcp(model, q, some);
      ASSERT_EQ(some.tcp().matrix(), all.tcp().matrix()) << model.name();
      ASSERT_EQ(some.flange().matrix(), all.flange().matrix()) << model.name();
      for (size_t i = 0; i < static_cast<size_t>(kDof); ++i) {
        ASSERT_EQ(some.axis_point[i], all.axis_point[i]) << model.name() << " axis " << i;
        ASSERT_EQ(some.axis_direction[i], all.axis_direction[i]) << model.name() << " axis " << i;
        ASSERT_EQ(some.prismatic[i], all.prismatic[i]);
      }
      ASSERT_EQ(jacobianDeterminant(some), jacobianDeterminant(all)) << model.name();
      if (model.toolIsFlange()) {
        ASSERT_EQ(all.tcp().matrix(), all.flange().matrix());
      }
    }
  }
  EXPECT_TRUE(models[0].toolIsFlange());
  EXPECT_FALSE(models[1].toolIsFlange());
}

}  // namespace
}  // namespace pickplace
