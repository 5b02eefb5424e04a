#include "pickplace/collision/cell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pickplace {

std::array<Vector3, 8> boxCorners(const ObjectSpec& object, const Pose& X_WG) {
  std::array<Vector3, 8> corners;
  for (size_t c = 0; c < 8; ++c) {
    const Vector3 p_G((c & 1 ? 0.5 : -0.5) * object.size.x(),
                      (c & 2 ? 0.5 : -0.5) * object.size.y(), c & 4 ? object.size.z() : 0.0);
    corners[c] = X_WG * p_G;
  }
  return corners;
}

int linedUpObject(const std::vector<Pose>& X_WG, const Pose& X_WT, double attach_distance,
                  double attach_angle) {
  int best = -1;
  double best_depth = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < X_WG.size(); ++j) {
    const Pose& X = X_WG[j];
    const Vector3 p_G = X.linear().transpose() * (X_WT.translation() - X.translation());
    if (p_G.head<2>().norm() > attach_distance || p_G.z() > attach_distance) continue;
    const double c = std::clamp(X.linear().col(2).dot(X_WT.linear().col(2)), -1.0, 1.0);
    if (std::acos(c) > attach_angle) continue;
    if (std::abs(p_G.z()) < best_depth) {
      best_depth = std::abs(p_G.z());
      best = static_cast<int>(j);
    }
  }
  return best;
}

const char* obstacleShapeName(Obstacle::Shape shape) {
  switch (shape) {
    case Obstacle::Shape::Box:
      return "box";
    case Obstacle::Shape::Cylinder:
      return "cylinder";
    case Obstacle::Shape::Sphere:
      return "sphere";
    case Obstacle::Shape::Mesh:
      return "mesh";
  }
  return "box";
}

Pose obstacleCentre(const Obstacle& obstacle) {
  Pose X = obstacle.X_WO;
  const double h = obstacle.shape == Obstacle::Shape::Box        ? obstacle.size.z()
                   : obstacle.shape == Obstacle::Shape::Cylinder ? obstacle.height
                                                                 : 0.0;
  X.translation() = obstacle.X_WO * Vector3(0, 0, h / 2);
  return X;
}

}  // namespace pickplace
