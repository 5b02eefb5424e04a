#include "core/atan2.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

namespace pickplace {
namespace {

/// Units in the last place of the larger of the two results.
double ulps(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  return std::abs(a - b) / (scale > 0 ? std::nextafter(scale, INFINITY) - scale : 4.9e-324);
}

TEST(Atan2, WithinTwoUlpOfLibmEverywhere) {
  std::mt19937_64 rng(11);
  double worst = 0;
  for (double range : {1e-8, 1.0, 3.0, 1e6}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int n = 0; n < 200000; ++n) {
      const double y = u(rng), x = u(rng);
      const double d = ulps(detail::atan2Fast(y, x), std::atan2(y, x));
      worst = std::max(worst, d);
      ASSERT_LE(d, 2.0) << "atan2(" << y << ", " << x << ")";
    }
  }
  RecordProperty("worst_ulp", std::to_string(worst));
}

TEST(Atan2, NearTheOctantAndBranchBoundaries) {
  // The ratios where the reduction switches (0.66, 1) and the axes, approached from both sides.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> tiny(-1e-6, 1e-6);
  for (double r : {0.0, 1e-300, 1e-9, 0.66, 1.0, 1.0 / 0.66, 1e9}) {
    for (int n = 0; n < 2000; ++n) {
      const double x = 1.0 + tiny(rng), y = r * (1.0 + tiny(rng));
      for (const auto& [sy, sx] : {std::pair{1.0, 1.0}, {1.0, -1.0}, {-1.0, 1.0}, {-1.0, -1.0}}) {
        ASSERT_LE(ulps(detail::atan2Fast(sy * y, sx * x), std::atan2(sy * y, sx * x)), 2.0)
            << sy * y << ", " << sx * x;
        ASSERT_LE(ulps(detail::atan2Fast(sx * x, sy * y), std::atan2(sx * x, sy * y)), 2.0)
            << sx * x << ", " << sy * y;
      }
    }
  }
}

TEST(Atan2, SignedZerosAndExactValuesAsLibm) {
  for (double y : {0.0, -0.0, 1.0, -1.0}) {
    for (double x : {0.0, -0.0, 1.0, -1.0, 5.0, -5.0}) {
      const double expected = std::atan2(y, x), got = detail::atan2Fast(y, x);
      EXPECT_LE(std::abs(got - expected), 4.5e-16) << y << ", " << x;
      EXPECT_EQ(std::signbit(got), std::signbit(expected)) << y << ", " << x;
    }
  }
  EXPECT_EQ(detail::atan2Fast(0.0, -1.0), std::atan2(0.0, -1.0));
  EXPECT_EQ(detail::atan2Fast(1.0, 0.0), std::atan2(1.0, 0.0));
  EXPECT_EQ(detail::atan2Fast(1.0, 1.0), std::atan2(1.0, 1.0));
}

TEST(Atan2, PairedGivesBitForBitTheScalarResults) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-2, 2);
  const double special[] = {0.0, -0.0, 1.0, -1.0, 0.66, -0.66, 1e-300};
  for (int n = 0; n < 200000; ++n) {
    double y0 = u(rng), x0 = u(rng), y1 = u(rng), x1 = u(rng);
    if (n < 49 * 49) {  // every pair of the special values, in both lanes
      y0 = special[n % 7];
      x0 = special[(n / 7) % 7];
      y1 = special[(n / 49) % 7];
      x1 = special[n % 5];
    }
    double a0 = 0, a1 = 0;
    detail::atan2Fast2(y0, x0, y1, x1, a0, a1);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a0),
              std::bit_cast<std::uint64_t>(detail::atan2Fast(y0, x0)))
        << y0 << ", " << x0;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a1),
              std::bit_cast<std::uint64_t>(detail::atan2Fast(y1, x1)))
        << y1 << ", " << x1;
  }
}

}  // namespace
}  // namespace pickplace
