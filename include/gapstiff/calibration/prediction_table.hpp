/// @file
/// The states of a CSV or of the command line evaluated with a fit file's constants and G's
/// intervals (prediction.hpp): the states' preset is the fit (its constants, its densities where
/// the fit has one each), the intervals as a table with units or as CSV columns appended to
/// io::evaluation_csv's. Needs no Ceres (gapstiff-evaluate --fit).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/fit_file.hpp"
#include "gapstiff/calibration/prediction.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/state_table.hpp"
#include "gapstiff/presets.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// A fit's constants as a preset named "fit": the same Parameters the fit file holds, so the
/// states are evaluated exactly as with these constants given one by one; the particle
/// densities of the fit where it has one each, else `fallback`'s.
inline Preset preset_of_fit(const FitFile& fit, const Preset& fallback) {
  const Parameters<double> p = fit.model();
  return Preset{"fit",
                "a gapstiff fit file",
                p,
                p.A / A_printed_to_SI,
                fit.rho_f.value_or(fallback.rho_f),
                fit.rho_a.value_or(fallback.rho_a)};
}

/// Refuses states the fit cannot speak for: a row of another preset (a 'preset' column) and a
/// state with coarse fraction when the fit has no eta and phi_tilde.
inline void check_states_for_fit(const FitFile& fit, const Preset& fit_preset,
                                 const std::vector<io::StateRow>& rows) {
  for (const io::StateRow& r : rows) {
    if (r.preset != &fit_preset) {
      throw input_error("--fit", "state '" + r.label + "' names preset '" +
                                     std::string(r.preset->key) +
                                     "': with --fit every state takes the fit's constants "
                                     "(drop the states' 'preset' column)");
    }
    fit.require_structure("state '" + r.label + "'", r.mixture.psi_a);
  }
}

/// G and its intervals at every state.
inline std::vector<ShearModulusInterval<double>> intervals_at(
    const FitFile& fit, const std::vector<io::StateRow>& rows) {
  const FitUncertainty u = fit.uncertainty();
  std::vector<ShearModulusInterval<double>> out;
  out.reserve(rows.size());
  for (const io::StateRow& r : rows) out.push_back(shear_modulus_interval(u, r.mixture, r.state));
  return out;
}

/// The fit's summary and its notes (constants not estimated with an interval), as comment lines.
inline std::string fit_header(const FitFile& fit) {
  std::string s = "# fit: " + fit.source + " (" + fit.stage + " fit of " + fit.input + ", " +
                  std::to_string(fit.rows) + " rows; residual sd of ln G " +
                  io::format_or_dash(std::sqrt(fit.residual_variance), 4) + " with " +
                  std::to_string(fit.residual_dof) + " degrees of freedom)\n";
  for (const std::string& n : fit.notes()) s += "# " + n + "\n";
  return s;
}

/// The intervals as a table with units, one line per state.
inline std::string interval_table(const std::vector<io::StateRow>& rows,
                                  const std::vector<ShearModulusInterval<double>>& iv,
                                  double confidence) {
  const std::string pc = io::format_significant(100.0 * confidence, 3) + " %";
  std::string s = io::pad_right("state", 22) + " " + io::pad_left("G", 10) + " " +
                  io::pad_left(pc + " confidence", 23) + " " +
                  io::pad_left(pc + " prediction", 23) + "\n" + io::pad_right("", 22) + " " +
                  io::pad_left("[MPa]", 10) + " " + io::pad_left("[MPa]", 23) + " " +
                  io::pad_left("[MPa]", 23) + "\n";
  auto range = [](double lo, double hi) {
    return io::format_fixed(lo / units::MPa, 2) + " .. " + io::format_fixed(hi / units::MPa, 2);
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s += io::pad_right(rows[i].label, 22) + " " +
         io::pad_left(io::format_fixed(iv[i].G / units::MPa, 2), 10) + " " +
         io::pad_left(range(iv[i].confidence_lower, iv[i].confidence_upper), 23) + " " +
         io::pad_left(range(iv[i].prediction_lower, iv[i].prediction_upper), 23) + "\n";
  }
  return s;
}

/// The names of the interval columns interval_csv appends.
inline constexpr const char* interval_column_names[] = {"G_ci_lower_Pa", "G_ci_upper_Pa",
                                                        "G_pi_lower_Pa", "G_pi_upper_Pa"};

/// io::evaluation_csv's header and rows with the interval columns appended.
inline std::string interval_csv(const std::vector<io::StateRow>& rows,
                                const std::vector<Evaluation>& ev,
                                const std::vector<ShearModulusInterval<double>>& iv) {
  // One row at a time: a label may hold a quoted line break.
  auto without_header = [](const std::string& csv) { return csv.substr(csv.find('\n') + 1); };
  const std::string header = io::evaluation_csv({}, {});
  std::string out = header.substr(0, header.size() - 1);
  for (const char* name : interval_column_names) out += std::string(",") + name;
  out += '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string row = without_header(io::evaluation_csv({rows[i]}, {ev[i]}));
    out += row.substr(0, row.size() - 1);
    const ShearModulusInterval<double>& r = iv[i];
    for (const double x :
         {r.confidence_lower, r.confidence_upper, r.prediction_lower, r.prediction_upper}) {
      out += ',' + io::format_significant(x, 17);
    }
    out += '\n';
  }
  return out;
}

}  // namespace gapstiff::calibration
