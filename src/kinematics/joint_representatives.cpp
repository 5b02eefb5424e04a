#include "kinematics/joint_representatives.hpp"

// Every function taking or giving a vector here is always inlined, so the AVX calling
// convention GCC warns about (-Wpsabi) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>

#include "core/lanes.hpp"
#include "pickplace/core/units.hpp"

namespace pickplace::detail {

JointRange jointRange(const JointLimits& limits) {
  JointRange r;
  r.lo = limits.min;
  r.hi = limits.max;
  const double two_pi = 2 * kPi;
  const bool wide = limits.max - limits.min > two_pi + kLimitTolerance;
  r.max_reps = wide ? kMaxRepresentatives : 1;
  r.one_turn_around_zero = !wide && limits.min <= -kPi && limits.max >= kPi;
  r.narrow = limits.max - limits.min < two_pi - 4 * kLimitTolerance;
  return r;
}

namespace {

// Pairs: a Double2 is one SSE2 register, so nothing goes through memory lane by lane.
using V = Double2;
using Mask = LaneMask<V>;
constexpr size_t kWidth = 2;

/// Round to the nearest integer in doubles (the 1.5 * 2^52 shift: libm's ceil, floor and round
/// are calls, integer conversions a long chain; |q| <= pi and finite limits keep it small).
[[gnu::always_inline]] inline V nearestInteger(const V& x) {
  constexpr double kShifter = 6755399441055744.0;
  return (x + kShifter) - kShifter;
}

/// Every case, branch-free: the k with q + 2 pi k inside are [k_lo, k_hi].
[[gnu::always_inline]] inline void general(const V& q, const JointRange& r, double ref,
                                           size_t first, Representatives& out) {
  constexpr double kTwoPi = 2 * kPi, kInvTwoPi = 1 / (2 * kPi);
  const V x_lo = (r.lo - kLimitTolerance - q) * kInvTwoPi;
  const V x_hi = (r.hi + kLimitTolerance - q) * kInvTwoPi;
  const V n_lo = nearestInteger(x_lo), n_hi = nearestInteger(x_hi);
  const V k_lo = select<V>(n_lo < x_lo, n_lo + 1, n_lo);  // ceil
  const V k_hi = select<V>(n_hi > x_hi, n_hi - 1, n_hi);  // floor
  const Mask inside = k_lo <= k_hi;
  // None inside: the one just below lo or just above hi, whichever is nearer to the range.
  const V below_lo = q + kTwoPi * (k_lo - 1), above_hi = q + kTwoPi * (k_hi + 1);
  const V outside = select<V>(r.lo - below_lo <= above_hi - r.hi, below_lo, above_hi);
  // Nearest to ref first, then outwards by distance.
  const V k_ref = minLanes(maxLanes(nearestInteger((ref - q) * kInvTwoPi), k_lo), k_hi);
  storeLanes(select<V>(inside, clampLanes<V>(q + kTwoPi * k_ref, r.lo, r.hi), outside),
             out.value[0], first);
  const V count =
      select<V>(inside, minLanes(k_hi - k_lo + 1, broadcast<V>(r.max_reps)), broadcast<V>(1.0));
  for (size_t i = 0; i < kWidth; ++i) out.count[first + i] = static_cast<int>(count[i]);
  out.inside |= laneBits<V>(inside) << first;
  if (r.max_reps == 1) return;
  V below = k_ref - 1, above = k_ref + 1;
  for (size_t k = 1; k < static_cast<size_t>(kMaxRepresentatives); ++k) {
    const Mask take_below =
        (above > k_hi) | ((below >= k_lo) & (absLanes(q + kTwoPi * below - ref) <=
                                             absLanes(q + kTwoPi * above - ref)));
    storeLanes(clampLanes<V>(q + kTwoPi * select<V>(take_below, below, above), r.lo, r.hi),
               out.value[k], first);
    below = select<V>(take_below, below - 1, below);
    above = select<V>(take_below, above, above + 1);
  }
}

}  // namespace

void representatives(const std::array<double, kRepresentativeLanes>& q, const JointRange& r,
                     double ref, Representatives& out) {
  out.inside = 0;
  for (size_t first = 0; first < kRepresentativeLanes; first += kWidth) {
    const V qg = loadLanes<V>(q, first);
    // The usual ranges, plainly inside: the angle itself is the one representative.
    bool plain = false;
    if (r.one_turn_around_zero) {
      plain = !anyLane<V>(absLanes(qg) >= kPi - kLimitTolerance);
    } else if (r.narrow) {
      plain = !anyLane<V>((qg < r.lo - kLimitTolerance) | (qg > r.hi + kLimitTolerance));
    }
    if (plain) {
      storeLanes(r.one_turn_around_zero ? qg : clampLanes<V>(qg, r.lo, r.hi), out.value[0], first);
      for (size_t i = 0; i < kWidth; ++i) out.count[first + i] = 1;
      out.inside |= ((1 << kWidth) - 1) << first;
      continue;
    }
    general(qg, r, ref, first, out);
  }
}

}  // namespace pickplace::detail
