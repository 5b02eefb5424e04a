#include "pickplace/core/rotation.hpp"

#include <cmath>

namespace pickplace {

Rotation rotationFromRpy(const Rpy& rpy) {
  return (Eigen::AngleAxisd(rpy.yaw, Vector3::UnitZ()) *
          Eigen::AngleAxisd(rpy.pitch, Vector3::UnitY()) *
          Eigen::AngleAxisd(rpy.roll, Vector3::UnitX()))
      .toRotationMatrix();
}

Rpy rpyFromRotation(const Rotation& R) {
  Rpy rpy;
  // atan2 instead of asin(-R20): asin loses half the digits near pitch = +-pi/2.
  const double cp = std::hypot(R(0, 0), R(1, 0));
  rpy.pitch = std::atan2(-R(2, 0), cp);
  if (cp < 1e-12) {
    // Gimbal lock: only roll - yaw (pitch = +pi/2) or roll + yaw (pitch = -pi/2) is defined.
    rpy.roll = 0.0;
    rpy.yaw = std::atan2(-R(0, 1), R(1, 1));
  } else {
    rpy.roll = std::atan2(R(2, 1), R(2, 2));
    rpy.yaw = std::atan2(R(1, 0), R(0, 0));
  }
  return rpy;
}

Quaternion quaternionFromRotation(const Rotation& R) {
  return Quaternion(R).normalized();
}

Rotation rotationFromQuaternion(const Quaternion& q) {
  return q.normalized().toRotationMatrix();
}

Pose poseFromXyzRpy(const Vector3& xyz, const Rpy& rpy) {
  Pose X = Pose::Identity();
  X.linear() = rotationFromRpy(rpy);
  X.translation() = xyz;
  return X;
}

Pose rotX(double angle) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, Vector3::UnitX()).toRotationMatrix();
  return X;
}

Pose rotZ(double angle) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(angle, Vector3::UnitZ()).toRotationMatrix();
  return X;
}

Pose transX(double distance) {
  Pose X = Pose::Identity();
  X.translation().x() = distance;
  return X;
}

Pose transZ(double distance) {
  Pose X = Pose::Identity();
  X.translation().z() = distance;
  return X;
}

double rotationAngleBetween(const Rotation& A, const Rotation& B) {
  // The quaternion form stays accurate near 0 and pi, where acos of the trace does not.
  const Quaternion qa(A), qb(B);
  return qa.angularDistance(qb);
}

bool isRotation(const Rotation& R, double tol) {
  if (!R.allFinite()) return false;
  return (R.transpose() * R - Rotation::Identity()).cwiseAbs().maxCoeff() < tol &&
         std::abs(R.determinant() - 1.0) < tol;
}

}  // namespace pickplace
