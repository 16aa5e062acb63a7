/// @file
/// A table of soil states and their small-strain shear moduli (Eqs. 12 + 17): the rows of a CSV
/// of states (the `state_fields` of columns.hpp; a gapstiff-dem-series file is read as it is),
/// each with the constants of its preset and the overrides given, the model evaluated at every
/// row, and the result as a fixed-width table or as a CSV (`evaluation_columns`).
#pragma once

#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapstiff/diagnostic.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/columns.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/header.hpp"
#include "gapstiff/io/named_preset.hpp"
#include "gapstiff/io/read_file.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/presets.hpp"
#include "gapstiff/structure.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::io {

/// Constants and mixture properties given in place of a preset's (command-line options).
struct ParameterOverrides {
  std::optional<double> A, A_printed, alpha, n, eta, phi_tilde, rho_f, rho_a, e_max_a;
};

/// The preset's constants with the overrides applied (A in SI wins over A_printed).
inline Parameters<double> with_overrides(const Preset& preset, const ParameterOverrides& o) {
  Parameters<double> p = preset.parameters;
  if (o.A_printed) p.A = *o.A_printed * A_printed_to_SI;
  if (o.A) p.A = *o.A;
  if (o.alpha) p.alpha = *o.alpha;
  if (o.n) p.n = *o.n;
  if (o.eta) p.eta = *o.eta;
  if (o.phi_tilde) p.phi_tilde = *o.phi_tilde;
  return p;
}

/// One state with everything the model needs.
struct StateRow {
  std::string label;
  const Preset* preset;
  Parameters<double> parameters;
  Mixture mixture;
  State<double> state;
};

/// A state from its values: the preset's constants with the overrides, the mixture's densities
/// from the overrides or else the preset.
inline StateRow make_state_row(std::string label, const Preset& preset, const ParameterOverrides& o,
                               double e, double psi_a, double sigma3, double mu_sigma) {
  return StateRow{
      std::move(label), &preset, with_overrides(preset, o),
      Mixture{psi_a, o.rho_f.value_or(preset.rho_f), o.rho_a.value_or(preset.rho_a), o.e_max_a},
      State<double>{e, sigma3, mu_sigma}};
}

namespace detail {

/// The state fields by their place in io::state_fields.
enum StateField : std::size_t {
  state_e,
  state_psi_a,
  state_sigma3,
  state_label,
  state_preset,
  state_mu_sigma,
  state_rho_f,
  state_rho_a,
  state_e_max_a,
  state_field_count
};
static_assert(std::size(state_fields) == state_field_count &&
                  state_fields[state_sigma3].name == "sigma3" &&
                  state_fields[state_e_max_a].name == "e_max_a",
              "StateField follows io::state_fields");

inline Schema state_schema() {
  return Schema{std::data(state_fields), std::size(state_fields), std::data(dem_series_columns),
                std::size(dem_series_columns), "a gapstiff-dem-series file"};
}

}  // namespace detail

