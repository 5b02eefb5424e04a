#pragma once
// The quintic Hermite interpolant of the LIN planner's joint path between two knots. Internal
// to src/motion.
#include "pickplace/core/types.hpp"
#include "pickplace/motion/cartesian_move.hpp"

namespace pickplace::detail {

/// Quintic Hermite on s in [0, 1]: position and derivatives of the polynomial with values,
/// first and second derivatives y0, d0, e0 at 0 and y1, d1, e1 at 1 (per joint).
struct Hermite {
  JointVector p, dp, ddp, dddp;
};

/// Which outputs a Hermite evaluation needs: the midpoint check only the position, the final
/// limit check only the rates; each basis costs six 6-vector products.
enum HermiteParts : unsigned { kPosition = 1, kRates = 2, kJerk = 4, kAll = 7 };

inline Hermite hermite(double s, const JointVector& y0, const JointVector& d0,
                       const JointVector& e0, const JointVector& y1, const JointVector& d1,
                       const JointVector& e1, unsigned parts = kAll) {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  Hermite h;
  if (parts & kPosition) {
    const double h0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, h1 = s - 6 * s3 + 8 * s4 - 3 * s5,
                 h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, h3 = 0.5 * s3 - s4 + 0.5 * s5,
                 h4 = -4 * s3 + 7 * s4 - 3 * s5, h5 = 10 * s3 - 15 * s4 + 6 * s5;
    h.p = h0 * y0 + h1 * d0 + h2 * e0 + h3 * e1 + h4 * d1 + h5 * y1;
  }
  if (parts & kRates) {
    const double g0 = -30 * s2 + 60 * s3 - 30 * s4, g1 = 1 - 18 * s2 + 32 * s3 - 15 * s4,
                 g2 = s - 4.5 * s2 + 6 * s3 - 2.5 * s4, g3 = 1.5 * s2 - 4 * s3 + 2.5 * s4,
                 g4 = -12 * s2 + 28 * s3 - 15 * s4, g5 = 30 * s2 - 60 * s3 + 30 * s4;
    const double f0 = -60 * s + 180 * s2 - 120 * s3, f1 = -36 * s + 96 * s2 - 60 * s3,
                 f2 = 1 - 9 * s + 18 * s2 - 10 * s3, f3 = 3 * s - 12 * s2 + 10 * s3,
                 f4 = -24 * s + 84 * s2 - 60 * s3, f5 = 60 * s - 180 * s2 + 120 * s3;
    h.dp = g0 * y0 + g1 * d0 + g2 * e0 + g3 * e1 + g4 * d1 + g5 * y1;
    h.ddp = f0 * y0 + f1 * d0 + f2 * e0 + f3 * e1 + f4 * d1 + f5 * y1;
  }
  if (parts & kJerk) {
    const double k0 = -60 + 360 * s - 360 * s2, k1 = -36 + 192 * s - 180 * s2,
                 k2 = -9 + 36 * s - 30 * s2, k3 = 3 - 24 * s + 30 * s2,
                 k4 = -24 + 168 * s - 180 * s2, k5 = 60 - 360 * s + 360 * s2;
    h.dddp = k0 * y0 + k1 * d0 + k2 * e0 + k3 * e1 + k4 * d1 + k5 * y1;
  }
  return h;
}

/// The interpolant between knots a and b at u in [0, 1] of the interval (h = b.sigma -
/// a.sigma): the derivatives in sigma scaled to the unit interval.
inline Hermite hermiteBetween(const LinKnot& a, const LinKnot& b, double u, unsigned parts = kAll) {
  const double h = b.sigma - a.sigma;
  return hermite(u, a.q, a.dq * h, a.ddq * h * h, b.q, b.dq * h, b.ddq * h * h, parts);
}

}  // namespace pickplace::detail
