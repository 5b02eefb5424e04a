// The 2 pi representatives of the 8 branches at once, against a plain enumeration of
// q + 2 pi k, on random angles, references and limits of every kind (one turn around zero,
// narrower, wider, off-centre), with angles at +-pi and at the limits.
#include "kinematics/joint_representatives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pickplace/core/units.hpp"
#include "test_helpers.hpp"

namespace pickplace {
namespace {

using detail::kLimitTolerance;

struct Expected {
  std::vector<double> inside;  ///< nearest to ref first, clamped to the limits
  double nearest_outside = 0;  ///< when none is inside
};

Expected enumerate(double q, const JointLimits& lim, double ref, int max_reps) {
  Expected e;
  std::vector<double> in;
  double best_gap = INFINITY;
  for (int k = -8; k <= 8; ++k) {
    const double v = q + 2 * kPi * k;
    if (v >= lim.min - kLimitTolerance && v <= lim.max + kLimitTolerance) {
      in.push_back(v);
    } else {
      const double gap = v < lim.min ? lim.min - v : v - lim.max;
      if (gap < best_gap) {
        best_gap = gap;
        e.nearest_outside = v;
      }
    }
  }
  // Nearest to ref first; a range of one turn or less has max_reps 1 (-pi and pi at its ends
  // are one angle: the nearer to ref).
  // (std::sort with the lower first on a tie: stable_sort's nothrow buffer would meet the
  // allocation counter's operator delete under ASan.)
  std::sort(in.begin(), in.end(), [&](double a, double b) {
    const double da = std::abs(a - ref), db = std::abs(b - ref);
    return da < db || (da == db && a < b);
  });
  std::vector<double> kept;
  for (double v : in) {
    if (static_cast<int>(kept.size()) < max_reps) kept.push_back(std::clamp(v, lim.min, lim.max));
  }
  in = kept;
  e.inside = in;
  return e;
}

TEST(JointRepresentatives, AgreeWithEnumeration) {
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> angle(-kPi, kPi), unit(0, 1);
  const std::vector<JointLimits> fixed = {
      {-kPi, kPi, 1, 1, 1},
      {-2 * kPi, 2 * kPi, 1, 1, 1},
      {-266 * kDegToRad, 266 * kDegToRad, 1, 1, 1},
      {-0.5, 1.2, 1, 1, 1},
      {0.5, 6.0, 1, 1, 1},
      {-4 * kPi, 4 * kPi, 1, 1, 1},
      {-kPi / 2, 3 * kPi / 2, 1, 1, 1},
      {-2 * kPi - 1, 2 * kPi + 1, 1, 1, 1},
      {-8, 8.5, 1, 1, 1},
      // Narrow and ending at +-pi: -pi is inside as +pi (and the other way round).
      {-kPi / 2, kPi, 1, 1, 1},
      {-kPi, kPi / 3, 1, 1, 1}};
  int cases = 0, several = 0, outside = 0, wide_around_zero = 0, three = 0;
  for (int n = 0; n < test::caseCount(200000); ++n) {
    JointLimits lim = fixed[static_cast<size_t>(n) % fixed.size()];
    if (n % 2 == 1) {  // random limits, some wider than a turn, some off-centre
      const double lo = -7 + 9 * unit(rng);
      lim.min = lo;
      lim.max = lo + 0.1 + 12 * unit(rng);
    }
    const detail::JointRange range = detail::jointRange(lim);
    wide_around_zero += range.wide_around_zero ? detail::kRepresentativeLanes : 0;
    std::array<double, detail::kRepresentativeLanes> q{};
    for (double& v : q) {
      const double u = unit(rng);
      // Some angles exactly or nearly at +-pi or at a limit, where the cases switch.
      v = u < 0.1
              ? (u < 0.05 ? kPi : -kPi) * (1 - 1e-12 * unit(rng))
              : (u < 0.2 ? std::clamp(lim.min + 2e-9 * (unit(rng) - 0.5), -kPi, kPi) : angle(rng));
    }
    const double ref = -8 + 16 * unit(rng);
    detail::Representatives reps;
    detail::representatives(q, range, ref, reps);
    for (size_t l = 0; l < q.size(); ++l) {
      ++cases;
      const Expected e = enumerate(q[l], lim, ref, range.max_reps);
      const bool inside = (reps.inside >> l & 1) != 0;
      ASSERT_EQ((reps.several >> l & 1) != 0, reps.count[l] > 1);
      ASSERT_EQ(inside, !e.inside.empty())
          << "q " << q[l] << " in [" << lim.min << ", " << lim.max << "] ref " << ref;
      if (!inside) {
        ++outside;
        EXPECT_EQ(reps.count[l], 1);
        EXPECT_NEAR(reps.value[0][l], e.nearest_outside, 1e-12) << q[l];
        continue;
      }
      ASSERT_EQ(reps.count[l], static_cast<int>(e.inside.size()))
          << "q " << q[l] << " in [" << lim.min << ", " << lim.max << "] ref " << ref;
      several += reps.count[l] > 1 ? 1 : 0;
      three += reps.count[l] == 3 ? 1 : 0;
      for (size_t k = 0; k < e.inside.size(); ++k) {
        const double v = reps.value[k][l];
        EXPECT_GE(v, lim.min);
        EXPECT_LE(v, lim.max);
        // Ties (equally near to ref on both sides) may come in either order.
        const double expected = e.inside[k];
        const bool tie =
            k + 1 < e.inside.size() &&
            std::abs(std::abs(e.inside[k] - ref) - std::abs(e.inside[k + 1] - ref)) < 1e-9;
        if (!tie) {
          EXPECT_NEAR(v, expected, 1e-12) << "rep " << k << " of q " << q[l] << " ref " << ref;
        }
      }
    }
  }
  EXPECT_GT(several, cases / 20);
  EXPECT_GT(wide_around_zero, cases / 10);
  EXPECT_GT(three, cases / 100);
  EXPECT_GT(outside, cases / 50);
}

/// Lanes of branches without a solution may hold NaN; they must not change the other lanes'
/// answers (here: +pi given as -pi, the same angle nearer to the reference).
TEST(JointRepresentatives, NaNLanesLeaveTheOthersAlone) {
  const detail::JointRange range = detail::jointRange({-kPi, kPi, 1, 1, 1});
  for (size_t at = 0; at < detail::kRepresentativeLanes; ++at) {
    std::array<double, detail::kRepresentativeLanes> q{};
    q.fill(NAN);
    q[at] = kPi;
    detail::Representatives reps;
    detail::representatives(q, range, -3.0, reps);
    EXPECT_EQ(reps.value[0][at], -kPi) << "lane " << at;
    EXPECT_EQ(reps.count[at], 1);
    EXPECT_NE(reps.inside >> at & 1, 0);
  }
}

}  // namespace
}  // namespace pickplace
