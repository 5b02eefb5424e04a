#pragma once
// A jerk-limited six-joint move from any state to any state, for replanning every control
// cycle: the arm is at (q, qd, qdd) now and should reach (q, qd, qdd) at the target.
//
// Every joint gets its minimum-time JerkProfile (motion/jerk_profile.hpp) under its limits
// scaled by `speed`; all joints then finish together at the smallest common duration that every
// joint can take exactly (with non-zero boundary states some longer durations are blocked for a
// joint, so this can be longer than the slowest joint's minimum). Every joint stays within its
// position limits over the whole move, or the move is refused naming the joint and the peak.
// Only the joints that can be the slowest get their minimum solved (JerkProfile::durationBound
// says which cannot); the others are timed to the common duration directly, and all of them
// are solved only when one cannot take it (the same plan, bit for bit, as solving all).
//
//   StateMoveRequest r;
//   r.from = {q, qd, qdd};          // where the arm is now
//   r.to.q = goal;                  // where it should go (qd, qdd: the state to arrive with)
//   auto move = planStateMove(model, r);
//   JointState s;
//   move->at(t, s);                 // any t; no allocation
#include "pickplace/core/error.hpp"
#include "pickplace/motion/jerk_profile.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct StateMoveRequest {
  JointState from;  ///< q [rad], qd [rad/s], qdd [rad/s^2] (qddd ignored)
  JointState to;    ///< the same at the target
  /// Fraction (0, 1] of the robot's limits: velocity x s, acceleration x s^2, jerk x s^3.
  double speed = 1.0;
};

struct StateMove {
  std::array<JerkProfile, kDof> joints{};
  double duration = 0;     ///< s
  int leading_joint = -1;  ///< 0-based joint whose minimum time (or blocked interval) set it

  /// Joint state at t (before 0 the start state, from the duration on the target state).
  void at(double t, JointState& out) const;
  JointState at(double t) const;
};

/// Plans the move. Errors (ErrorKind::BadInput or Limit, a sentence naming the joint): a value
/// that is not finite, a position outside the joint limits, speed outside (0, 1], a boundary
/// velocity or acceleration over the (scaled) limit or one that must pass the velocity limit,
/// a move that leaves the joint position limits on the way ("joint 1 (j1) would reach
/// 3.1837 rad (182.41 deg), over its upper limit 180.00 deg"), no common duration.
Result<StateMove> planStateMove(const RobotModel& model, const StateMoveRequest& request);

/// The same plan with every joint timed by JerkProfile's sampled scan (minimumTimeByScan,
/// withDurationByScan) instead of its closed form: the reference for the tests.
Result<StateMove> planStateMoveByScan(const RobotModel& model, const StateMoveRequest& request);

}  // namespace pickplace
