/// @file
/// The DEM kernel's 3x3 tensor: nine doubles, row-major (T[3 i + j] = T_ij). Stresses (compression
/// positive, sigma_ij = -(1/V) sum_c f_i d_j), fabric sums and rotation matrices are all Tensor3.
/// Plain storage, so that a Simulation stays trivially copyable into a checkpoint.
#pragma once

#include <array>

namespace gapstiff::dem {

using Tensor3 = std::array<double, 9>;

/// The mean of the two lateral (x, y) normal components, (T_11 + T_22) / 2: "sigma3" of a state
/// probed along z.
[[nodiscard]] inline double lateral_mean(const Tensor3& t) noexcept { return 0.5 * (t[0] + t[4]); }

/// The mean of the three normal components, tr(T) / 3.
[[nodiscard]] inline double normal_mean(const Tensor3& t) noexcept {
  return (t[0] + t[4] + t[8]) / 3.0;
}

}  // namespace gapstiff::dem
