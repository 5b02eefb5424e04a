#pragma once
// Several doubles in one register: GCC vector types and the few operations on them that plain
// arithmetic does not give (selection, |x|, sqrt, min, max), inline and branch-free. The
// closed-form IK solves its four arm solutions lane by lane, FK computes its sines two at a time.
//
// A Double4 is one AVX register where the caller is compiled for AVX (a function with
// __attribute__((target("avx2,fma")))). Elsewhere the compiler splits it into SSE2 halves,
// slowly (lane by lane through memory: measured 0.76 us for the IK kernel against 0.33 us in
// Double2 pairs), so baseline code works in Double2.
// Everything here is always inlined, so it takes the instruction set of its caller and a
// vector never crosses a call (where AVX and SSE2 code pass them differently).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace pickplace::detail {

/// x rounded to the nearest integer (ties to even), in doubles: the 1.5 * 2^52 shift, for a
/// double or any vector of them; |x| < 2^51. libm's rint and round are calls, and a conversion
/// to an integer and back is a long chain. (Not under FMA contraction: there is no product.)
template <class T>
[[gnu::always_inline]] inline T roundToInteger(const T& x) {
  constexpr double kShifter = 6755399441055744.0;
  return (x + kShifter) - kShifter;
}

#if defined(__GNUC__)
#define PICKPLACE_LANES 1
using Double2 = double __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));
/// The comparison result of a vector of doubles: all bits set in a lane where it holds.
template <class V>
using LaneMask = decltype(V{} < V{});

/// Every lane set to x. (x - 0 is x for every x, -0 too, so the compiler drops the subtraction;
/// x + 0 would not be: -0 + 0 = +0.)
template <class V>
[[gnu::always_inline]] inline V broadcast(double x) {
  return x - V{};
}

/// a where the mask holds, b elsewhere.
template <class V>
[[gnu::always_inline]] inline V select(const LaneMask<V>& m, const V& a, const V& b) {
  return m ? a : b;
}

/// The sign bit of each lane (all other bits clear).
template <class V>
[[gnu::always_inline]] inline LaneMask<V> signBits() {
  return reinterpret_cast<LaneMask<V>>(-V{});
}

template <class V>
[[gnu::always_inline]] inline V absLanes(const V& x) {
  return reinterpret_cast<V>(reinterpret_cast<LaneMask<V>>(x) & ~signBits<V>());
}

template <class V>
[[gnu::always_inline]] inline V minLanes(const V& a, const V& b) {
  return a < b ? a : b;
}

template <class V>
[[gnu::always_inline]] inline V maxLanes(const V& a, const V& b) {
  return a > b ? a : b;
}

template <class V>
[[gnu::always_inline]] inline V clampLanes(const V& x, double lo, double hi) {
  return minLanes(maxLanes(x, broadcast<V>(lo)), broadcast<V>(hi));
}

/// sqrt per lane (no errno: the square root instruction itself; lanes below zero give NaN).
template <class V>
[[gnu::always_inline]] inline V sqrtLanes(const V& x) {
#if defined(__SSE2__)
  constexpr int kPairs = static_cast<int>(sizeof(V) / sizeof(Double2));
  V r;
  for (int i = 0; i < kPairs; ++i) {
    const Double2 pair = {x[2 * i], x[2 * i + 1]};
    const Double2 root = reinterpret_cast<Double2>(_mm_sqrt_pd(reinterpret_cast<__m128d>(pair)));
    r[2 * i] = root[0];
    r[2 * i + 1] = root[1];
  }
  return r;
#else
  V r;
  for (int i = 0; i < static_cast<int>(sizeof(V) / sizeof(double)); ++i) r[i] = std::sqrt(x[i]);
  return r;
#endif
}

/// Bit i set where the mask holds in lane i.
template <class V>
[[gnu::always_inline]] inline int laneBits(const LaneMask<V>& m) {
#if defined(__SSE2__)
  constexpr int kPairs = static_cast<int>(sizeof(V) / sizeof(Double2));
  int bits = 0;
  for (int i = 0; i < kPairs; ++i) {
    Double2 pair;
    std::memcpy(&pair, reinterpret_cast<const char*>(&m) + static_cast<size_t>(i) * sizeof pair,
                sizeof pair);
    bits |= _mm_movemask_pd(reinterpret_cast<__m128d>(pair)) << (2 * i);
  }
  return bits;
#else
  int bits = 0;
  for (int i = 0; i < static_cast<int>(sizeof(V) / sizeof(double)); ++i)
    bits |= m[i] != 0 ? 1 << i : 0;
  return bits;
#endif
}

/// True when the mask holds in any lane.
template <class V>
[[gnu::always_inline]] inline bool anyLane(const LaneMask<V>& m) {
  return laneBits<V>(m) != 0;
}

/// The lanes of v into out[first], out[first + 1], ... (one store, not one per lane).
template <class V, class Array>
[[gnu::always_inline]] inline void storeLanes(const V& v, Array& out, size_t first = 0) {
  static_assert(sizeof(out[0]) == sizeof(double));
  std::memcpy(&out[first], &v, sizeof v);
}

/// The lanes from in[first], in[first + 1], ...
template <class V, class Array>
[[gnu::always_inline]] inline V loadLanes(const Array& in, size_t first = 0) {
  static_assert(sizeof(in[0]) == sizeof(double));
  V v;
  std::memcpy(&v, &in[first], sizeof v);
  return v;
}
#endif

}  // namespace pickplace::detail
