#include "kinematics/joint_representatives.hpp"

// Every function taking or giving a vector here is always inlined, so the AVX calling
// convention GCC warns about (-Wpsabi) never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>

#include "core/cpu_features.hpp"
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
  r.within_one_turn = r.narrow && limits.min >= -kPi && limits.max <= kPi;
  r.wide_around_zero = wide && limits.min <= -kPi && limits.max >= kPi &&
                       limits.min > -3 * kPi + kLimitTolerance &&
                       limits.max < 3 * kPi - kLimitTolerance;
  return r;
}

namespace {

// Written once on a vector type V: Double2 pairs for the baseline (one SSE2 register each, so
// nothing goes through memory lane by lane), Double4 in a function compiled for AVX2 (no FMA:
// the same rounding, so the same decisions at the limits, on every processor).
template <class V>
constexpr size_t kWidth = sizeof(V) / sizeof(double);

/// The counts of lanes first.. and their `several` bits (from the vector: reading the counts
/// back wide right after writing them narrow would stall the store buffer).
template <class V>
[[gnu::always_inline]] inline void storeCounts(const V& count, size_t first, Representatives& out) {
  for (size_t i = 0; i < kWidth<V>; ++i) out.count[first + i] = static_cast<int>(count[i]);
  out.several |= laneBits<V>(count > 1.0) << first;
}

/// Every case, branch-free: the k with q + 2 pi k inside are [k_lo, k_hi].
/// Returns the inside bits of the lanes (from bit 0).
template <class V>
[[gnu::always_inline]] inline int general(const V& q, const JointRange& r, double ref, size_t first,
                                          Representatives& out) {
  using Mask = LaneMask<V>;
  constexpr double kTwoPi = 2 * kPi, kInvTwoPi = 1 / (2 * kPi);
  const V x_lo = (r.lo - kLimitTolerance - q) * kInvTwoPi;
  const V x_hi = (r.hi + kLimitTolerance - q) * kInvTwoPi;
  const V n_lo = roundToInteger<V>(x_lo), n_hi = roundToInteger<V>(x_hi);
  const V k_lo = select<V>(n_lo < x_lo, n_lo + 1, n_lo);  // ceil
  const V k_hi = select<V>(n_hi > x_hi, n_hi - 1, n_hi);  // floor
  const Mask inside = k_lo <= k_hi;
  // None inside: the one just below lo or just above hi, whichever is nearer to the range.
  const V below_lo = q + kTwoPi * (k_lo - 1), above_hi = q + kTwoPi * (k_hi + 1);
  const V outside = select<V>(r.lo - below_lo <= above_hi - r.hi, below_lo, above_hi);
  // Nearest to ref first, then outwards by distance.
  const V k_ref = minLanes(maxLanes(roundToInteger<V>((ref - q) * kInvTwoPi), k_lo), k_hi);
  storeLanes(select<V>(inside, clampLanes<V>(q + kTwoPi * k_ref, r.lo, r.hi), outside),
             out.value[0], first);
  const V count =
      select<V>(inside, minLanes(k_hi - k_lo + 1, broadcast<V>(r.max_reps)), broadcast<V>(1.0));
  storeCounts<V>(count, first, out);
  const int inside_bits = laneBits<V>(inside);
  if (r.max_reps == 1) return inside_bits;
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
  return inside_bits;
}

/// A narrow range within [-pi, pi]: q is inside, or q -+ 2 pi is (only at an end at +-pi), or
/// nothing is; then the nearer to the range of q and q -+ 2 pi beyond the other end. Returns the
/// inside bits.
template <class V>
[[gnu::always_inline]] inline int withinOneTurn(const V& q, const JointRange& r, size_t first,
                                                Representatives& out) {
  using Mask = LaneMask<V>;
  constexpr double kTwoPi = 2 * kPi;
  const double lo = r.lo - kLimitTolerance, hi = r.hi + kLimitTolerance;
  const Mask below = q<lo, above = q> hi;
  // Below lo: q or q + 2 pi (above hi); above hi: q or q - 2 pi (below lo).
  const V other = select<V>(below, q + kTwoPi, q - kTwoPi);
  const Mask other_in = (below | above) & (other >= lo) & (other <= hi);
  const V gap_q = select<V>(below, r.lo - q, q - r.hi);
  const V gap_other = select<V>(below, other - r.hi, r.lo - other);
  const V outside = select<V>(gap_other < gap_q, other, q);
  const V in = select<V>(other_in, other, q);
  const Mask out_of_range = (below | above) & ~other_in;
  storeLanes(select<V>(out_of_range, outside, clampLanes<V>(in, r.lo, r.hi)), out.value[0], first);
  for (size_t i = 0; i < kWidth<V>; ++i) out.count[first + i] = 1;
  return ~laneBits<V>(out_of_range) & ((1 << kWidth<V>)-1);
}

/// A range around zero wider than a turn but within +-3 pi: q itself is inside, q + 2 pi and
/// q - 2 pi may be; ordered as general() orders them (nearest to ref, then outwards by
/// distance, the lower first on a tie). Returns the inside bits (all set).
template <class V>
[[gnu::always_inline]] inline int wideAroundZero(const V& q, const JointRange& r, double ref,
                                                 size_t first, Representatives& out) {
  using Mask = LaneMask<V>;
  constexpr double kTwoPi = 2 * kPi;
  const V up = q + kTwoPi, down = q - kTwoPi;
  const Mask up_in = up <= r.hi + kLimitTolerance, down_in = down >= r.lo - kLimitTolerance;
  const V d_q = absLanes(q - ref), d_up = absLanes(up - ref), d_down = absLanes(down - ref);
  // The nearest: k_ref = round((ref - q) / 2 pi) within the k that are inside.
  const Mask take_up = up_in & (d_up < d_q), take_down = down_in & (d_down < d_q);
  const V first_value = select<V>(take_up, up, select<V>(take_down, down, q));
  // Then the others outwards: from q, the nearer of down and up (down on a tie); from up or
  // down, q and then the far side.
  const Mask down_first = down_in & (~up_in | (d_down <= d_up));
  const V second_from_q = select<V>(down_first, down, up);
  const V third_from_q = select<V>(down_first, up, down);
  const V second = select<V>(take_up | take_down, q, second_from_q);
  const V third = select<V>(take_up, down, select<V>(take_down, up, third_from_q));
  storeLanes(clampLanes<V>(first_value, r.lo, r.hi), out.value[0], first);
  storeLanes(clampLanes<V>(second, r.lo, r.hi), out.value[1], first);
  storeLanes(clampLanes<V>(third, r.lo, r.hi), out.value[2], first);
  const V count =
      1.0 + select<V>(up_in, broadcast<V>(1.0), V{}) + select<V>(down_in, broadcast<V>(1.0), V{});
  storeCounts<V>(count, first, out);
  return (1 << kWidth<V>)-1;
}

template <class V>
[[gnu::always_inline]] inline void representativesLanes(
    const std::array<double, kRepresentativeLanes>& q, const JointRange& range, double ref,
    Representatives& out) {
  const JointRange r = range;  // a copy: the stores to `out` cannot change it
  // The usual range of one turn around zero, every angle plainly inside (not at +-pi): the
  // angle itself is the one representative.
  if (r.one_turn_around_zero) {
    // (An or of masks, not a max of |q|: a lane of a branch without solution may hold NaN,
    // which a max would let through in place of a value at +-pi.)
    LaneMask<V> at_pi{};
    for (size_t first = 0; first < kRepresentativeLanes; first += kWidth<V>) {
      at_pi |= absLanes(loadLanes<V>(q, first)) >= kPi - kLimitTolerance;
    }
    if (!anyLane<V>(at_pi)) {
      out.value[0] = q;
      out.count.fill(1);
      out.inside = (1 << kRepresentativeLanes) - 1;
      out.several = 0;
      return;
    }
  }
  int inside = 0;
  out.several = 0;
  for (size_t first = 0; first < kRepresentativeLanes; first += kWidth<V>) {
    const V qg = loadLanes<V>(q, first);
    if (r.within_one_turn) {
      inside |= withinOneTurn<V>(qg, r, first, out) << first;
    } else if (r.narrow &&
               !anyLane<V>((qg < r.lo - kLimitTolerance) | (qg > r.hi + kLimitTolerance))) {
      // A range shorter than a turn holds at most one representative: this one.
      storeLanes(clampLanes<V>(qg, r.lo, r.hi), out.value[0], first);
      for (size_t i = 0; i < kWidth<V>; ++i) out.count[first + i] = 1;
      inside |= ((1 << kWidth<V>)-1) << first;
    } else if (r.wide_around_zero) {
      inside |= wideAroundZero<V>(qg, r, ref, first, out) << first;
    } else {
      inside |= general<V>(qg, r, ref, first, out) << first;
    }
  }
  out.inside = inside;
}

void representativesBaseline(const std::array<double, kRepresentativeLanes>& q,
                             const JointRange& range, double ref, Representatives& out) {
  representativesLanes<Double2>(q, range, ref, out);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void representativesAvx2(
    const std::array<double, kRepresentativeLanes>& q, const JointRange& range, double ref,
    Representatives& out) {
  representativesLanes<Double4>(q, range, ref, out);
}

using RepresentativesFn = void (*)(const std::array<double, kRepresentativeLanes>&,
                                   const JointRange&, double, Representatives&);
const RepresentativesFn kBestRepresentatives =
    cpuHasAvx2() ? &representativesAvx2 : &representativesBaseline;
#endif

}  // namespace

void representatives(const std::array<double, kRepresentativeLanes>& q, const JointRange& range,
                     double ref, Representatives& out) {
#if defined(__x86_64__)
  kBestRepresentatives(q, range, ref, out);
#else
  representativesBaseline(q, range, ref, out);
#endif
}

}  // namespace pickplace::detail
