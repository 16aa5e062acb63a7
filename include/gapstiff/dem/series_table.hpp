/// @file
/// The series CSV (gapstiff-dem-series: one row per state) as one column table. The columns, their
/// order, names (the unit is part of the name: _kPa, _MPa, _s) and meanings are the schema's
/// (io::dem_series_columns, the declaration the lab-data readers use too); this table binds to
/// each of them, by name, its kind and how its value is written. The header, every row and the
/// reading of a written file back (for merging the parts of a sharded run) all come from it, so
/// the writer and the readers cannot drift apart.
///
/// Numbers are written with 8 significant digits (std::setprecision(8)), except G_dynamic_MPa
/// (fixed, 6 decimals). Columns that a probe that did not run would fill hold 0 (or, for
/// G_dynamic_MPa, nothing). Files of the earlier layout, without the last six columns (the steps
/// per stage), are read with those fields empty.
///
/// G_MPa is the state's reported G (StateResult::G): the dynamic probe's (Eq. 7, the paper's
/// measurement) when it ran (--probe dynamic or both), else the static probe's triaxial G. The two
/// probes' own values are G_static_MPa and G_dynamic_MPa.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/columns.hpp"
#include "gapstiff/io/csv.hpp"

namespace gapstiff::dem {

/// What one row is made of: the case, the run's parameters and the state.
struct SeriesRowData {
  const CaseSpec& spec;
  std::size_t n_fines = 0;  ///< initial fines of the run
  std::uint64_t seed = 0;
  double mu_prep = 0.0;  ///< of the case's matrix
  double density_scale = 1.0;
  double probe_strain = 0.0;  ///< of the dynamic probe
  const StateResult& state;
  std::size_t state_index = 0;  ///< which of the case's stresses (for the paper's e)
};

/// What a column holds, for reading a file back: free text, an integer, a number, or an integer
/// or a number that may be empty.
enum class ColumnKind { text, integer, real, optional_integer, optional_real };

/// The columns of the earlier layout of the series CSV: all but the last six (the steps per stage).
inline constexpr std::size_t series_columns_before_stage_steps = 46;

struct SeriesColumn {
  const char* name;
  ColumnKind kind;
  void (*write)(std::ostream&, const SeriesRowData&);
};

namespace series_table_detail {

inline const StaticProbeResult& static_of(const StateResult& s) {
  static const StaticProbeResult none{};
  return s.static_result ? *s.static_result : none;
}
inline const ContactStatistics& probe_end_of(const StateResult& s) {
  static const ContactStatistics none{};
  return s.dynamic_result ? s.dynamic_result->end : none;
}

/// How each column of the schema is written, by name.
inline const std::vector<SeriesColumn>& writers() {
  using K = ColumnKind;
  using R = SeriesRowData;
  using O = std::ostream;
  static const std::vector<SeriesColumn> table{
      {"case", K::text, [](O& o, const R& r) { o << r.spec.name; }},
      {"series", K::integer, [](O& o, const R& r) { o << r.spec.series; }},
      {"matrix", K::text, [](O& o, const R& r) { o << r.spec.matrix; }},
      {"aggregate_shape", K::text, [](O& o, const R& r) { o << to_string(r.spec.shape); }},
      {"n_fines_initial", K::integer, [](O& o, const R& r) { o << r.n_fines; }},
      {"seed", K::integer, [](O& o, const R& r) { o << r.seed; }},
      {"mu_prep", K::real, [](O& o, const R& r) { o << r.mu_prep; }},
      {"density_scale", K::real, [](O& o, const R& r) { o << r.density_scale; }},
      {"sigma3_target_kPa", K::real, [](O& o, const R& r) { o << r.state.sigma3_target / 1e3; }},
      {"e", K::real, [](O& o, const R& r) { o << r.state.e; }},
      {"e_m", K::real, [](O& o, const R& r) { o << r.state.e_m; }},
      {"phi_a", K::real, [](O& o, const R& r) { o << r.state.phi_a; }},
      {"psi_a", K::real, [](O& o, const R& r) { o << r.state.psi_a; }},
      {"N_f", K::integer, [](O& o, const R& r) { o << r.state.volumes.n_fines; }},
      {"N_a", K::integer, [](O& o, const R& r) { o << r.state.volumes.n_coarse; }},
      {"sigma3_kPa", K::real, [](O& o, const R& r) { o << r.state.sigma3 / 1e3; }},
      {"p_kPa", K::real, [](O& o, const R& r) { o << r.state.p / 1e3; }},
      {"G_MPa", K::real, [](O& o, const R& r) { o << r.state.G() / 1e6; }},
      {"G_half_strain_MPa", K::real,
       [](O& o, const R& r) {
         const double g =
             r.state.dynamic_result ? r.state.dynamic_result->G_at_half(r.probe_strain) : 0.0;
         o << g / 1e6;
       }},
      {"probe_strain", K::real, [](O& o, const R& r) { o << r.probe_strain; }},
      {"sigma3_m_kPa", K::real, [](O& o, const R& r) { o << r.state.sigma3_m / 1e3; }},
      {"sigma3_a_kPa", K::real, [](O& o, const R& r) { o << r.state.sigma3_a / 1e3; }},
      {"mu_sigma", K::real, [](O& o, const R& r) { o << r.state.mu_sigma; }},
      {"cn_total", K::real, [](O& o, const R& r) { o << r.state.contacts.cn_total; }},
      {"cn_ff", K::real, [](O& o, const R& r) { o << r.state.contacts.cn_ff; }},
      {"cn_fa", K::real, [](O& o, const R& r) { o << r.state.contacts.cn_fa; }},
      {"sliding_percent", K::real,
       [](O& o, const R& r) { o << probe_end_of(r.state).sliding_percent; }},
      {"beta_total", K::real, [](O& o, const R& r) { o << probe_end_of(r.state).beta_total; }},
      {"beta_ff", K::real, [](O& o, const R& r) { o << probe_end_of(r.state).beta_ff; }},
      {"beta_fa", K::real, [](O& o, const R& r) { o << probe_end_of(r.state).beta_fa; }},
      {"unbalanced", K::real, [](O& o, const R& r) { o << r.state.unbalanced; }},
      {"steps", K::integer, [](O& o, const R& r) { o << r.state.steps.to_state(); }},
      {"wall_s", K::real, [](O& o, const R& r) { o << r.state.wall_seconds; }},
      {"paper_psi_a", K::real, [](O& o, const R& r) { o << r.spec.paper_psi_a / 100.0; }},
      {"paper_e", K::real,
       [](O& o, const R& r) {
         o << (r.state_index < r.spec.paper_e.size() ? r.spec.paper_e[r.state_index] : NAN);
       }},
      {"paper_phi_a", K::real, [](O& o, const R& r) { o << r.spec.paper_phi_a / 100.0; }},
      {"paper_N_f", K::integer, [](O& o, const R& r) { o << r.spec.paper_N_f; }},
      {"paper_N_a", K::integer, [](O& o, const R& r) { o << r.spec.paper_N_a; }},
      {"probe", K::text, [](O& o, const R& r) { o << to_string(r.state.probes); }},
      {"G_static_MPa", K::real, [](O& o, const R& r) { o << static_of(r.state).G_triaxial / 1e6; }},
      {"G_static_iso_MPa", K::real, [](O& o, const R& r) { o << static_of(r.state).G_iso / 1e6; }},
      {"K_static_iso_MPa", K::real, [](O& o, const R& r) { o << static_of(r.state).K_iso / 1e6; }},
      {"static_anisotropy", K::real, [](O& o, const R& r) { o << static_of(r.state).anisotropy; }},
      {"G_dynamic_MPa", K::optional_real,
       [](O& o, const R& r) {
         if (r.state.dynamic_result) o << std::to_string(r.state.G_dynamic() / 1e6);
       }},
      {"static_s", K::real, [](O& o, const R& r) { o << static_of(r.state).seconds_total; }},
      {"static_rattlers", K::integer,
       [](O& o, const R& r) {
         const StaticProbeResult& st = static_of(r.state);
         o << st.rattlers_removed + st.cluster_bodies_removed;
       }},
      {"steps_matrix", K::optional_integer, [](O& o, const R& r) { o << r.state.steps.matrix; }},
      {"steps_insertion", K::optional_integer,
       [](O& o, const R& r) { o << r.state.steps.insertion; }},
      {"steps_reequilibration", K::optional_integer,
       [](O& o, const R& r) { o << r.state.steps.reequilibration; }},
      {"steps_servo", K::optional_integer, [](O& o, const R& r) { o << r.state.steps.servo; }},
      {"steps_settle", K::optional_integer, [](O& o, const R& r) { o << r.state.steps.settle; }},
      {"steps_probe", K::optional_integer, [](O& o, const R& r) { o << r.state.steps.probe; }},
  };
  return table;
}

/// The schema's columns in its order, each with its writer; a column of the schema without a
/// writer here, or a writer for no column of it, is a defect of this file (std::logic_error).
inline std::vector<SeriesColumn> bind_to_schema() {
  const std::vector<SeriesColumn>& w = writers();
  std::vector<SeriesColumn> bound;
  for (const io::Column& c : io::dem_series_columns) {
    const auto it =
        std::find_if(w.begin(), w.end(), [&](const SeriesColumn& x) { return c.name == x.name; });
    if (it == w.end())
      throw std::logic_error("series table: no writer for the schema's column '" +
                             std::string(c.name) + "'");
    bound.push_back(*it);
  }
  if (bound.size() != w.size())
    throw std::logic_error("series table: a writer for a column the schema does not declare");
  if (bound.size() <= series_columns_before_stage_steps ||
      std::string(bound[series_columns_before_stage_steps].name) != "steps_matrix")
    throw std::logic_error("series table: the earlier layout does not end before steps_matrix");
  return bound;
}

/// The columns, in the order of the files (the first 38 are the state, the next 8 the probes, the
/// last 6 the steps per stage).
inline const std::vector<SeriesColumn>& columns() {
  static const std::vector<SeriesColumn> table = bind_to_schema();
  return table;
}

/// Whether `field` is a value of the kind (text: anything; integer: an optional sign and digits;
/// real: a whole decimal number, nan or inf included; the optional kinds: also empty).
inline bool holds(ColumnKind kind, const std::string& field) {
  switch (kind) {
    case ColumnKind::text:
      return true;
    case ColumnKind::optional_integer:
      if (field.empty()) return true;
      [[fallthrough]];
    case ColumnKind::integer: {
      std::size_t at = (!field.empty() && (field[0] == '-' || field[0] == '+')) ? 1 : 0;
      if (at == field.size()) return false;
      for (; at < field.size(); ++at)
        if (field[at] < '0' || field[at] > '9') return false;
      return true;
    }
    case ColumnKind::optional_real:
      if (field.empty()) return true;
      [[fallthrough]];
    case ColumnKind::real: {
      double v = 0.0;
      const io::NumberText t = io::read_number(field, v);
      return t == io::NumberText::ok || t == io::NumberText::not_finite;
    }
  }
  return false;
}

}  // namespace series_table_detail

/// The columns of the series CSV, in order.
inline const std::vector<SeriesColumn>& series_columns() { return series_table_detail::columns(); }

/// The position of the column named `name`, or series_columns().size() when there is none.
inline std::size_t series_column_index(const std::string& name) {
  const auto& cols = series_columns();
  for (std::size_t k = 0; k < cols.size(); ++k)
    if (name == cols[k].name) return k;
  return cols.size();
}

/// The header line (no newline).
inline std::string series_header() {
  std::string h;
  for (const auto& c : series_columns()) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

/// One row (no newline).
inline std::string series_row(const SeriesRowData& r) {
  std::ostringstream o;
  o << std::setprecision(8);
  bool first = true;
  for (const auto& c : series_columns()) {
    if (!first) o << ',';
    first = false;
    c.write(o, r);
  }
  return o.str();
}

/// A series CSV as read back: its comment lines (without the newline) and its rows, one field per
/// column, as written.
struct SeriesTable {
  std::vector<std::string> comments;
  std::vector<std::vector<std::string>> rows;
};

/// Reads a series CSV (a part file or a merged one) with the one CSV reader (io/csv.hpp): its
/// comment lines (starting with #) are kept, then this table's header (or the earlier layout's,
/// series_columns_before_stage_steps columns: the missing fields are read as empty), then rows
/// with one field per column, each of its column's kind. Anything else is refused with
/// gapstiff::input_error naming source:line:column.
inline SeriesTable read_series_csv(const std::string& text, const std::string& source) {
  const auto& cols = series_columns();
  SeriesTable t;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t eol = std::min(text.find('\n', at), text.size());
    if (text.compare(at, 1, "#") == 0) t.comments.push_back(text.substr(at, eol - at));
    at = eol + 1;
  }
  const io::CsvTable csv = io::parse_csv(text, source);
  const auto& names = csv.header.cells;
  const std::size_t given = names.size();
  bool same = given == cols.size() || given == series_columns_before_stage_steps;
  for (std::size_t k = 0; same && k < given; ++k) same = names[k].text == cols[k].name;
  if (!same)
    throw input_error(source, csv.header.line(), 1,
                      "the header is not the series table's (" + std::to_string(cols.size()) +
                          " columns from 'case' to '" + cols.back().name + "', or the first " +
                          std::to_string(series_columns_before_stage_steps) + " of them)");
  t.rows.reserve(csv.rows.size());
  for (const io::CsvRecord& row : csv.rows) {
    std::vector<std::string> fields;
    fields.reserve(cols.size());
    for (std::size_t k = 0; k < cols.size(); ++k) {
      if (k >= given) {  // the earlier layout: not recorded
        fields.emplace_back();
        continue;
      }
      const io::CsvCell& cell = row.cells[k];
      if (!series_table_detail::holds(cols[k].kind, cell.text))
        throw input_error(source, cell.line, cell.column,
                          std::string("column '") + cols[k].name + "': '" + cell.text +
                              "' is not " +
                              (cols[k].kind == ColumnKind::integer ? "an integer" : "a number"));
      fields.push_back(cell.text);
    }
    t.rows.push_back(std::move(fields));
  }
  return t;
}

/// A row read back, written again (its fields joined by commas).
inline std::string series_row(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k) line += ',';
    line += fields[k];
  }
  return line;
}

}  // namespace gapstiff::dem
