#pragma once
// Which limit binds where along each move of a plan, for the report: at every sample of a PTP
// or LIN stage, the joint velocity, acceleration (and, for an S-curve, jerk) nearest to the
// move's own limit (a PTP's at its speed fraction, a line's at the robot's) and, on a line, the
// TCP speed against the programmed one. A limit within 0.5 % of its value binds there; the
// samples where the same one binds make a span. The TOPP-timed line (motion/cartesian_move.hpp,
// limitedBy) and the profiles are all read the same way, from the samples the checks see.
#include <memory>

#include "pickplace/program/plan_samples.hpp"
#include "pickplace/program/planner.hpp"
#include "program/plan_checks.hpp"

namespace pickplace {

/// Sets Stage::limited_by of every PTP and LIN stage of `stages`, one block of samples after
/// another (in time order, from the first) as the planner's other passes go.
class StageLimitPass {
 public:
  explicit StageLimitPass(std::vector<Stage>& stages);
  ~StageLimitPass();
  void run(const PlanSamples& samples, SampleRange range);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pickplace
