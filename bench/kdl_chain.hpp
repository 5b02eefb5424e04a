#pragma once
// The same robot as an orocos-kdl chain, for side-by-side benchmarks.
//
// A KDL segment turns its joint before its tip frame, and KDL stores the tip relative to the
// joint at q = 0 *with* its offset, so a joint offset cancels out at q = 0. So offsets are put
// into the tip frames as RotZ(offset), and a modified (Craig) row RotX(alpha_{i-1})
// TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i) is split: its fixed RotX TransX part goes to the tip
// of the previous segment (or a leading fixed segment).
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace::bench {

KDL::Frame toKdl(const Pose& X);
Pose fromKdl(const KDL::Frame& F);
KDL::JntArray toKdl(const JointVector& q);

/// The chain base -> TCP (base frame, DH rows, tool frame). Aborts when its pose at a few
/// configurations differs from forwardKinematics by more than 1e-12 m: timing a wrong chain
/// is worse than no benchmark.
KDL::Chain kdlChain(const RobotModel& model);

}  // namespace pickplace::bench
