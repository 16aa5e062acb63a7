/// @file
/// The Abaqus *USER MATERIAL card of a fit (io/abaqus_card.hpp) for libgapstiff_umat: the 12
/// PROPS in the UMAT's order (umat_props.hpp), the fit's constants with A in SI (dimensionless:
/// Table 2's printed A x 1000), the material's psi_a, nu, e0 and integration rule as given, the
/// particle densities of the fit's data, sigma_r of the fit; one comment line per
/// constant naming it and where its value comes from (fitted with its interval, given, fixed,
/// held, from an option). Needs no Ceres.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gapstiff/calibration/fit_file.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/gapstiff.hpp"
#include "gapstiff/io/abaqus_card.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/umat_props.hpp"

namespace gapstiff::calibration {

/// What the card needs beyond the fit: the material at the Gauss points and the integration.
/// The option names are those the refusals name.
struct CardMaterial {
  double psi_a = 0.0;
  double nu = 0.0;
  double e0 = 0.0;
  Integration rule = Integration::midpoint;
  std::string rule_source = "--rule";  ///< where the rule comes from, for its comment
};

namespace detail {

/// Where a fitted constant's value comes from, for its comment.
inline std::string constant_source(const Estimate& e, const std::string& data) {
  const auto num = [](double x) { return io::format_significant(x, 6); };
  const std::string why = e.note.empty() ? std::string() : ": " + e.note;
  switch (e.status) {
    case EstimateStatus::estimated:
      return "fitted to " + data + ", 95 % interval [" + num(e.lower) + ", " + num(e.upper) + "]";
    case EstimateStatus::at_bound:
      return "fitted to " + data + ", at its physical bound (no interval)" + why;
    case EstimateStatus::fixed_by_user:
      return "fixed (--fix)" + why;
    case EstimateStatus::fixed_given:
      return "given" + why;
    case EstimateStatus::fixed_unidentifiable:
      return "held, not identified by the data" + why;
    case EstimateStatus::not_applicable:
      return "not applicable (the data have no mixtures; xi = 1 at psi_a = 0)" + why;
  }
  return "?";
}

}  // namespace detail

/// The material of the card: the fit's constants and the given material, checked. Throws
/// input_error naming the option (--psi-a, --nu, --e0) of a value out of range, or the fit file
/// when it cannot give G at psi_a or its rows have several particle densities.
inline UmatMaterial card_material(const FitFile& fit, const CardMaterial& m) {
  fit.require_structure("--psi-a", m.psi_a);
  UmatMaterial u;
  u.parameters = fit.model();
  u.mixture.psi_a = m.psi_a;
  u.nu = m.nu;
  u.e0 = m.e0;
  u.rule = m.rule;
  const auto density = [&](const std::optional<double>& of_fit, const char* name) {
    if (!of_fit) {
      throw input_error(fit.source, std::string("the rows of ") + fit.input +
                                        " have more than one " + name +
                                        ": a card holds one material (fit the rows of one)");
    }
    return *of_fit;
  };
  u.mixture.rho_f = density(fit.rho_f, "rho_f");
  u.mixture.rho_a = density(fit.rho_a, "rho_a");
  if (!(m.psi_a >= 0.0 && m.psi_a < 1.0)) {
    throw input_error("--psi-a", io::format_significant(m.psi_a, 6) + " is out of range [0, 1)");
  }
  if (!(m.nu > -1.0 && m.nu < 0.5)) {
    throw input_error("--nu", io::format_significant(m.nu, 6) + " is out of range (-1, 0.5)");
  }
  if (!(m.e0 > 0.0) || !std::isfinite(m.e0)) {
    throw input_error("--e0", io::format_significant(m.e0, 6) + " is out of range (> 0)");
  }
  const Diagnostic d = check_umat_material(u);
  if (!d.ok()) throw input_error(fit.source, "the card's material: " + d.message());
  // The initial state: matrix-sustained at e0 (phi_a < phi_tilde) for the fit's constants.
  const double phi_a =
      coarse_volume_fraction(u.e0, u.mixture.psi_a, u.mixture.rho_f, u.mixture.rho_a);
  if (!(phi_a < u.parameters.phi_tilde)) {
    throw input_error("--e0",
                      io::format_significant(u.e0, 6) + " with --psi-a " +
                          io::format_significant(m.psi_a, 6) +
                          " gives phi_a = " + io::format_significant(phi_a, 4) +
                          " >= phi_tilde = " + io::format_significant(u.parameters.phi_tilde, 4) +
                          " of the fit: not matrix-sustained (allowed: phi_a < phi_tilde)");
  }
  return u;
}

/// The card of the fit for libgapstiff_umat (see the file comment): 12 constants, a heading and
/// one comment per constant. Throws input_error as card_material does.
inline io::UserMaterialCard umat_card(const FitFile& fit, const CardMaterial& m) {
  const UmatMaterial u = card_material(fit, m);
  io::UserMaterialCard card;
  const auto props = umat_props(u);
  card.constants.assign(props.begin(), props.end());
  // The implicit rules' consistent tangent is not symmetric for a finite increment.
  card.unsymmetric = u.rule != Integration::forward_euler;
  const std::string data = fit.input.substr(fit.input.find_last_of('/') + 1);
  const auto num = [](double x) { return io::format_significant(x, 6); };
  card.comments.push_back("gapstiff UMAT (libgapstiff_umat, gapstiff_umat.h): " +
                          std::to_string(props.size()) + " PROPS of the " + fit.stage + " fit of " +
                          data + " (" + std::to_string(fit.rows) + " rows)");
  card.comments.emplace_back("stresses in Pa; STATEV: give *DEPVAR 5 (e, phi_a, eps_v, G, p')");
  const std::string sources[umat_props_count] = {
      detail::constant_source(fit.parameters[ln_A], data) +
          " (SI, dimensionless; Table 2's MPa/kPa: " + num(u.parameters.A / A_printed_to_SI) + ")",
      detail::constant_source(fit.parameters[alpha_index], data),
      detail::constant_source(fit.parameters[n_index], data),
      detail::constant_source(fit.parameters[eta_index], data),
      detail::constant_source(fit.parameters[phi_tilde_index], data),
      "from the option --psi-a",
      "the particle density of every row of " + data + " (kg/m^3)",
      "the particle density of every row of " + data + " (kg/m^3)",
      "from the option --nu",
      "from the option --e0 (the void ratio at zero strain)",
      "the fit's reference stress (Pa)",
      "from the option " + m.rule_source + ": " + to_string(u.rule) +
          " (0 forward Euler, 1 midpoint, 2 backward Euler)"};
  for (std::size_t k = 0; k < umat_props_count; ++k) {
    card.comments.push_back("PROPS(" + std::to_string(k + 1) + ") " +
                            std::string(umat_props_names[k]) + " = " + num(props[k]) + ": " +
                            sources[k]);
  }
  return card;
}

}  // namespace gapstiff::calibration
