#include "pickplace/planning/arm_validity.hpp"

#include <algorithm>

namespace pickplace {

ArmValidity::ArmValidity(const RobotModel& robot, const Cell& cell, const ToolGeometry& tool,
                         const HeldObject& held)
    : checker_(robot, cell, tool, held) {
  // The checker's bound is linear in |dq_i| and the same everywhere: r_i is its answer for one
  // radian of joint i.
  for (int i = 0; i < kDof; ++i) {
    bound_[i] = checker_.displacementBound(JointVector::Zero(), JointVector::Unit(i));
  }
}

double ArmValidity::clearance(const JointVector& q, double cutoff) const {
  // A margin: a bound that is no larger than the distance serves (and spares FCL).
  const ArmCheckResult result = checker_.checkBounds(q, cutoff);
  if (!result.hits.empty()) {
    double deepest = 0;
    for (const ArmHit& hit : result.hits) deepest = std::max(deepest, hit.penetration);
    return -deepest;
  }
  return std::min(result.clearance, result.self_clearance / 2);
}

std::string ArmValidity::closestObstacle(const JointVector& q) const {
  const ArmCheckResult result = checker_.check(q);
  const ArmCollisionChecker& arm = checker_.arm();
  if (!result.hits.empty()) {
    const auto deepest = std::max_element(
        result.hits.begin(), result.hits.end(),
        [](const ArmHit& a, const ArmHit& b) { return a.penetration < b.penetration; });
    return arm.bodyName(deepest->body);
  }
  const bool self_closer = result.self_clearance / 2 < result.clearance;
  if (self_closer && result.self_body.index != -2) return arm.bodyName(result.self_body);
  if (result.clearance_body.index != -2) return arm.bodyName(result.clearance_body);
  return {};
}

}  // namespace pickplace
