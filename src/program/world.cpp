#include "pickplace/program/world.hpp"

#include <cmath>
#include <limits>

#include "pickplace/core/rotation.hpp"

namespace pickplace {

World::World(std::vector<ObjectSpec> objects, const CheckSettings& checks,
             std::optional<double> table_z)
    : objects_(std::move(objects)), checks_(checks), table_z_(table_z) {
  for (const auto& object : objects_) poses_.push_back(object.X_WG);
}

int World::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (object(i).name == name) return i;
  }
  return -1;
}

double World::distance(int i, const Pose& X_WT) const {
  return (pose(i).translation() - X_WT.translation()).norm();
}

double World::angle(int i, const Pose& X_WT) const {
  const double c = std::clamp(pose(i).linear().col(2).dot(X_WT.linear().col(2)), -1.0, 1.0);
  return std::acos(c);
}

bool World::canAttach(int i, const Pose& X_WT) const {
  return distance(i, X_WT) <= checks_.attach_distance && angle(i, X_WT) <= checks_.attach_angle;
}

int World::objectAtTcp(const Pose& X_WT, int held) const {
  int best = -1;
  for (int i = 0; i < size(); ++i) {
    if (i == held || !canAttach(i, X_WT)) continue;
    if (best < 0 || distance(i, X_WT) < distance(best, X_WT)) best = i;
  }
  return best;
}

int World::nearestObject(const Pose& X_WT, int held) const {
  int best = -1;
  for (int i = 0; i < size(); ++i) {
    if (i == held) continue;
    if (best < 0 || distance(i, X_WT) < distance(best, X_WT)) best = i;
  }
  return best;
}

bool World::level(int i) const {
  // The grasp frame's z points down into the object when it stands level.
  const double c = std::clamp(-pose(i).linear().col(2).z(), -1.0, 1.0);
  return std::acos(c) <= checks_.attach_angle;
}

Support World::supportOf(int i, int held) const {
  Support support;
  if (!level(i)) {
    support.tilted = true;
    support.gap = std::numeric_limits<double>::quiet_NaN();
    return support;
  }
  const Vector3 bottom = pose(i) * Vector3(0, 0, object(i).size.z());
  const double tol = checks_.support_distance;
  double highest_below = -std::numeric_limits<double>::infinity();
  if (table_z_) {
    if (std::abs(bottom.z() - *table_z_) <= tol) {
      support.kind = Support::Kind::Table;
      return support;
    }
    if (*table_z_ <= bottom.z() + tol) highest_below = *table_z_;
  }
  for (int j = 0; j < size(); ++j) {
    if (j == i || j == held || !level(j)) continue;
    const Vector3 p_J = pose(j).inverse() * bottom;  // the bottom centre in j's grasp frame
    const Vector3& s = object(j).size;
    if (std::abs(p_J.x()) > s.x() / 2 + tol || std::abs(p_J.y()) > s.y() / 2 + tol) continue;
    const double top = pose(j).translation().z();
    if (std::abs(bottom.z() - top) <= tol) {
      support.kind = Support::Kind::Object;
      support.object = j;
      return support;
    }
    if (top <= bottom.z() + tol) highest_below = std::max(highest_below, top);
  }
  support.gap = std::isfinite(highest_below) ? bottom.z() - highest_below
                                             : std::numeric_limits<double>::infinity();
  return support;
}

std::vector<int> World::objectsOn(int i, int held) const {
  std::vector<int> above;
  for (int j = 0; j < size(); ++j) {
    if (j == i || j == held) continue;
    const Support s = supportOf(j, held);
    if (s.kind == Support::Kind::Object && s.object == i) above.push_back(j);
  }
  return above;
}

}  // namespace pickplace
