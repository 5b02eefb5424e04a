#pragma once
// Synchronised joint-space moves (PTP): all six joints start and end together.
//
// Without a duration the move takes the minimum time under the robot's limits (scaled by the
// speed fraction). Rest to rest, every joint keeps to the straight line in joint space (phase
// synchronisation, as KUKA and Pilz PTP and Ruckig's Synchronization::Phase): all joints follow
// one normalised profile s(t) from 0 to 1, q_i = q0_i + (q1_i - q0_i) s(t), the fastest s within
// every joint's limits (cubic and quintic polynomials have that property by themselves). With
// `synchronization = Time` each lspb or scurve joint instead keeps its own minimum-time shape,
// stretched in time to the slowest joint's duration: never longer, but off the line.
// With boundary states (velocities, accelerations) the joints cannot share one shape: the
// scurve then moves every joint on its own jerk-limited profile (motion/state_move.hpp), all
// finishing together; cubic and quintic take the polynomial of the boundary conditions over
// the smallest duration that keeps every joint within its limits. Every profile with boundary
// states is checked against the joint position limits (a start velocity towards a limit can
// carry the joint past it): refused, naming the joint and the peak.
//
// With a duration the move takes exactly that long, like the report's functions and the
// toolbox's jtraj; joints that then exceed a limit come back as warnings naming them (the
// caller decides: the CLI prints them, the planner refuses).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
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

/// How the joints of a rest-to-rest lspb or scurve PTP move share its duration.
enum class PtpSynchronization : std::uint8_t {
  Phase,  ///< one normalised shape for all joints: the path is the line in joint space
  Time,   ///< every joint its own shape, stretched to the common duration (shortest)
};

/// "phase", "time".
std::string_view ptpSynchronizationName(PtpSynchronization s);
Result<PtpSynchronization> parsePtpSynchronization(std::string_view text);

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
  JointVector from_velocity = JointVector::Zero();      ///< rad/s: cubic, quintic, scurve
  JointVector to_velocity = JointVector::Zero();        ///< rad/s: cubic, quintic, scurve
  JointVector from_acceleration = JointVector::Zero();  ///< rad/s^2: quintic, scurve
  JointVector to_acceleration = JointVector::Zero();    ///< rad/s^2: quintic, scurve
  PtpSynchronization synchronization = PtpSynchronization::Phase;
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
/// lspb, boundary accelerations with lspb or cubic, a boundary state above the (scaled) limit
/// when the time is minimised, an scurve duration the boundary states do not allow, a move
/// with boundary states that leaves the joint position limits (ErrorKind::Limit).
Result<JointMove> planJointMove(const RobotModel& model, const JointMoveRequest& request);

/// Peak |qd|, |qdd|, |qddd| of a move against the robot's limits (tolerance relative, default
/// 1e-9): the warnings planJointMove returns, usable on any move.
/// Refuses (ErrorKind::Limit, naming the joint, the peak and the limit) a move whose joints
/// leave their position limits anywhere over the move (exact extremes of every profile).
Result<void> checkJointPositionRange(const RobotModel& model, const JointMove& move);

std::vector<LimitWarning> checkJointLimits(const RobotModel& model, const JointMove& move,
                                           double relative_tolerance = 1e-9);

}  // namespace pickplace
