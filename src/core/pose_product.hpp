#pragma once
// The product of two poses, inline, for the hot loops (FK of all frames, a collision check).
#include "pickplace/core/types.hpp"

namespace pickplace {

/// X_AB * X_BC: Eigen's product of two isometries is an out-of-line call, a few per cent of a
/// collision check of one configuration (measured with callgrind, docs/collision.md).
inline Pose composed(const Pose& X_AB, const Pose& X_BC) {
  Pose X_AC;
  X_AC.linear() = X_AB.linear() * X_BC.linear();
  X_AC.translation() = X_AB.linear() * X_BC.translation() + X_AB.translation();
  X_AC.makeAffine();
  return X_AC;
}

}  // namespace pickplace
