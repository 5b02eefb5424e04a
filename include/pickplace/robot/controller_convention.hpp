#pragma once
// How a robot's own controller numbers its joints and places its frames, against the model
// (docs/export.md). Exported programs (formats/export.hpp) are written in the controller's
// convention where the robot file records one (`controllers:`, docs/robot-file.md), and in the
// model's own convention, saying so, where it does not.
#include <array>
#include <map>
#include <string>
#include <vector>

#include "pickplace/core/types.hpp"

namespace pickplace {

/// One controller's view of the robot:
///   controller angle i = sign_i * q_i + zero_i   (rad; q the model's joint i)
/// and poses in the controller's base frame C with its flange frame E:
///   X_CE(q) = X_BC^-1 * X_BF(q) * X_FE   (B the model's base, F the last DH frame).
struct ControllerConvention {
  JointVector zero = JointVector::Zero();        ///< rad: the controller's angle at model q = 0
  std::array<int, kDof> sign{1, 1, 1, 1, 1, 1};  ///< +1 or -1
  Pose X_BC = Pose::Identity();  ///< the controller's base frame in the model's base frame
  Pose X_FE = Pose::Identity();  ///< the controller's flange (all-zero TCP) in the model's flange
  std::vector<std::string> joint_names;  ///< the controller's names; empty: the model's
  std::string source;                    ///< where the convention comes from, for headers

  JointVector toController(const JointVector& q) const;
  /// Velocities and accelerations: the signs only.
  JointVector rateToController(const JointVector& qd) const;
};

/// Keyed by the export format it applies to: "urscript", "rapid", "krl", "jointtrajectory".
using ControllerConventions = std::map<std::string, ControllerConvention>;

}  // namespace pickplace
