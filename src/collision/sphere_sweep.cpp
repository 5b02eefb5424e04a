// Bounding spheres sorted along x (sphere_sweep.hpp).
#include "sphere_sweep.hpp"

#include <algorithm>

namespace pickplace {

void SphereSweep::set(int i, const Vector3& centre, double radius) {
  const auto k = static_cast<size_t>(i);
  if (k >= centres_.size()) {
    centres_.resize(k + 1, Vector3::Zero());
    radii_.resize(k + 1, 0.0);
    for (auto n = static_cast<int>(by_x_.size()); n <= i; ++n) by_x_.push_back({0.0, n});
  }
  centres_[k] = centre;
  radii_[k] = radius;
  max_radius_ = std::max(max_radius_, radius);
  auto entry =
      std::find_if(by_x_.begin(), by_x_.end(), [&](const Entry& e) { return e.index == i; });
  entry->x = centre.x();
  // Back into place: the others stay sorted, so one pass of insertion moves it where it belongs.
  while (entry != by_x_.begin() && (entry - 1)->x > entry->x) {
    std::iter_swap(entry, entry - 1);
    --entry;
  }
  while (entry + 1 != by_x_.end() && (entry + 1)->x < entry->x) {
    std::iter_swap(entry, entry + 1);
    ++entry;
  }
}

void SphereSweep::near(const Vector3& lo, const Vector3& hi, double slack,
                       std::vector<int>& out) const {
  out.clear();
  const double reach = max_radius_ + slack;
  auto it = std::lower_bound(by_x_.begin(), by_x_.end(), lo.x() - reach,
                             [](const Entry& e, double x) { return e.x < x; });
  for (; it != by_x_.end() && it->x <= hi.x() + reach; ++it) {
    const auto k = static_cast<size_t>(it->index);
    const Vector3& c = centres_[k];
    const double r = radii_[k] + slack;
    if ((lo - c).cwiseMax(c - hi).cwiseMax(0.0).squaredNorm() <= r * r) out.push_back(it->index);
  }
  std::sort(out.begin(), out.end());
}

}  // namespace pickplace
