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
  // The checker's clearance leaves the held object against the table and the resting objects
  // out (it rests on them when gripped and let go) and counts it only once it is in, deeper
  // than the tolerance: a held box would close on a resting one unseen, and the continuous
  // checks would step over the contact. Its distance to the objects comes from a second
  // checker of the objects alone (whose signed clearance has every pair); the table is left
  // out, so a box held on the table it slides along still moves.
  if (held.object >= 0 && cell.objects.size() > 1) {
    Cell objects = cell;
    objects.table_z = std::nullopt;
    objects.obstacles.clear();
    held_checker_.emplace(robot, objects, tool, held);
  }
}

double ArmValidity::clearance(const JointVector& q, double cutoff) const {
  return clearanceOf(q, cutoff, nullptr);
}

double ArmValidity::look(const JointVector& q, double cutoff, JointVector& lever) const {
  const double d = clearanceOf(q, cutoff, &lever);
  lever = lever.cwiseMin(bound_);  // either is a bound
  return d;
}

double ArmValidity::clearanceOf(const JointVector& q, double cutoff, JointVector* lever) const {
  // A margin: a bound that is no larger than the distance serves (and spares FCL), and in
  // contact only the sign counts (every caller stops there): a hit's depth may be a bound.
  const ArmCheckResult result = checker_.checkClearance(q, cutoff, lever);
  if (!result.hits.empty()) {
    double deepest = 0;
    for (const ArmHit& hit : result.hits) deepest = std::max(deepest, hit.penetration);
    return -deepest;
  }
  double least = std::min(result.clearance, result.self_clearance / 2);
  if (held_checker_) {
    // The held object against the resting objects: the object tolerance deeper is a hit.
    const ArmCheckResult objects = held_checker_->checkClearance(q, cutoff);
    least =
        std::min(least, objects.signed_clearance + held_checker_->arm().options().object_tolerance);
  }
  return least;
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
