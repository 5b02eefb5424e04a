#pragma once
// What the processor this runs on can do, for the kernels compiled for more than the baseline
// instruction set (functions with __attribute__((target(...)))) and chosen at run time.
namespace pickplace::detail {

/// AVX2 (and with it AVX): the 4-lane double vectors.
inline bool cpuHasAvx2() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();  // may run before the constructor that initialises the feature bits
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

/// AVX2 and FMA.
inline bool cpuHasAvx2Fma() {
#if defined(__x86_64__) && defined(__GNUC__)
  return cpuHasAvx2() && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace pickplace::detail
