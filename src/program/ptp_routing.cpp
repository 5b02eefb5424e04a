// Routing of colliding joint moves (ptp_routing.hpp).
#include "program/ptp_routing.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "pickplace/kinematics/forward_kinematics.hpp"
#include "pickplace/planning/arm_validity.hpp"
#include "pickplace/planning/route.hpp"

namespace pickplace {
namespace {

/// 'post' and the table, for messages.
std::string labels(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " and " : ", ";
    out += obstacleLabel(names[i]);
  }
  return out;
}

/// What the move comes too close to: the obstacle at its first contact, then any other one
/// the move passes closer than the clearance (a scan at 64 instants, only to name them).
std::vector<std::string> obstaclesHit(const ConfigurationValidity& validity, const JointMove& move,
                                      double first_contact, const ContinuousCheck& check) {
  std::vector<std::string> names{validity.closestObstacle(move.at(first_contact).q)};
  constexpr int kScan = 64;
  const double keep = check.clearance + check.resolution;
  for (int k = 0; k <= kScan; ++k) {
    const JointVector q = move.at(move.duration * k / kScan).q;
    if (validity.clearance(q, keep) >= keep) continue;
    const std::string name = validity.closestObstacle(q);
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  return names;
}

}  // namespace

PtpRouting::PtpRouting(const TaskFile& task)
    : task_(task), world_(task.objects, task.checks, task.table_z) {}

void PtpRouting::gripperAction(const Step& step, const JointVector& q) {
  const Pose X_WT = forwardKinematics(task_.robot, q);
  if (step.kind == StageKind::Grip) {
    const int named = step.object.empty() ? -1 : world_.find(step.object);
    held_ = named >= 0 && world_.canAttach(named, X_WT) ? named : world_.objectAtTcp(X_WT);
    if (held_ >= 0) X_TG_ = X_WT.inverse() * world_.pose(held_);
  } else if (step.kind == StageKind::Release && held_ >= 0) {
    world_.setPose(held_, X_WT * X_TG_);
    held_ = -1;
  }
}

Result<std::optional<RoutedPtp>> PtpRouting::route(const Step& step, const JointMove& move) const {
  const PlanningSettings& settings = task_.planning;
  if (!settings.avoid_collisions) return std::nullopt;
  // The cell as the program has left it: every object where it rests now, the obstacles.
  Cell cell{.table_z = task_.table_z, .objects = task_.objects, .obstacles = task_.obstacles};
  for (int i = 0; i < world_.size(); ++i)
    cell.objects[static_cast<size_t>(i)].X_WG = world_.pose(i);
  HeldObject held{.object = held_, .X_TO = X_TG_, .gripper_closed = std::nullopt, .gripped = -1};
  // The object the tool sits on at either end (an approach of zero) is touched on purpose.
  held.gripped = world_.objectAtTcp(forwardKinematics(task_.robot, move.start()), held_);
  if (held.gripped < 0) {
    held.gripped = world_.objectAtTcp(forwardKinematics(task_.robot, move.end()), held_);
  }
  const ArmValidity validity(task_.robot, cell, task_.tool_geometry, held);
  ContinuousCheck check;
  check.clearance = settings.clearance;
  const double contact = firstContact(validity, move, check);
  if (contact < 0) return std::nullopt;

  RoutedPtp routed;
  routed.around = obstaclesHit(validity, move, contact, check);
  RouteRequest request;
  request.from = move.start();
  request.to = move.end();
  request.profile = step.joint.profile;
  request.speed = step.joint.speed;
  request.path.check = check;
  request.path.seed = settings.seed;
  request.path.time_limit = settings.time_limit;
  auto route = routeJointMove(task_.robot, validity, request);
  if (!route) {
    return fail(ErrorKind::Collision,
                fmt::format("the joint move to {} runs into {} and no way around was found: {}",
                            step.target.description, labels(routed.around), route.error().message));
  }
  routed.paths = std::move(route->paths);
  routed.moves = std::move(route->moves);
  routed.waypoints = static_cast<int>(route->path.waypoints.size()) - 2;
  return routed;
}

}  // namespace pickplace
