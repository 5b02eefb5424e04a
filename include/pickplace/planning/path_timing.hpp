#pragma once
// Timing of a joint path through waypoints without stopping at them: one polynomial per segment
// and joint (quintic, or cubic for the cubic profile) from waypoint to waypoint, passing every
// inner waypoint with a velocity (the smaller of the neighbouring slopes per joint, zero where
// the joint turns back, so no joint overshoots) and zero acceleration (quintic: the
// acceleration is continuous). The segment durations are balanced so every segment is about
// equally close to its limits, then all are scaled by one factor so that velocity,
// acceleration (and jerk, quintic) stay within the robot's limits times the speed fraction
// (speed s: v s, a s^2, j s^3), exactly: uniform time scaling keeps the shape.
//
// Between the waypoints such a curve leaves the straight joint line; `stop_at` marks waypoints
// passed at rest instead: the segments on both sides of a stop follow the straight line
// exactly (rest to rest, one shape for every joint). The router stops at the ends of a segment
// whose curve it finds in contact, so the answer is always free when the straight lines are.
#include <vector>

#include "pickplace/core/error.hpp"
#include "pickplace/motion/joint_move.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

struct PathTimingRequest {
  std::vector<JointVector> waypoints;          ///< rad, at least two; the ends at rest
  ProfileType profile = ProfileType::Quintic;  ///< cubic stays cubic, anything else is quintic
  double speed = 1.0;                          ///< fraction (0, 1] of the joint limits
  std::vector<bool> stop_at;  ///< per waypoint: pass at rest (empty: only the ends)
};

/// One JointMove per segment, back to back, continuous in position and velocity.
Result<std::vector<JointMove>> timeJointPath(const RobotModel& robot,
                                             const PathTimingRequest& request);

}  // namespace pickplace
