/// @file
/// The four-lane double vectors the DEM's AVX2 loops compute with, and whether the CPU running
/// them has AVX2 (asked once, at run time). Code on the lanes is compiled for AVX2 by a target
/// attribute and entered only where cpu_has_avx2() holds; every other CPU takes the scalar code.
#pragma once

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define GAPSTIFF_DEM_AVX2 1
#endif

namespace gapstiff::dem::simd {

#ifdef GAPSTIFF_DEM_AVX2
using v4 = double __attribute__((vector_size(32)));     ///< four doubles, one per lane
using m4 = long long __attribute__((vector_size(32)));  ///< a comparison's lanes: all ones or zero
#endif

/// Whether the CPU has AVX2 (false where the lanes are not compiled in).
inline bool cpu_has_avx2() noexcept {
#ifdef GAPSTIFF_DEM_AVX2
  static const bool has = __builtin_cpu_supports("avx2") != 0;
  return has;
#else
  return false;
#endif
}

}  // namespace gapstiff::dem::simd
