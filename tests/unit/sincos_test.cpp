#include "core/sincos.hpp"

#include <gtest/gtest.h>

#include <random>

namespace pickplace {
namespace {

TEST(Sincos, AgreesWithLibmToAFewUlp) {
  std::mt19937_64 rng(5);
  for (double range : {1.0, 4.0, 30.0, 2e4, 2e6}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int n = 0; n < 200000; ++n) {
      const double x = u(rng);
      double s = 0, c = 0;
      detail::sincos(x, s, c);
      ASSERT_NEAR(s, std::sin(x), 4e-16) << x;
      ASSERT_NEAR(c, std::cos(x), 4e-16) << x;
    }
  }
}

TEST(Sincos, ExactAtSpecialAngles) {
  double s = 1, c = 0;
  detail::sincos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
  for (int k = -8; k <= 8; ++k) {
    const double x = k * 1.5707963267948966;
    detail::sincos(x, s, c);
    EXPECT_NEAR(s, std::sin(x), 1e-16) << k;
    EXPECT_NEAR(c, std::cos(x), 1e-16) << k;
  }
}

TEST(Sincos, PairedGivesBitForBitTheScalarResults) {
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(-50, 50);
  for (int n = 0; n < 200000; ++n) {
    const double x0 = n < 17 ? (n - 8) * 1.5707963267948966 : u(rng), x1 = u(rng);
    double s0 = 0, c0 = 0, s1 = 0, c1 = 0, s = 0, c = 0;
    detail::sincosReduced2(x0, x1, s0, c0, s1, c1);
    detail::sincosReduced(x0, s, c);
    ASSERT_EQ(s0, s) << x0;
    ASSERT_EQ(c0, c) << x0;
    detail::sincosReduced(x1, s, c);
    ASSERT_EQ(s1, s) << x1;
    ASSERT_EQ(c1, c) << x1;
  }
}

}  // namespace
}  // namespace pickplace
