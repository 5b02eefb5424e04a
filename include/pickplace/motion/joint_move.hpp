#pragma once
// Synchronised joint-space moves (PTP): all six joints start and end together.
//
// Without a duration the move takes the minimum time under the robot's limits: every joint
// gets its own minimum-time profile under its own limits (scaled by the speed fraction), the
// slowest joint sets the duration, and every other joint's profile is stretched in time to
// that duration with the same shape (lspb, scurve: uniform time scaling of its own profile;
// cubic, quintic: the polynomial of the same boundary conditions over the longer duration).
// Unlike MoveIt Pilz, no joint is held to another joint's (stricter) limits.
//
// With a duration the move takes exactly that long, like the report's functions and the
// toolbox's jtraj; joints that then exceed a limit come back as warnings naming them (the
// caller decides: the CLI prints them, the planner refuses).
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/motion/profiles.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Joint positions and their derivatives at one instant.
struct JointState {
  JointVector q = JointVector::Zero();     ///< rad
  JointVector qd = JointVector::Zero();    ///< rad/s
  JointVector qdd = JointVector::Zero();   ///< rad/s^2
  JointVector qddd = JointVector::Zero();  ///< rad/s^3
};

/// A joint limit a move exceeds (only possible with a fixed duration).
struct LimitWarning {
  int joint = 0;         ///< 0-based
  std::string quantity;  ///< "velocity" | "acceleration" | "jerk"
  double peak = 0;       ///< reached magnitude [rad/s, rad/s^2, rad/s^3]
  double limit = 0;      ///< the robot's limit (not scaled by the speed fraction)
  std::string message;   ///< "joint 2 (j2): velocity 3.100 rad/s exceeds its limit 2.094 rad/s"
};

struct JointMoveRequest {
  JointVector from = JointVector::Zero();  ///< rad; must lie within the joint limits
  JointVector to = JointVector::Zero();    ///< rad; must lie within the joint limits
  ProfileType profile = ProfileType::Quintic;
  /// Fraction (0, 1] of the robot's limits, applied as a speed override: velocity limits times
  /// s, accelerations times s^2, jerks times s^3, so a minimum-time move at speed s takes
  /// exactly 1/s as long as at full speed.
  double speed = 1.0;
  std::optional<double> duration;  ///< s, > 0: honoured as given (warnings when over a limit)
  /// LSPB only: blend time [s]. With a duration it defaults to 0.2 of it (the report's rule);
  /// without one, the move is the shortest in which that blend keeps every joint in its limits.
  std::optional<double> blend;
  JointVector from_velocity = JointVector::Zero();  ///< rad/s, cubic and quintic only
  JointVector to_velocity = JointVector::Zero();    ///< rad/s, cubic and quintic only
};

struct JointMove {
  std::array<Profile, kDof> joints{};  ///< one 1-D profile per joint, all of `duration`
  double duration = 0;                 ///< s
  ProfileType profile = ProfileType::Quintic;
  int leading_joint = -1;  ///< 0-based joint that set the minimum time; -1 with a fixed duration
  std::vector<LimitWarning> warnings;  ///< empty unless a fixed duration breaks a limit

  JointState at(double t) const;
  JointVector start() const;
  JointVector end() const;
  JointVector startVelocity() const;
  JointVector endVelocity() const;
};

/// Plans a PTP move. Errors (a sentence naming the joint or the field): non-finite values,
/// a position outside the joint limits, speed outside (0, 1], duration <= 0, a blend with a
/// profile other than lspb, a blend that cannot work for the duration, boundary velocities with
/// lspb/scurve, a boundary velocity above the (scaled) limit when the time is minimised.
Result<JointMove> planJointMove(const RobotModel& model, const JointMoveRequest& request);

/// Peak |qd|, |qdd|, |qddd| of a move against the robot's limits (tolerance relative, default
/// 1e-9): the warnings planJointMove returns, usable on any move.
std::vector<LimitWarning> checkJointLimits(const RobotModel& model, const JointMove& move,
                                           double relative_tolerance = 1e-9);

}  // namespace pickplace
