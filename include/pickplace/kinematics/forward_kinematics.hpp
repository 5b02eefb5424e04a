#pragma once
// Forward kinematics: the TCP pose, every link frame, the geometric Jacobian. No heap
// allocation per call; the model is read-only.
#include <array>

#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Every frame of the chain in the world, for drawing and for the Jacobian.
struct LinkFrames {
  /// [0] DH frame 0 (the base frame), [1..6] DH frames 1..6 (6 = flange), [7] the TCP. For a
  /// general chain [1..5] are the joint frames 1..5 and [6] the flange (joint frame 6 * X_6F).
  std::array<Pose, kDof + 2> X_W;
  /// Joint i's axis (0-based) in the world: a point on it and its unit direction. In the
  /// modified convention that is frame i+1's z axis, in the standard one frame i's.
  std::array<Vector3, kDof> axis_point;
  std::array<Vector3, kDof> axis_direction;
  /// Joint i moves along its axis instead of turning about it (general chains only).
  std::array<bool, kDof> prismatic{};

  const Pose& tcp() const { return X_W[kDof + 1]; }
  const Pose& flange() const { return X_W[kDof]; }
};

/// The transform of one DH row at joint angle q (theta = q + offset): X_{i-1,i}. DH models only.
Pose dhTransform(const RobotModel& model, int joint, double q);

/// The transform of one chain joint at q: X_{i-1,i} = origin * Motion(q) (any model).
Pose chainJointTransform(const RobotModel& model, int joint, double q);

/// X_WT computed on the general chain whatever the model's form (the DH path's check).
Pose forwardKinematicsGeneral(const RobotModel& model, const JointVector& q);

/// X_WT = X_WB * X_B6(q) * X_FT.
Pose forwardKinematics(const RobotModel& model, const JointVector& q);

/// X_B6: the flange in the base frame, without base and tool frames.
Pose chainPose(const RobotModel& model, const JointVector& q);

void computeLinkFrames(const RobotModel& model, const JointVector& q, LinkFrames& out);
LinkFrames linkFrames(const RobotModel& model, const JointVector& q);
/// Of the link frames only what the Jacobian and the TCP need: the axes, the flange and the TCP
/// (X_W[1 .. kDof - 1] are left as they were; the same numbers as computeLinkFrames').
void computeAxesAndTcp(const RobotModel& model, const JointVector& q, LinkFrames& out);

/// Geometric Jacobian of the TCP in the world frame: [v; w] = J qd.
Jacobian jacobian(const RobotModel& model, const JointVector& q);
Jacobian jacobian(const LinkFrames& frames);

/// det J of the TCP Jacobian. For a spherical wrist (axes 4, 5, 6 through one point c) J taken
/// about c is block triangular, so det J = det[z_i x (c - p_i)]_{i=1..3} * det[z4 z5 z6]
/// (moving the reference point does not change det J): a few cross products instead of a 6x6
/// LU. Any other arm gets the LU. |det J| = sqrt(det(J J^T)), Yoshikawa's measure.
double jacobianDeterminant(const LinkFrames& frames);

/// Yoshikawa's measure sqrt(det(J J^T)); zero at a singularity.
double manipulability(const Jacobian& J);
double manipulability(const RobotModel& model, const JointVector& q);

}  // namespace pickplace
