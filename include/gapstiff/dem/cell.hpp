/// @file
/// The periodic orthorhombic cell of the DEM kernel: three edge lengths, driven by a true strain
/// rate per axis (positive = extension). Compressive stresses are positive elsewhere in dem/.
#pragma once

#include <array>
#include <cmath>

namespace gapstiff::dem {

/// The image of the (finite) coordinate p in [0, L). fmod is exact, so however far p lies, the
/// remainder is in (-L, L); adding L to a tiny negative one can round to L itself, hence the
/// second correction.
inline double wrapped(double p, double L) noexcept {
  double w = std::fmod(p, L);
  if (w < 0.0) w += L;
  if (w >= L) w -= L;
  return w;
}

/// A periodic box [0, L0) x [0, L1) x [0, L2) whose edges deform at strain_rate (1/s, per axis).
struct PeriodicCell {
  std::array<double, 3> length{1.0, 1.0, 1.0};       ///< edge lengths, m
  std::array<double, 3> strain_rate{0.0, 0.0, 0.0};  ///< d ln L / dt per axis, 1/s
  std::array<double, 3> log_strain{0.0, 0.0, 0.0};   ///< accumulated ln(L / L_start), + = extension

  [[nodiscard]] double volume() const noexcept { return length[0] * length[1] * length[2]; }

  /// Deforms the cell by one step dt at the current strain rate: L <- L (1 + rate dt).
  void advance(double dt) noexcept {
    for (std::size_t k = 0; k < 3; ++k) {
      const double de = strain_rate[k] * dt;
      length[k] *= 1.0 + de;
      log_strain[k] += std::log1p(de);
    }
  }

  /// The integer image shift s (per axis) that makes d + s L the minimum image of a separation d.
  [[nodiscard]] int image_shift(int axis, double d) const noexcept {
    return -static_cast<int>(std::lround(d / length[static_cast<std::size_t>(axis)]));
  }
};

}  // namespace gapstiff::dem