/// The states of a CSV text (`source` names it in messages), each with its row's preset (column
/// `preset`) or `default_preset`; columns rho_f, rho_a, e_max_a win over the overrides. Throws
/// input_error naming file, line and column for a bad cell or an unknown column, and naming the
/// line for a state the model refuses.
inline std::vector<StateRow> parse_state_table(std::string_view text, const std::string& source,
                                               const Preset& default_preset,
                                               const ParameterOverrides& o) {
  using namespace detail;
  const CsvTable t = parse_csv(text, source);
  const Schema schema = state_schema();
  const BoundHeader b = bind_header(t, schema);
  require_fields(t, schema, b);
  auto cell = [&](const CsvRecord& r, std::size_t field) -> const CsvCell& {
    return r.cells[*b.column_of_field[field]];
  };
  auto number = [&](const CsvRecord& r, std::size_t field) {
    const std::size_t c = *b.column_of_field[field];
    return parse_number(r.cells[c], source, t.header.cells[c].text) * b.to_si[c];
  };
  std::vector<StateRow> rows;
  rows.reserve(t.rows.size());
  for (const CsvRecord& r : t.rows) {
    const Preset& preset = b.has(state_preset) ? find_preset(cell(r, state_preset).text, source,
                                                             r.line(), cell(r, state_preset).column)
                                               : default_preset;
    const double psi_a = number(r, state_psi_a);
    StateRow row = make_state_row({}, preset, o, 0.0, psi_a, 0.0, 1.0);
    if (b.has(state_rho_f)) row.mixture.rho_f = number(r, state_rho_f);
    if (b.has(state_rho_a)) row.mixture.rho_a = number(r, state_rho_a);
    if (b.has(state_e_max_a)) row.mixture.e_max_a = number(r, state_e_max_a);
    if (b.has(state_mu_sigma)) row.state.mu_sigma = number(r, state_mu_sigma);
    row.state.e = number(r, state_e);
    row.state.sigma3 = number(r, state_sigma3);
    row.label =
        b.has(state_label) ? cell(r, state_label).text : "row " + std::to_string(rows.size() + 1);
    const Diagnostic d = check_inputs(row.parameters, row.mixture, row.state);
    if (!d.ok()) throw input_error(source, r.line(), 0, d.message());
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The states of a CSV file (see parse_state_table).
inline std::vector<StateRow> read_state_table(const std::string& path, const Preset& default_preset,
                                              const ParameterOverrides& o) {
  return parse_state_table(read_file(path), path, default_preset, o);
}

/// The model at every state (Eqs. 12 + 17); throws invalid_state for a state it refuses.
inline std::vector<Evaluation> evaluate_rows(const std::vector<StateRow>& rows) {
  std::vector<Evaluation> out;
  out.reserve(rows.size());
  for (const StateRow& r : rows) out.push_back(evaluate(r.parameters, r.mixture, r.state));
  return out;
}

/// The states and their moduli as a fixed-width table with units (kPa, MPa).
inline std::string evaluation_table(const std::vector<StateRow>& rows,
                                    const std::vector<Evaluation>& ev) {
  auto line = [](const std::string& a, const std::string& b, const std::string* cells,
                 const std::string& last) {
    const std::size_t widths[8] = {7, 9, 7, 7, 7, 10, 7, 10};
    std::string s = pad_right(a, 22) + " " + pad_right(b, 15);
    for (std::size_t k = 0; k < 8; ++k) s += " " + pad_left(cells[k], widths[k]);
    return s + last + "\n";
  };
  const std::string names[8] = {"psi_a", "sigma3", "e", "e_m", "phi_a", "G_m", "xi", "G"};
  const std::string unit_names[8] = {"[-]", "[kPa]", "[-]", "[-]", "[-]", "[MPa]", "[-]", "[MPa]"};
  std::string s = line("state", "preset", names, "  structure");
  s += line("", "", unit_names, "");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Evaluation& r = ev[i];
    const std::string cells[8] = {format_fixed(r.psi_a, 4), format_fixed(r.sigma3 / units::kPa, 1),
                                  format_fixed(r.e, 4),     format_fixed(r.e_m, 4),
                                  format_fixed(r.phi_a, 4), format_fixed(r.G_m / units::MPa, 2),
                                  format_fixed(r.xi, 4),    format_fixed(r.G / units::MPa, 2)};
    s += line(rows[i].label, std::string(rows[i].preset->key.substr(0, 15)), cells,
              std::string("  ") + to_string(r.regime));
  }
  return s;
}

/// The states and their moduli as CSV (evaluation_columns; SI units, 17 significant digits).
inline std::string evaluation_csv(const std::vector<StateRow>& rows,
                                  const std::vector<Evaluation>& ev) {
  std::string s;
  for (const Column& c : evaluation_columns) {
    if (!s.empty()) s += ',';
    s += c.name;
  }
  s += '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Evaluation& r = ev[i];
    s += csv_field(rows[i].label) + ',' + csv_field(rows[i].preset->key);
    for (const double x : {r.psi_a, r.sigma3, r.e, r.e_m, r.phi_a, r.G_m, r.xi, r.G}) {
      s += ',' + format_significant(x, 17);
    }
    s += ',' + std::string(to_string(r.regime)) + '\n';
  }
  return s;
}

}  // namespace gapstiff::io
