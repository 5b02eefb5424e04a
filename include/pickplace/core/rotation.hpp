#pragma once
// Orientation conventions.
//
// Roll-pitch-yaw are fixed-axis X, Y, Z angles, as in URDF:
//   R = Rz(yaw) * Ry(pitch) * Rx(roll)
// rpyFromRotation returns pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi]. At pitch = +-pi/2
// (gimbal lock) only roll -+ yaw is defined; roll is then set to 0.
// Quaternions are Eigen's (w, x, y, z), unit norm, and represent the same rotation matrix.
#include "pickplace/core/types.hpp"

namespace pickplace {

struct Rpy {
  double roll = 0, pitch = 0, yaw = 0;  // rad
};

Rotation rotationFromRpy(const Rpy& rpy);
Rpy rpyFromRotation(const Rotation& R);
Quaternion quaternionFromRotation(const Rotation& R);
Rotation rotationFromQuaternion(const Quaternion& q);

/// Pose from a position [m] and roll-pitch-yaw [rad].
Pose poseFromXyzRpy(const Vector3& xyz, const Rpy& rpy);

/// Elementary transforms used by DH chains.
Pose rotX(double angle);
Pose rotZ(double angle);
Pose transX(double distance);
Pose transZ(double distance);

/// Angle of the rotation that takes A to B [rad], in [0, pi].
double rotationAngleBetween(const Rotation& A, const Rotation& B);

/// True when R is a proper rotation to within tol (R^T R = I, det R = 1).
bool isRotation(const Rotation& R, double tol = 1e-6);

}  // namespace pickplace
