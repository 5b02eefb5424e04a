#include "pickplace/planning/arm_validity.hpp"

#include <cmath>

#include "pickplace/kinematics/forward_kinematics.hpp"

namespace pickplace {
namespace {

/// r_i: the chain from joint i's axis to the TCP is at most the sum of the DH lengths from row
/// i on (both conventions: row i's own lengths are included) plus the tool offset, and a link's
/// surface lies its radius farther out.
JointVector motionBoundOf(const RobotModel& robot, const ArmCollisionModel& model) {
  double radius = 0;
  for (const ArmPiece& piece : model.pieces()) radius = std::max(radius, piece.radius);
  JointVector bound;
  double beyond = robot.toolFrame().translation().norm() + radius;
  for (int i = kDof - 1; i >= 0; --i) {
    beyond += std::abs(robot.dh(i).a) + std::abs(robot.dh(i).d);
    bound[i] = beyond;
  }
  return bound;
}

}  // namespace

ArmValidity::ArmValidity(const RobotModel& robot, std::optional<double> table_z,
                         const std::vector<ObjectSpec>& objects, int held, int gripped)
    : robot_(robot), checker_(robot, table_z, objects) {
  for (const ObjectSpec& o : objects) names_.push_back(o.name);
  query_.held = held;
  query_.gripped = gripped;
  bound_ = motionBoundOf(robot, checker_.model());
}

double ArmValidity::clearance(const JointVector& q, double cutoff) const {
  LinkFrames frames;
  computeLinkFrames(robot_, q, frames);
  ArmQuery query = query_;
  query.distance_cutoff = cutoff;
  ArmCheckResult result;
  checker_.check(frames, query, result);
  if (!result.hits.empty()) return -result.hits.front().penetration;
  return result.clearance;
}

int ArmValidity::closestObjectIndex(const JointVector& q) const {
  const ArmCheckResult result = checker_.check(linkFrames(robot_, q), query_);
  if (!result.hits.empty()) return result.hits.front().object;
  return result.clearance_object;
}

std::string ArmValidity::closestObstacle(const JointVector& q) const {
  const int object = closestObjectIndex(q);
  if (object == -1) return "table";
  if (object < 0) return {};
  return names_[static_cast<size_t>(object)];
}

}  // namespace pickplace
