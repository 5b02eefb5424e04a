#pragma once
// Numeric inverse kinematics for any six-joint DH chain: Levenberg-Marquardt (damped least
// squares with adaptive damping) on the TCP pose error in the world, joint limits kept by
// projection, random restarts from a seeded generator. No heap allocation.
#include <cstdint>

#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct NumericIkOptions {
  int max_iterations = 100;              ///< per start
  int max_restarts = 50;                 ///< random starts after the seed
  double position_tolerance = 1e-10;     ///< m
  double orientation_tolerance = 1e-10;  ///< rad
  bool position_only = false;            ///< solve for the TCP position only
  std::uint64_t seed = 1;                ///< of the restart generator (reproducible)
  /// Iterate free of the joint limits and accept the answer only when its 2 pi representatives
  /// lie within them (solveNumericIk does this on every other restart).
  bool free_of_limits = false;
};

struct NumericIkResult {
  JointVector q = JointVector::Zero();  ///< the solution, or the best attempt
  bool success = false;
  int iterations = 0;            ///< over all starts
  int restarts = 0;              ///< random starts used (0: the seed converged)
  double position_error = 0;     ///< m, |p_target - p(q)|
  double orientation_error = 0;  ///< rad, angle of R_target R(q)^T (0 with position_only)
};

/// Joint values brought within the limits: wrapped by 2 pi where that helps, then clamped.
JointVector projectToLimits(const RobotModel& model, const JointVector& q);

/// One Levenberg-Marquardt run from `start`, no restarts.
NumericIkResult solveNumericIkOnce(const RobotModel& model, const Pose& X_WT,
                                   const JointVector& start, const NumericIkOptions& options);

/// From `seed` first, then random starts within the limits until converged or
/// options.max_restarts is spent. The best attempt (smallest error) when none converges.
NumericIkResult solveNumericIk(const RobotModel& model, const Pose& X_WT, const JointVector& seed,
                               const NumericIkOptions& options = {});

/// A necessary condition any chain must meet: the TCP no farther from the base-frame origin
/// than the sum of the link lengths. Returns how far beyond that bound the pose is [m]
/// (<= 0: maybe reachable).
double reachExcess(const RobotModel& model, const Pose& X_WT);

}  // namespace pickplace
