#pragma once
// The broad phase of the arm's collision check against many resting objects (a pallet of 64
// boxes): their bounding spheres sorted along x, so that the objects near the arm are found by
// a binary search and a walk over the slab the arm's bounding box spans, not by testing every
// object against every part of the arm (collision/arm_collision.hpp). A check then costs what
// the objects near the arm cost, whatever the number of objects in the cell.
#include <vector>

#include "pickplace/core/types.hpp"

namespace pickplace {

class SphereSweep {
 public:
  /// The spheres, numbered 0..n-1 in the order given: centres [m], radii [m]. O(n log n).
  void assign(const std::vector<Vector3>& centres, const std::vector<double>& radii);
  /// Sphere i moved to `centre` [m]: back into its place along x (O(n): objects move only when
  /// they are let go). @pre i < size()
  void move(int i, const Vector3& centre);

  /// The indices of the spheres that come within `slack` [m] of the box [lo, hi] [m] (distance
  /// from the centre to the box at most radius + slack), ascending. O(log n + the slab's count +
  /// n / 64): they are marked in a bitmap by index, not sorted.
  void near(const Vector3& lo, const Vector3& hi, double slack, std::vector<int>& out) const;

  size_t size() const { return centres_.size(); }

 private:
  struct Entry {
    double x;
    int index;
  };
  std::vector<Entry> by_x_;  ///< ascending x
  std::vector<Vector3> centres_;
  std::vector<double> radii_;
  double max_radius_ = 0;
};

}  // namespace pickplace
