// The model and DEM rows live in a shared library of their own, built with the machine's vector
// units (AVX2 + FMA where the CPU has them), while the program and its calibration rows are
// built for SSE2 like libceres. Eigen's AVX build aligns heap storage to 32 bytes with its own
// allocator and libceres (a static library built for SSE2) frees with plain free(): in one
// binary the two would share Eigen's inline code and crash (double free in ceres::Covariance).
// The library's symbols are hidden but for these two entry points, so its Eigen stays its own.
#pragma once

#include <cstdint>
#include <vector>

#include "report.hpp"

#define SPEED_VS_ERROR_EXPORT __attribute__((visibility("default")))

namespace speed_vs_error {

struct DemRowSettings {
  std::size_t fines = 500;  ///< packing of the probe rows
  // The defaults keep the whole default run to a few minutes on 2 cores (each 500-fine packing
  // takes about a minute to prepare there; a 16000-step dynamic probe over a minute): for a
  // full study add --dem-steps 1000 4000 16000 --dem-rev 500 1000 2000 5000 20000.
  std::vector<std::uint64_t> probe_steps{1000, 4000};  ///< dynamic probe to eps_a = 1e-5
  std::vector<std::size_t> rev_fines{500};             ///< REV sizes (fines)
  int rev_seeds = 2;
  double sigma3 = 100e3;
};

/// The model rows (see model_rows.hpp): `states` states, median of `repeats`.
SPEED_VS_ERROR_EXPORT void run_model_rows(std::vector<Row>& rows, int states, int repeats);

/// The DEM probe and REV rows (see dem_rows.hpp).
SPEED_VS_ERROR_EXPORT void run_dem_rows(std::vector<Row>& rows, const DemRowSettings& settings,
                                        int repeats);

}  // namespace speed_vs_error
