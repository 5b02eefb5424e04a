#include "pickplace/core/rotation.hpp"

#include <gtest/gtest.h>

#include <random>

#include "pickplace/core/units.hpp"

namespace pickplace {
namespace {

TEST(Rotation, RpyIsFixedAxesXyzAsUrdf) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): a pure yaw of 90 deg maps x to y.
  const Rotation R = rotationFromRpy({0, 0, kPi / 2});
  EXPECT_TRUE((R * Vector3::UnitX()).isApprox(Vector3::UnitY(), 1e-15));
  const Rotation Rr = rotationFromRpy({kPi / 2, 0, 0});
  EXPECT_TRUE((Rr * Vector3::UnitY()).isApprox(Vector3::UnitZ(), 1e-15));
  const Rpy rpy{0.3, -0.4, 1.2};
  const Rotation expected = Eigen::AngleAxisd(1.2, Vector3::UnitZ()).toRotationMatrix() *
                            Eigen::AngleAxisd(-0.4, Vector3::UnitY()).toRotationMatrix() *
                            Eigen::AngleAxisd(0.3, Vector3::UnitX()).toRotationMatrix();
  EXPECT_TRUE(rotationFromRpy(rpy).isApprox(expected, 1e-15));
}

TEST(Rotation, RoundTripsOverRandomRotations) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-kPi / 2, kPi / 2);
  for (int n = 0; n < 10000; ++n) {
    const Rpy rpy{angle(rng), pitch(rng), angle(rng)};
    const Rotation R = rotationFromRpy(rpy);
    EXPECT_TRUE(rotationFromRpy(rpyFromRotation(R)).isApprox(R, 1e-9)) << n;
    const Quaternion q = quaternionFromRotation(R);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_TRUE(rotationFromQuaternion(q).isApprox(R, 1e-12)) << n;
    EXPECT_TRUE(isRotation(R));
  }
}

TEST(Rotation, GimbalLockGivesTheSameMatrix) {
  for (double pitch : {kPi / 2, -kPi / 2}) {
    const Rotation R = rotationFromRpy({0.7, pitch, -0.2});
    const Rpy back = rpyFromRotation(R);
    EXPECT_EQ(back.roll, 0.0);
    EXPECT_TRUE(rotationFromRpy(back).isApprox(R, 1e-9));
  }
}

TEST(Rotation, RefusesNonRotations) {
  Rotation R = Rotation::Identity();
  R(0, 0) = 2;
  EXPECT_FALSE(isRotation(R));
  EXPECT_FALSE(isRotation(-Rotation::Identity()));  // det = -1
  R = Rotation::Identity();
  R(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isRotation(R));
}

TEST(Rotation, AngleBetween) {
  const Rotation A = rotationFromRpy({0.1, 0.2, 0.3});
  const Rotation B = A * Eigen::AngleAxisd(0.25, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotationAngleBetween(A, B), 0.25, 1e-12);
}

}  // namespace
}  // namespace pickplace
