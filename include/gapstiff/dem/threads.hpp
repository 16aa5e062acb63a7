/// @file
/// The OpenMP threads a parallel region of the DEM may use, and the items each of them takes.
#pragma once

#include <algorithm>
#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gapstiff::dem {

/// The threads the next parallel region gets (omp_get_max_threads); 1 without OpenMP.
[[nodiscard]] inline int openmp_threads() noexcept {
#ifdef _OPENMP
  return std::max(1, omp_get_max_threads());
#else
  return 1;
#endif
}

/// The items [begin, end) of a loop over n items one thread of a parallel region takes.
struct ThreadRange {
  std::size_t begin = 0, end = 0;
};

/// The calling thread's items of a loop over n items in the enclosing parallel region (the whole
/// loop outside one): the t-th of near-equal runs, as every loop over the bodies of a step takes
/// them (so that a thread moves the bodies whose forces it has unpacked).
[[nodiscard]] inline ThreadRange thread_range(std::size_t n) noexcept {
  std::size_t t = 0, nt = 1;
#ifdef _OPENMP
  t = static_cast<std::size_t>(omp_get_thread_num());
  nt = static_cast<std::size_t>(omp_get_num_threads());
#endif
  return {n * t / nt, n * (t + 1) / nt};
}

}  // namespace gapstiff::dem
