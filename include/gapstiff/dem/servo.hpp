/// @file
/// Per-axis boundary control of the periodic cell: each axis is either strain-rate driven or
/// stress driven. The stress servo sets the axis strain increment of a step from the stress error
/// and the affine stiffness of the contacts, de = gain (sigma - target) / C_kk, clamped, where
/// C_kk = (1/V) sum_c kn (n_k d_k)^2 is the affine dsigma_kk/deps_kk of the contact network.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace gapstiff::dem {

enum class AxisMode { strain_rate, stress };

struct Servo {
  std::array<AxisMode, 3> mode{AxisMode::strain_rate, AxisMode::strain_rate, AxisMode::strain_rate};
  std::array<double, 3> target_stress{0, 0, 0};  ///< Pa, compression positive
  std::array<double, 3> strain_rate{0, 0, 0};    ///< 1/s for strain-rate axes (+ = extension)
  double gain = 0.05;                 ///< fraction of the affine correction applied per step
  double max_strain_per_step = 1e-6;  ///< clamp on |d ln L| per step of a stress axis

  /// All three axes held at the stress p.
  void isotropic(double p) {
    for (std::size_t k = 0; k < 3; ++k) {
      mode[k] = AxisMode::stress;
      target_stress[k] = p;
    }
  }
  /// Axis `axial` strain-driven at `rate`, the other two held at `lateral` stress.
  void triaxial(int axial, double rate, double lateral) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (k == static_cast<std::size_t>(axial)) {
        mode[k] = AxisMode::strain_rate;
        strain_rate[k] = rate;
      } else {
        mode[k] = AxisMode::stress;
        target_stress[k] = lateral;
      }
    }
  }

  /// The strain rate of each axis for this step, given the measured stress diagonal and the affine
  /// stiffness per axis.
  [[nodiscard]] std::array<double, 3> rates(const std::array<double, 3>& stress,
                                            const std::array<double, 3>& stiffness,
                                            double dt) const noexcept {
    std::array<double, 3> r{};
    for (std::size_t k = 0; k < 3; ++k) {
      if (mode[k] == AxisMode::strain_rate) {
        r[k] = strain_rate[k];
        continue;
      }
      const double err = stress[k] - target_stress[k];  // > 0: too much stress -> extend
      double de = (stiffness[k] > 0.0) ? gain * err / stiffness[k]
                                       : (err > 0 ? max_strain_per_step : -max_strain_per_step);
      de = std::clamp(de, -max_strain_per_step, max_strain_per_step);
      r[k] = de / dt;
    }
    return r;
  }
};

}  // namespace gapstiff::dem
