#pragma once
// Straight-line Cartesian moves (LIN) of the TCP.
//
// The TCP position moves on the segment from `from` to `to`, the orientation by quaternion
// SLERP (shortest arc) on the same path parameter sigma in [0, 1]. A 1-D profile (lspb or
// scurve) drives sigma under the TCP speed, acceleration (and jerk) limits and the rotation
// speed/acceleration limits. The joints come from the analytic IK at every sample of the
// planning period (1 ms by default), on the shoulder and elbow of the start configuration from
// start to end, each sample the wrist solution and 2 pi representative nearest to the previous
// one (so a line through the wrist singularity that the joints follow continuously goes on,
// its wrist label flipped there, and a warning says where); between samples the
// joint path is a quintic Hermite interpolant in sigma, and its TCP is checked to stay on the
// line (planning refines the grid where it would not).
//
// Where the line needs more joint velocity or acceleration than the robot allows (near a
// singularity, or a TCP faster than the joints can follow), the path slows down there: the line
// is sampled on a grid by its length (0.1 mm) and the bends of its joint path, and sigma is
// re-timed time-optimally along it (motion/path_parameterization.hpp, TOPP-RA: under every
// joint's velocity and acceleration limit and the TCP limits, never faster than the nominal
// profile) and a warning says where; limitedBy() says which limit binds where. Where the line
// leaves the workspace, hits a joint limit, needs a joint to jump (neither wrist solution continues
// the joints) or unbounded joint speed (it passes too close to a singularity for the limits),
// planning fails and says where along the line (mm) and why.
#include <optional>
#include <string>
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/kinematics/ik.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/motion/path_parameterization.hpp"
#include "pickplace/motion/profiles.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// Limits of the TCP along the line. All > 0.
/// A line is solved by IK at most this many times at its nominal sample period (1000 s of
/// line at 1 ms): a slower line is refused with a limit error instead of filling the memory.
inline constexpr double kMaxLinKnots = 1e6;

struct CartesianLimits {
  double speed = 0.25;                 ///< m/s
  double acceleration = 1.0;           ///< m/s^2
  double jerk = 10.0;                  ///< m/s^3 (scurve only)
  double rotation_speed = 1.5;         ///< rad/s
  double rotation_acceleration = 6.0;  ///< rad/s^2
  double rotation_jerk = 60.0;         ///< rad/s^3 (scurve only)
};

struct CartesianMoveRequest {
  Pose from = Pose::Identity();  ///< X_WT at the start
  Pose to = Pose::Identity();    ///< X_WT at the end
  /// The joint configuration at `from` (it must reproduce `from` to 1e-6 m / 1e-6 rad); its
  /// IK shoulder and elbow are kept along the whole line (its wrist too, except through the
  /// wrist singularity).
  JointVector start = JointVector::Zero();
  ProfileType profile = ProfileType::Lspb;  ///< lspb or scurve
  CartesianLimits limits;
  /// Fraction (0, 1] of the robot's joint velocity/acceleration limits the line may use.
  double joint_limit_fraction = 1.0;
  double sample_period = 1e-3;  ///< s: IK resolution of the planner (> 0, <= 0.1)
};

/// Where and why a line cannot be planned (also in the error message).
struct CartesianFailure {
  double distance = 0;  ///< m along the line from `from`
  double fraction = 0;  ///< sigma in [0, 1]
  std::string reason;   ///< "out of reach by 12.3 mm", "passes through the wrist singularity", ...
};

namespace detail {
/// The line of a LIN move: the TCP position from p_from to p_to, the orientation by SLERP from
/// quat_from to quat_to (shortest arc), both on the path parameter sigma in [0, 1].
struct LinLine {
  Pose from = Pose::Identity(), to = Pose::Identity();
  Vector3 p_from = Vector3::Zero(), p_to = Vector3::Zero();
  Quaternion quat_from = Quaternion::Identity(), quat_to = Quaternion::Identity();
  double length = 0;  ///< m
  double angle = 0;   ///< rad

  static LinLine between(const Pose& from, const Pose& to);
  /// The TCP pose at sigma.
  Pose at(double sigma) const;
};

/// A knot of the joint path in sigma (src/motion/lin_*.cpp plan them).
struct LinKnot {
  double sigma = 0;        ///< path parameter
  JointVector q, dq, ddq;  ///< q(sigma), dq/dsigma, d2q/dsigma2
  double t_nominal = 0;    ///< time of sigma under the nominal profile
};
}  // namespace detail

