#pragma once
// Which limit binds where along each move of a plan, for the report: at every sample of a PTP
// or LIN stage, the joint velocity, acceleration (and, for an S-curve, jerk) nearest to the
// move's own limit (a PTP's at its speed fraction, a line's at the robot's) and, on a line, the
// TCP speed against the programmed one. A limit within 0.5 % of its value binds there; the
// samples where the same one binds make a span. The TOPP-timed line (motion/cartesian_move.hpp,
// limitedBy) and the profiles are all read the same way, from the samples the checks see.
#include "pickplace/program/planner.hpp"

namespace pickplace {

/// Sets Stage::limited_by of every PTP and LIN stage. @pre plan.samples with their TCP
/// (computePathKinematics) and plan.stage_of_sample.
void describeStageLimits(const RobotModel& model, Plan& plan);

}  // namespace pickplace
