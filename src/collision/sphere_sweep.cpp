// Bounding spheres sorted along x (sphere_sweep.hpp).
#include "sphere_sweep.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

namespace pickplace {

void SphereSweep::assign(const std::vector<Vector3>& centres, const std::vector<double>& radii) {
  centres_ = centres;
  radii_ = radii;
  radii_.resize(centres_.size(), 0.0);
  max_radius_ = 0;
  for (const double r : radii_) max_radius_ = std::max(max_radius_, r);
  by_x_.clear();
  for (size_t k = 0; k < centres_.size(); ++k)
    by_x_.push_back({centres_[k].x(), static_cast<int>(k)});
  std::sort(by_x_.begin(), by_x_.end(), [](const Entry& a, const Entry& b) { return a.x < b.x; });
}

void SphereSweep::move(int i, const Vector3& centre) {
  centres_[static_cast<size_t>(i)] = centre;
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
  // Marked in a bitmap by index and read out in order: no sort of what the slab holds.
  thread_local std::vector<std::uint64_t> marked;
  marked.resize((centres_.size() + 63) / 64, 0);
  for (; it != by_x_.end() && it->x <= hi.x() + reach; ++it) {
    const auto k = static_cast<size_t>(it->index);
    const Vector3& c = centres_[k];
    const double r = radii_[k] + slack;
    if ((lo - c).cwiseMax(c - hi).cwiseMax(0.0).squaredNorm() <= r * r)
      marked[k / 64] |= std::uint64_t{1} << (k % 64);
  }
  for (size_t w = 0; w < marked.size(); ++w) {
    for (std::uint64_t bits = marked[w]; bits != 0; bits &= bits - 1)
      out.push_back(static_cast<int>(w * 64 + static_cast<size_t>(std::countr_zero(bits))));
    marked[w] = 0;
  }
}

}  // namespace pickplace