class CartesianMove {
 public:
  double duration() const { return duration_ * stretch_; }
  /// Joint state at t (held outside [0, duration]).
  JointState at(double t) const;
  /// The commanded TCP pose on the line at t.
  Pose poseAt(double t) const;
  /// The path parameter sigma in [0, 1] and its time derivatives at t.
  ProfileState pathAt(double t) const;
  /// The TCP pose at path parameter sigma in [0, 1].
  Pose poseAtFraction(double sigma) const;

  const Pose& from() const { return line_.from; }
  const Pose& to() const { return line_.to; }
  double length() const { return line_.length; }        ///< m
  double rotationAngle() const { return line_.angle; }  ///< rad
  /// The IK branch of the start configuration.
  const Branch& branch() const { return branch_; }
  /// The branch at the end: the start's, with the wrist label flipped once for every passage
  /// through the wrist singularity (a warning says where).
  const Branch& endBranch() const { return end_branch_; }
  JointVector start() const;
  JointVector end() const;
  /// True when the profile was slowed down for joint limits somewhere along the line.
  bool timeScaled() const { return time_scaled_ || stretch_ > 1; }
  /// >= 1: how much the whole line was slowed down uniformly after the final check of every
  /// joint's velocity and acceleration between the knots (1 when nothing was over).
  double stretch() const { return stretch_; }
  /// Which limit binds where along a re-timed line (s_from, s_to: sigma in [0, 1]; the label
  /// "joint 3 velocity", "joint 2 acceleration", "path velocity", "speed cap" where it follows
  /// the nominal profile, "none"); empty when the line keeps its nominal timing.
  const std::vector<PathBindingSpan>& limitedBy() const { return bindings_; }
  /// Number of IK solutions computed while planning.
  int ikSolves() const { return ik_solves_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  friend Result<CartesianMove> planCartesianMove(const RobotModel&, const IkSolver&,
                                                 const CartesianMoveRequest&, CartesianFailure*);
  /// The last pass of planning (src/motion/lin_between_knots.cpp): the final law at and between
  /// the knots against the joint limits [rad/s, rad/s^2]; sets stretch_ (and a warning) where
  /// anything is over.
  void checkBetweenKnots(const JointVector& v_lim, const JointVector& a_lim, double sample_period);
  /// The law before the uniform stretch: t in [0, duration_].
  JointState atUnstretched(double t) const;
  ProfileState pathAtUnstretched(double t) const;

  using Knot = detail::LinKnot;
  /// Time law: sigma(t). Either the nominal profile (time_knots_ empty) or piecewise constant
  /// path acceleration over the knots (after re-timing).
  Profile nominal_;
  std::vector<double> time_knots_;  ///< t at each knot (re-timed only)
  std::vector<double> rate_knots_;  ///< dsigma/dt at each knot (re-timed only)
  /// Per interval (re-timed only): 1 where the re-timed law is the nominal one (not slowed).
  std::vector<unsigned char> follows_nominal_;
  std::vector<Knot> knots_;
  detail::LinLine line_;
  double duration_ = 0;  ///< before the stretch
  double stretch_ = 1;
  Branch branch_, end_branch_;
  bool time_scaled_ = false;
  std::vector<PathBindingSpan> bindings_;
  int ik_solves_ = 0;
  std::vector<std::string> warnings_;
};

/// Plans a LIN move. The error message says where ("at 42.0 mm of 100.0 mm along the line")
/// and why; `failure`, when given, receives the same in fields.
Result<CartesianMove> planCartesianMove(const RobotModel& model, const IkSolver& ik,
                                        const CartesianMoveRequest& request,
                                        CartesianFailure* failure = nullptr);

/// The pose moved back along its own tool z axis by `distance` [m]: X_WT * Trans(0, 0, -d).
/// With the tool z pointing down onto a part, that is the point above it (the report's
/// "grasp-up"/"goal-up" points, section 5.2).
Pose approachPose(const Pose& X_WT, double distance);
/// The same point, named for leaving: the retreat from X_WT back along tool z.
inline Pose departPose(const Pose& X_WT, double distance) {
  return approachPose(X_WT, distance);
}

}  // namespace pickplace
