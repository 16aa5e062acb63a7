/// @file
/// The OpenMP threads a parallel region of the DEM may use.
#pragma once

#include <algorithm>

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

}  // namespace gapstiff::dem
