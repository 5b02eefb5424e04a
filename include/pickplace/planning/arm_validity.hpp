#pragma once
// ConfigurationValidity over the cell's collision checker (collision/checker.hpp, FCL): the
// arm's links, the tool's solids and the held object against the table, the resting objects,
// the obstacles and the arm itself, with the same exclusions as the planner's collision pass and
// the simulator (the object held or lined up on left out for the flange end).
#include <optional>
#include <string>

#include "pickplace/collision/checker.hpp"
#include "pickplace/planning/configuration_validity.hpp"

namespace pickplace {

class ArmValidity final : public ConfigurationValidity {
 public:
  /// `cell` as it is during the move (objects where they rest now), `held` what the tool holds
  /// (it moves with the tool) or is lined up on.
  ArmValidity(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool = {},
              const HeldObject& held = {});

  /// The least distance to the cell, and half the least distance of the arm to itself (both
  /// sides of a self pair move, so the pair closes at most twice as fast as one point moves).
  double clearance(const JointVector& q, double cutoff) const override;
  /// The same, with the checker's lever arms at q (ArmQuery::lever_arms), no larger than
  /// motionBound().
  double look(const JointVector& q, double cutoff, JointVector& lever) const override;
  /// The body the arm is closest to (or deepest in) at q: "post", "table", "cube", "link 1 (j1)".
  std::string closestObstacle(const JointVector& q) const override;
  const JointVector& motionBound() const override { return bound_; }

  const CollisionChecker& checker() const { return checker_; }

 private:
  double clearanceOf(const JointVector& q, double cutoff, JointVector* lever) const;

  CollisionChecker checker_;
  std::optional<CollisionChecker> held_checker_;  ///< the objects alone, when one is held
  JointVector bound_ = JointVector::Zero();
};

}  // namespace pickplace
