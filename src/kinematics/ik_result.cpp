// What IkSolver answers, for people and programs: branch labels, the nearest solution, the
// sentence and the error kind of a failure.
#include "pickplace/kinematics/ik.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pickplace/core/units.hpp"
#include "pickplace/kinematics/analytic_ik.hpp"

namespace pickplace {

std::string branchLabel(const Branch& branch) {
  std::string s = branch.shoulder == Shoulder::Front ? "front" : "back";
  s += branch.elbow == Elbow::Up ? "/up" : "/down";
  s += branch.wrist == Wrist::NoFlip ? "/noflip" : "/flip";
  return s;
}

Result<Branch> parseBranch(const std::string& label) {
  for (int i = 0; i < kIkBranches; ++i) {
    const Branch b = branchFromIndex(i);
    if (branchLabel(b) == label) return b;
  }
  return fail(fmt::format(
      "unknown branch '{}': expected shoulder/elbow/wrist as front|back/up|down/noflip|flip, "
      "e.g. front/up/noflip",
      label));
}

double jointDistance(const JointVector& a, const JointVector& b, const JointVector& weights) {
  return (weights.array() * (a - b).array().square()).sum();
}

const IkSolution* nearestSolution(const IkResult& result, const JointVector& reference,
                                  const JointVector& weights) {
  const IkSolution* best = nullptr;
  double best_d = INFINITY;
  for (const IkSolution& s : result) {
    if (!s.within_limits) continue;
    const double d = jointDistance(s.q, reference, weights);
    if (d < best_d) {
      best_d = d;
      best = &s;
    }
  }
  return best;
}

std::string IkResult::describe() const {
  const IkDiagnostics& d = diagnostics;
  const int count = static_cast<int>(solutions.size());
  switch (d.failure) {
    case IkFailure::None: {
      int inside = 0;
      for (const IkSolution& s : *this) inside += s.within_limits ? 1 : 0;
      if (d.analytic) {
        return fmt::format("{} solution{}, {} within the joint limits", count,
                           count == 1 ? "" : "s", inside);
      }
      return fmt::format(
          "{} solution{} found by the numeric solver ({} iterations, {} restarts; position error "
          "{:.3g} mm, orientation error {:.3g} deg)",
          count, count == 1 ? "" : "s", d.iterations, d.restarts, d.position_error * 1e3,
          d.orientation_error * kRadToDeg);
    }
    case IkFailure::InvalidPose:
      if (d.invalid_reason == InvalidPoseReason::NotFinite)
        return "invalid pose: it contains a value that is not finite (NaN or inf)";
      if (d.invalid_reason == InvalidPoseReason::TooFar)
        return fmt::format("invalid pose: the position is more than {:g} m from the origin",
                           kMaxPoseDistance);
      if (d.invalid_reason == InvalidPoseReason::Unverified)
        return fmt::format(
            "invalid pose: no solution reproduces it by forward kinematics to {:g} m and {:g} rad "
            "(is a length of the pose or of the robot's tool absurd?)",
            kIkVerifyPositionTolerance, kIkVerifyOrientationTolerance);
      return fmt::format(
          "invalid pose: the rotation is not orthonormal (max |R^T R - I|, |det R - 1| = {:.3g}; "
          "tolerance 1e-6)",
          d.rotation_error);
    case IkFailure::OutOfReach: {
      const char* where = "";
      switch (d.reach_bound) {
        case ReachBound::TooFar:
          where = d.analytic ? ": the wrist centre is beyond the stretched arm"
                             : ": the TCP is farther from the base than all links together reach";
          break;
        case ReachBound::TooNear:
          where = ": the wrist centre is too near the shoulder (inside the folded arm)";
          break;
        case ReachBound::ShoulderOffset:
          where = ": the wrist centre is nearer to axis 1 than the shoulder offset allows";
          break;
        case ReachBound::None:
          break;
      }
      return fmt::format("out of reach by {:.3f} mm{}", d.out_of_reach_by * 1e3, where);
    }
    case IkFailure::OrientationUnreachable:
      return "the position is reachable but the orientation is not: the wrist cannot turn the "
             "tool that way";
    case IkFailure::OutsideLimits:
      return fmt::format(
          "{} solution{}, none within the joint limits (the nearest leaves joint {} by {:.3f} "
          "deg)",
          count, count == 1 ? "" : "s", d.limit_joint + 1, d.limit_violation * kRadToDeg);
    case IkFailure::NoConvergence:
      return fmt::format(
          "no solution found: the numeric solver's best attempt misses by {:.3f} mm and {:.3f} "
          "deg after {} iterations and {} restarts (the pose is probably out of reach or outside "
          "the joint limits)",
          d.position_error * 1e3, d.orientation_error * kRadToDeg, d.iterations, d.restarts);
  }
  return "unknown failure";
}

ErrorKind IkResult::errorKind() const {
  switch (diagnostics.failure) {
    case IkFailure::InvalidPose:
      return ErrorKind::BadInput;
    case IkFailure::OutsideLimits:
      return ErrorKind::Limit;
    default:
      return ErrorKind::Unreachable;
  }
}

}  // namespace pickplace
