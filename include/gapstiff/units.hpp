/// @file
/// Units. gapstiff works in SI throughout: stresses and moduli in pascal (Pa), densities in
/// kg/m^3, lengths in metres. These constants convert at the edges (input files, printed tables).
#pragma once

namespace gapstiff::units {

inline constexpr double Pa = 1.0;
inline constexpr double kPa = 1.0e3;
inline constexpr double MPa = 1.0e6;
inline constexpr double GPa = 1.0e9;

/// The paper's reference stress sigma_r of Eq. (10): 100 kPa (about one atmosphere).
inline constexpr double reference_stress = 100.0 * kPa;

/// Density of quartz, the paper's particle density (§3.2), kg/m^3.
inline constexpr double quartz_density = 2650.0;

}  // namespace gapstiff::units
