#pragma once
// Fixed-size types shared by every module. SI units: metres, radians, seconds.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace pickplace {

/// pickplace plans for 6-DOF arms; fixed sizes keep every hot path free of heap allocation.
inline constexpr int kDof = 6;

using JointVector = Eigen::Matrix<double, kDof, 1>;  ///< q [rad], qd [rad/s], qdd [rad/s^2]
using Jacobian = Eigen::Matrix<double, 6, kDof>;     ///< rows vx, vy, vz, wx, wy, wz
using Vector3 = Eigen::Vector3d;
using Rotation = Eigen::Matrix3d;
using Quaternion = Eigen::Quaterniond;
/// A rigid transform. Monogram names: X_WT is frame T (tool) in frame W (world).
using Pose = Eigen::Isometry3d;

}  // namespace pickplace
