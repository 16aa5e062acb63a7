/// @file
/// The DEM kernel's one value of pi and the sphere volume built on it.
#pragma once

namespace gapstiff::dem {

inline constexpr double pi = 3.14159265358979323846;

/// Volume of a sphere of radius r, 4/3 pi r^3 (m^3 for r in m).
[[nodiscard]] inline double sphere_volume(double r) noexcept { return 4.0 / 3.0 * pi * r * r * r; }

}  // namespace gapstiff::dem
