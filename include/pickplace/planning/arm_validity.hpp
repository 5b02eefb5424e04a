#pragma once
// ConfigurationValidity over the arm's collision model (collision/arm_collision.hpp, FCL): the
// arm's links and tool against the table and the objects of the cell, with the object held or
// lined up on left out for the flange end, as the simulator checks it.
#include <optional>
#include <string>
#include <vector>

#include "pickplace/collision/arm_collision.hpp"
#include "pickplace/planning/configuration_validity.hpp"

namespace pickplace {

class ArmValidity final : public ConfigurationValidity {
 public:
  /// `objects` where they are now (ObjectSpec::X_WG); `held` the object the gripper holds (it
  /// moves with the tool and is not an obstacle), `gripped` the one the tool is lined up on.
  ArmValidity(const RobotModel& robot, std::optional<double> table_z,
              const std::vector<ObjectSpec>& objects, int held = -1, int gripped = -1);

  double clearance(const JointVector& q, double cutoff) const override;
  std::string closestObstacle(const JointVector& q) const override;
  const JointVector& motionBound() const override { return bound_; }

  /// The obstacle the arm is closest to at q: -1 the table, -2 none, else the object's index.
  int closestObjectIndex(const JointVector& q) const;

 private:
  const RobotModel& robot_;
  std::vector<std::string> names_;
  ArmCollisionChecker checker_;
  ArmQuery query_;
  JointVector bound_ = JointVector::Zero();
};

}  // namespace pickplace
