/// @file
/// The PROPS of libgapstiff_umat (examples/adapters/abaqus/gapstiff_umat.h) in one place: their
/// order and names, and the material they describe, so that what writes PROPS (the UMAT driver,
/// the *USER MATERIAL card of a fit) and the UMAT that reads them agree. PROPS(1..12): A (SI,
/// dimensionless: Table 2's printed A x 1000), alpha, n, eta, phi_tilde (Eqs. 10-17), psi_a,
/// rho_f, rho_a (Eq. 2), nu, e0 (the void ratio at zero strain, Eq. 4), sigma_r (Pa) and the
/// integration rule (0 forward Euler, 1 midpoint, 2 backward Euler). The UMAT reads 10 to 12.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "gapstiff/diagnostic.hpp"
#include "gapstiff/elasticity.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff {

/// What one Gauss point of the UMAT is made of and how it is integrated.
struct UmatMaterial {
  Parameters<double> parameters{};
  Mixture mixture{};
  double nu = 0.2;   ///< Poisson's ratio (constant)
  double e0 = 0.55;  ///< void ratio at zero strain
  Integration rule = Integration::midpoint;
};

/// How many PROPS the UMAT reads: 10 required, up to 12.
inline constexpr std::size_t umat_props_count = 12;
inline constexpr std::size_t umat_props_required = 10;

/// PROPS(k + 1)'s name, in the UMAT's order.
inline constexpr std::array<std::string_view, umat_props_count> umat_props_names{
    "A",     "alpha", "n",  "eta", "phi_tilde", "psi_a",
    "rho_f", "rho_a", "nu", "e0",  "sigma_r",   "rule"};

/// PROPS(12)'s code of an integration rule.
inline double integration_code(Integration rule) noexcept {
  switch (rule) {
    case Integration::forward_euler:
      return 0.0;
    case Integration::midpoint:
      return 1.0;
    case Integration::backward_euler:
      return 2.0;
  }
  return 1.0;
}

/// The integration rule of a PROPS(12) code (exactly 0, 1 or 2), if it is one.
inline std::optional<Integration> integration_of_code(double code) noexcept {
  if (code == 0.0) return Integration::forward_euler;
  if (code == 1.0) return Integration::midpoint;
  if (code == 2.0) return Integration::backward_euler;
  return std::nullopt;
}

/// The 12 PROPS of a material, in the UMAT's order.
inline std::array<double, umat_props_count> umat_props(const UmatMaterial& m) noexcept {
  const Parameters<double>& p = m.parameters;
  return {p.A,
          p.alpha,
          p.n,
          p.eta,
          p.phi_tilde,
          m.mixture.psi_a,
          m.mixture.rho_f,
          m.mixture.rho_a,
          m.nu,
          m.e0,
          p.sigma_r,
          integration_code(m.rule)};
}

/// A material read from PROPS, or what is wrong with their count or the rule's code.
struct UmatPropsReading {
  UmatMaterial material;
  std::string problem;  ///< empty when read
};

/// The material of PROPS(1..n): without PROPS(11) sigma_r is 100 kPa (in Pa), without PROPS(12)
/// the rule is midpoint. The values' ranges are check_umat_material's.
inline UmatPropsReading umat_material_of_props(const double* props, int n) {
  UmatPropsReading r;
  if (n < int(umat_props_required) || n > int(umat_props_count)) {
    r.problem = "NPROPS = " + std::to_string(n) +
                "; expected 10 (A, alpha, n, eta, phi_tilde, psi_a, rho_f, rho_a, nu, e0), "
                "11 (+ sigma_r) or 12 (+ integration rule)";
    return r;
  }
  UmatMaterial& m = r.material;
  m.parameters =
      Parameters<double>{props[0], props[1], props[2],
                         props[3], props[4], n >= 11 ? props[10] : units::reference_stress};
  m.mixture.psi_a = props[5];
  m.mixture.rho_f = props[6];
  m.mixture.rho_a = props[7];
  m.nu = props[8];
  m.e0 = props[9];
  if (n >= 12) {
    const std::optional<Integration> rule = integration_of_code(props[11]);
    if (!rule) {
      r.problem = "PROPS(12) (integration rule) = " + Diagnostic::format_number(props[11]) +
                  "; expected 0 (forward Euler), 1 (midpoint) or 2 (backward Euler)";
      return r;
    }
    m.rule = *rule;
  }
  return r;
}

/// The ranges of a material's values: the model's constants and mixture (check_parameters,
/// check_mixture), -1 < nu < 0.5, e0 > 0.
inline Diagnostic check_umat_material(const UmatMaterial& m) noexcept {
  return first_failure(check_parameters(m.parameters), check_mixture(m.mixture),
                       check_range("nu (PROPS(9))", m.nu, -1.0L, false, 0.5L, false, "(-1, 0.5)"),
                       check_positive("e0 (PROPS(10))", m.e0));
}

}  // namespace gapstiff
