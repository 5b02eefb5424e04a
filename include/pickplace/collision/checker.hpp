#pragma once
// One collision checker for a configuration and for a straight joint line, built once from the
// robot, the cell, the tool and what the tool holds: the object a planner (the router, the
// planner's collision pass) asks over and over. It answers with the arm's collision model
// (collision/arm_collision.hpp): the link pieces, the tool's solids and the held object against
// the table, the resting objects, the obstacles and the arm itself.
//
// The line check is continuous, not a resolution: between two configurations no point of the
// arm moves farther than displacementBound (joint deltas times the chain's lengths beyond each
// joint, plus the radii and the tool and held object's reach), so a line whose end has more
// margin than that cannot touch anything; otherwise it is halved and both halves are checked
// the same way (docs/collision.md).
//
// Use (thread-safe: every method is const and works on the stack):
//   const CollisionChecker checker(task.robot, cellOf(task), task.tool_geometry);
//   if (checker.collides(q)) ...
//   if (!checker.segmentFree(q0, q1)) ...
#include <cstdint>
#include <limits>
#include <memory>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/collision/cell.hpp"
#include "pickplace/core/types.hpp"
#include "pickplace/robot/robot_model.hpp"

namespace pickplace {

/// What the tool holds (or is about to grip) while the checker is asked.
struct HeldObject {
  int object = -1;               ///< index into Cell::objects; -1 for nothing held
  Pose X_TO = Pose::Identity();  ///< its grasp frame in the tool frame (GripperAction::X_TO)
  /// 0 open .. 1 closed; nullopt: closed when something is held, open otherwise.
  std::optional<double> gripper_closed;
  int gripped = -1;  ///< an object the tool is lined up on: the flange end ignores it
};

/// The answer of a line check.
struct SegmentCheck {
  bool free = true;
  double s = 0;  ///< where the first contact found lies on the line, 0 (q0) .. 1 (q1)
  JointVector q = JointVector::Zero();  ///< the configuration in contact
  ArmCheckResult at;                    ///< its check (hits)
  int checks = 0;                       ///< configurations checked
};

/// The margin a check leaves before anything can touch, m: the least over the measured pairs
/// of (signed distance + the pair's tolerance), halved for the arm against itself (both sides
/// move). Pairs the check did not measure lie beyond its cutoffs (the query's distance_cutoff
/// against the cell, self_distance_cutoff against the arm itself), so the margin is at most
/// the cell's cutoff and half the arm's own.
double motionMargin(const ArmCheckResult& result, const ArmCheckOptions& options,
                    const ArmQuery& checked_with);

/// Whether checkSegment checks the line's far end itself (its caller may check it anyway).
enum class SegmentEnd { Checked, LeftToCaller };

/// The straight joint line q0 -> q1 checked with the continuous bound, the query (held object,
/// gripped object, gripper) the same all along; a held object (query.held) sits at
/// X_WT(q) * X_TO. `at_q0`: the check at q0 with `query`, whose cell cutoff is at least
/// 2 * displacementBound(q0, q1), or null to compute it.
SegmentCheck checkSegment(const ArmCollisionChecker& arm, const RobotModel& robot,
                          const ArmQuery& query, const Pose& X_TO, const JointVector& q0,
                          const JointVector& q1, const ArmCheckResult* at_q0 = nullptr,
                          SegmentEnd end = SegmentEnd::Checked);

class CollisionChecker {
 public:
  CollisionChecker(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool = {},
                   const HeldObject& held = {}, ArmCheckOptions options = {});

  /// Something touches deeper than the tolerance at q.
  bool collides(const JointVector& q) const;
  /// The signed clearance at q, m: the least distance of any checked pair (the arm against
  /// itself included), minus the deepest penetration when something touches.
  double clearance(const JointVector& q) const;
  /// The straight joint line from q0 to q1 touches nothing (the continuous bound, no
  /// resolution).
  bool segmentFree(const JointVector& q0, const JointVector& q1) const;
  /// The same with where it touches.
  SegmentCheck checkSegment(const JointVector& q0, const JointVector& q1) const;
  /// Every hit and the closest pairs at q.
  ArmCheckResult check(const JointVector& q,
                       double cutoff = std::numeric_limits<double>::infinity()) const;
  /// The same with distances that may be bounds (ArmQuery::distances_as_bounds: no larger than
  /// the exact ones, the hits the same): for margins, where FCL need not run.
  ArmCheckResult checkBounds(const JointVector& q,
                             double cutoff = std::numeric_limits<double>::infinity()) const;
  /// The same, and a hit's depth may be a lower bound on the exact one
  /// (ArmQuery::hit_depths_as_bounds), a cylinder touching a box neither proven apart nor
  /// deeper than its tolerance may be answered as touching (ArmQuery::contact_sign_only): for a
  /// clearance of which only the sign counts in contact. The arm against itself is measured up
  /// to twice the cutoff (a router halves that distance). `lever_arms`: when given, filled as
  /// ArmQuery::lever_arms says.
  ArmCheckResult checkClearance(const JointVector& q,
                                double cutoff = std::numeric_limits<double>::infinity(),
                                JointVector* lever_arms = nullptr) const;
  /// How far any point of the arm, the tool or the held object can move from q0 to q1, m.
  double displacementBound(const JointVector& q0, const JointVector& q1) const;

  const ArmCollisionChecker& arm() const { return arm_; }
  const RobotModel& robot() const { return robot_; }

 private:
  ArmQuery query(double cutoff, const Pose* X_WG_held) const;
  enum class Measure : std::uint8_t { Exact, Bounds, HitsBounded };
  ArmCheckResult checkWith(const JointVector& q, double cutoff, Measure measure,
                           JointVector* lever_arms = nullptr) const;
  RobotModel robot_;
  HeldObject held_;
  ArmCollisionChecker arm_;
  double held_reach_ = 0;
};

}  // namespace pickplace
