/// @file
/// The paper's Table 2 as presets, with the particle densities of each source (§3.2, §7.2).
///
/// Units of A. Table 2 prints A = 0.14, 0.14, 0.13, 0.91. Taken as dimensionless in Eq. (10)
/// (G_m / sigma_r = A e_m^-alpha (sigma3/sigma_r)^n) these give G_m = 0.14 x 100 kPa x 0.618^-3.9
/// = 92 kPa for the dense DEM fines at 100 kPa: three orders of magnitude below any sand (and
/// below what 10 GPa quartz spheres give, tens of MPa, which our DEM kernel reproduces). With
/// G_m in MPa and sigma_r in kPa the same numbers give 92 MPa, the paper's Fig. 3/8 range, and
/// 64 MPa (Ottawa sand, e_m = 0.65) and 120 MPa (Ruan's silty sand, e_m = 0.8), the ranges those
/// labs report. So the printed A is in MPa/kPa and the dimensionless SI value is 1000 x printed.
/// Presets store the SI value; `A_printed` keeps the printed one for reports.
#pragma once

#include <array>
#include <string_view>

#include "gapstiff/parameters.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff {

struct Preset {
  std::string_view key;           ///< short name for command lines, e.g. "dem-spherical"
  std::string_view source;        ///< Table 2's row label
  Parameters<double> parameters;  ///< SI (A dimensionless, sigma_r = 100 kPa in Pa)
  double A_printed;               ///< A as printed in Table 2 (MPa/kPa)
  double rho_f;                   ///< particle density of the fines, kg/m^3
  double rho_a;                   ///< particle density of the aggregates, kg/m^3
};

/// A_SI = A_printed x (1 MPa / 1 kPa).
inline constexpr double A_printed_to_SI = units::MPa / units::kPa;

namespace presets {

/// Table 2, row 1: the paper's DEM, spherical aggregates (rho = 2650 kg/m^3 for both phases).
inline constexpr Preset dem_spherical{
    "dem-spherical",
    "This study (Spherical aggregates)",
    Parameters<double>{0.14 * A_printed_to_SI, 3.9, 0.37, 2.80, 0.74, units::reference_stress},
    0.14,
    2650.0,
    2650.0};

/// Table 2, row 2: the paper's DEM, natural (clumped) aggregates.
inline constexpr Preset dem_natural{
    "dem-natural",
    "This study (Natural aggregates)",
    Parameters<double>{0.14 * A_printed_to_SI, 3.9, 0.37, 2.45, 0.63, units::reference_stress},
    0.14,
    2650.0,
    2650.0};

/// Table 2, row 3: Gonzalez-Hurtado & Newson (2015), Ottawa sand with glass beads
/// (rho_f = 2660, rho_a = 2500 kg/m^3; the text gives phi_tilde = 0.741, the table 0.74).
inline constexpr Preset gonzalez_hurtado_newson{
    "gonzalez-hurtado-newson",
    "Gonzalez-Hurtado and Newson [21]",
    Parameters<double>{0.13 * A_printed_to_SI, 3.7, 0.55, 0.64, 0.74, units::reference_stress},
    0.13,
    2660.0,
    2500.0};

/// Table 2, row 4: Ruan et al. (2018), sand-fines mixture (rho_f = 2720, rho_a = 2670 kg/m^3;
/// the text gives phi_tilde = 0.602, the table 0.60).
inline constexpr Preset ruan_et_al{
    "ruan-et-al",
    "Ruan et al. [46]",
    Parameters<double>{0.91 * A_printed_to_SI, 1.3, 0.54, 1.35, 0.60, units::reference_stress},
    0.91,
    2720.0,
    2670.0};

/// All of Table 2, in its order.
inline constexpr std::array<Preset, 4> table2{dem_spherical, dem_natural, gonzalez_hurtado_newson,
                                              ruan_et_al};

/// The preset with the given key, or nullptr.
inline const Preset* find(std::string_view key) noexcept {
  for (const Preset& p : table2) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

}  // namespace presets
}  // namespace gapstiff
