/// @file
/// Calibration data: one `Measurement` per test (resonant column, bender element, DEM probe), a
/// `Dataset` of them, and their reader: the project's CSV reader (io/csv.hpp) bound to the lab
/// columns of the schema (io/columns.hpp, `lab_fields`):
/// - required: `e`; `psi_a` (coarse mass fraction) or `phi_a` (coarse volume fraction; when a
///   file has both, psi_a is read and phi_a is not); a confining stress `sigma3_Pa` |
///   `sigma3_kPa` | `sigma3_MPa` (also as `sigma_<unit>`, or `p_<unit>` for the mean effective
///   stress of an isotropic test); a modulus `G_Pa` | `G_MPa` | `G_GPa` (also `Gmax_<unit>`,
///   `G0_<unit>`) or a shear-wave velocity `Vs_mps` | `Vs_m_per_s` (the unit is part of the
///   name); two columns for one quantity are refused as ambiguous;
/// - a velocity gives G = rho Vs^2 with the bulk density column `rho` (kg/m^3), or, without one,
///   for dry specimens, with rho_d = rho_s / (1 + e), rho_s the particle density of the solids
///   from `rho_f` (and `rho_a` for mixtures), as columns or options; none of them is an error;
/// - optional: `rho_f`, `rho_a` (particle densities, kg/m^3), `mu_sigma` (matrix stress ratio,
///   Eq. 12; default 1), `e_max_a` (loosest void ratio of the aggregates, flags phi_hat),
///   `e_min_a` (densest void ratio of the aggregates, gives phi_tilde = 1/(1 + e_min_a); the same
///   on every row), `group` (free text, e.g. a test series), or any column named by
///   ReadOptions::group_by (e.g. `material`) as the group;
/// - a gapstiff-dem-series file is read as it is: its model inputs (e, psi_a, sigma3_kPa, G_MPa,
///   mu_sigma) are read, its other columns are known and not read; any other column is refused.
/// Every defect is reported by throwing `gapstiff::input_error` (errors.hpp), whose one-line
/// message names the file, the line, the column and the reason:
/// `data.csv:7:3: error: column 'G_MPa': not a number: "abc"`.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/columns.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/header.hpp"
#include "gapstiff/io/read_file.hpp"
#include "gapstiff/phase.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// One test, in SI.
struct Measurement {
  double e = 0.0;         ///< overall void ratio
  double psi_a = 0.0;     ///< coarse mass fraction (converted from phi_a when that was given)
  double sigma3 = 0.0;    ///< overall effective confining stress, Pa
  double G = 0.0;         ///< measured small-strain shear modulus, Pa
  double mu_sigma = 1.0;  ///< sigma3_m / sigma3 (Eq. 12)
  double rho_f = units::quartz_density;  ///< kg/m^3
  double rho_a = units::quartz_density;  ///< kg/m^3
  std::optional<double> e_max_a{};
  std::string group{};
  std::size_t line = 0;  ///< line in the source file (1-based), 0 when built in memory

  /// Matrix void ratio, Eq. (3).
  [[nodiscard]] double e_m() const { return matrix_void_ratio(e, psi_a, rho_f, rho_a); }
  /// Coarse volume fraction, Eq. (2).
  [[nodiscard]] double phi_a() const { return coarse_volume_fraction(e, psi_a, rho_f, rho_a); }
  /// True for a row of the pure matrix (no coarse fraction).
  [[nodiscard]] bool is_matrix() const { return psi_a == 0.0; }
};

struct Dataset {
  std::string source = "<memory>";  ///< file name, for messages
  std::vector<Measurement> rows;
  std::optional<double> e_min_a{};   ///< from the e_min_a column (phi_tilde = 1/(1 + e_min_a))
  std::vector<std::string> columns;  ///< what each column read gives: "sigma_kPa -> sigma3 (kPa)"
  std::string modulus_from{};        ///< how G was obtained: the column, or Vs and which density
  std::vector<std::string> warnings;

  [[nodiscard]] std::size_t matrix_rows() const {
    return static_cast<std::size_t>(std::count_if(
        rows.begin(), rows.end(), [](const Measurement& m) { return m.is_matrix(); }));
  }
};

/// Defaults for what a file may leave out.
struct ReadOptions {
  std::optional<double> rho_f{};  ///< used when the file has no rho_f column
  std::optional<double> rho_a{};  ///< used when the file has no rho_a column
  /// When not empty: read only these columns (by header name) and ignore the others. Each
  /// listed column must exist and be one of the lab columns.
  std::vector<std::string> only_columns{};
  /// When not empty: the column whose text is each row's group (any name, e.g. "material"); a
  /// `group` column beside it is then not read.
  std::string group_by{};
};

namespace detail {

/// The lab fields by their place in io::lab_fields.
enum LabField : std::size_t {
  lab_e,
  lab_psi_a,
  lab_phi_a,
  lab_sigma3,
  lab_G,
  lab_Vs,
  lab_rho,
  lab_rho_f,
  lab_rho_a,
  lab_mu_sigma,
  lab_e_max_a,
  lab_e_min_a,
  lab_group,
  lab_field_count
};
static_assert(std::size(io::lab_fields) == lab_field_count && io::lab_fields[lab_e].name == "e" &&
                  io::lab_fields[lab_phi_a].name == "phi_a" && io::lab_fields[lab_G].name == "G" &&
                  io::lab_fields[lab_Vs].name == "Vs" && io::lab_fields[lab_rho].name == "rho" &&
                  io::lab_fields[lab_group].name == "group",
              "LabField follows io::lab_fields");

/// The lab columns, and a gapstiff-dem-series file's other columns, known and not read.
inline io::Schema lab_schema() {
  return io::Schema{std::data(io::lab_fields), std::size(io::lab_fields),
                    std::data(io::dem_series_columns), std::size(io::dem_series_columns),
                    "a gapstiff-dem-series file"};
}

/// The lower limit of each numeric lab field and its range as a message states it.
struct Range {
  bool zero_allowed;  ///< [0, upper) instead of (0, upper)
  bool below_one;     ///< upper limit 1 (fractions), else none
  const char* text;
};

inline Range range_of(std::size_t field) {
  switch (field) {
    case lab_psi_a:
      return {true, true, "0 <= psi_a < 1"};
    case lab_phi_a:
      return {true, true, "0 <= phi_a < 1"};
    case lab_e:
      return {false, false, "e > 0"};
    case lab_sigma3:
      return {false, false, "sigma3 > 0"};
    case lab_G:
      return {false, false, "G > 0"};
    case lab_Vs:
      return {false, false, "Vs > 0, m/s"};
    case lab_rho:
      return {false, false, "rho > 0, kg/m3"};
    case lab_rho_f:
      return {false, false, "rho_f > 0, kg/m3"};
    case lab_rho_a:
      return {false, false, "rho_a > 0, kg/m3"};
    case lab_mu_sigma:
      return {false, false, "mu_sigma > 0"};
    case lab_e_max_a:
      return {false, false, "e_max_a > 0"};
    default:
      return {false, false, "e_min_a > 0"};
  }
}

/// The value of a numeric cell in SI, checked against its field's range.
inline double lab_value(const io::CsvTable& t, const io::CsvCell& cell, std::size_t field,
                        std::string_view column_name, double to_si) {
  const double v = io::parse_number(cell, t.source, column_name) * to_si;
  const Range r = range_of(field);
  const bool ok = (r.zero_allowed ? v >= 0.0 : v > 0.0) && (!r.below_one || v < 1.0);
  if (!ok) {
    throw input_error(t.source, cell.line, cell.column,
                      "column '" + std::string(column_name) + "': value " + cell.text +
                          " out of range (" + r.text + ")");
  }
  return v;
}

/// The warnings a file's columns give: densities assumed where they matter (a coarse fraction
/// to convert or a matrix void ratio to compute), columns not read.
inline std::vector<std::string> column_warnings(const io::BoundHeader& b,
                                                const ReadOptions& options, bool coarse_fraction) {
  std::vector<std::string> w;
  if (coarse_fraction &&
      ((!b.has(lab_rho_f) && !options.rho_f) || (!b.has(lab_rho_a) && !options.rho_a))) {
    w.push_back("particle densities not given (no rho_f/rho_a column or option): assumed " +
                std::to_string(static_cast<int>(units::quartz_density)) +
                " kg/m3 for the missing ones; only their ratio matters, through psi_a <-> phi_a "
                "and e_m");
  }
  if (b.not_selected > 0) {
    w.push_back(std::to_string(b.not_selected) + " column(s) not selected and ignored");
  }
  const bool phi_not_read =
      std::find(b.superseded.begin(), b.superseded.end(), lab_phi_a) != b.superseded.end();
  if (b.others_not_read > 0) {
    // A gapstiff-dem-series file: its phi_a is one of the columns it has beside the inputs.
    w.push_back(std::to_string(b.others_not_read + (phi_not_read ? 1 : 0)) +
                " column(s) of a gapstiff-dem-series file not read (its model inputs: e, psi_a, "
                "sigma3_kPa, G_MPa, mu_sigma)");
  } else if (phi_not_read) {
    w.emplace_back(
        "both psi_a and phi_a are given: psi_a is read and phi_a is not (Eq. 2 gives phi_a "
        "from e, psi_a and the densities)");
  }
  return w;
}

/// Takes the column named by `group_by` out of `t` (and a `group` column beside it, which is then
/// not read): returns each row's group text, and the column's name in the mapping. Throws
/// input_error for a column that is not there or an empty group cell.
inline std::vector<std::string> take_group_column(io::CsvTable& t, const std::string& group_by,
                                                  std::vector<std::string>& warnings) {
  const std::optional<std::size_t> c = t.column(group_by);
  if (!c) {
    std::string names;
    for (const std::string_view n : t.names())
      names += (names.empty() ? "" : ", ") + std::string(n);
    throw input_error(
        t.source, t.header.line(), t.header_end_column(),
        "the group column '" + group_by + "' is not in the header (its columns: " + names + ")");
  }
  std::vector<std::size_t> drop{*c};
  if (group_by != "group") {
    if (const auto g = t.column("group")) {
      drop.push_back(*g);
      warnings.push_back("column 'group' not read: the groups are the column '" + group_by + "'");
    }
  }
  std::sort(drop.rbegin(), drop.rend());
  std::vector<std::string> groups;
  groups.reserve(t.rows.size());
  for (io::CsvRecord& rec : t.rows) {
    const io::CsvCell& cell = rec.cells[*c];
    if (cell.text.empty()) {
      throw input_error(t.source, cell.line, cell.column,
                        "column '" + group_by + "': empty cell (every row needs a group)");
    }
    groups.push_back(cell.text);
    for (const std::size_t k : drop) rec.cells.erase(rec.cells.begin() + static_cast<long>(k));
  }
  for (const std::size_t k : drop)
    t.header.cells.erase(t.header.cells.begin() + static_cast<long>(k));
  return groups;
}

/// The bulk density limits (kg/m3): a value outside is a unit slip (g/cm3) or a typing error.
inline constexpr double bulk_density_min = 500.0;
inline constexpr double bulk_density_max = 5000.0;

/// G = rho Vs^2 for the rows of a file that gives Vs: with the row's bulk density, or else the
/// dry density rho_s / (1 + e) of its solids (rho_s from psi_a, rho_f and rho_a). Returns how G
/// was obtained, for the report; throws input_error when the densities it needs are not given.
inline std::string moduli_from_velocity(std::vector<Measurement>& rows,
                                        const std::vector<double>& velocity,
                                        const std::vector<double>& bulk, const io::CsvTable& t,
                                        const io::BoundHeader& b, const ReadOptions& options) {
  const std::string vs_name = t.header.cells[*b.column_of_field[lab_Vs]].text;
  if (b.has(lab_rho)) {
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i].G = bulk[i] * velocity[i] * velocity[i];
    return "G = rho Vs^2 from '" + vs_name + "' and the bulk density column 'rho'";
  }
  const bool has_rho_f = b.has(lab_rho_f) || options.rho_f;
  const bool has_rho_a = b.has(lab_rho_a) || options.rho_a;
  const bool coarse =
      std::any_of(rows.begin(), rows.end(), [](const Measurement& m) { return !m.is_matrix(); });
  if (!has_rho_f || (coarse && !has_rho_a)) {
    throw input_error(t.source, t.header.line(), t.header_end_column(),
                      "column '" + vs_name +
                          "' needs a density for G = rho Vs^2: add a bulk density column 'rho' "
                          "(kg/m3), or, for dry specimens, give the particle density rho_f" +
                          (coarse ? std::string(" and rho_a") : std::string()) +
                          " (columns or --rho-f/--rho-a) for rho_d = rho_s / (1 + e)");
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Measurement& m = rows[i];
    const double rho_s = 1.0 / (m.psi_a / m.rho_a + (1.0 - m.psi_a) / m.rho_f);
    const double rho_d = rho_s / (1.0 + m.e);
    m.G = rho_d * velocity[i] * velocity[i];
  }
  const std::string from = b.has(lab_rho_f) ? "the rho_f column" : "--rho-f";
  return "G = rho_d Vs^2 from '" + vs_name +
         "' with the dry density rho_d = rho_s / (1 + e) (dry specimens; particle density from " +
         from + (coarse ? std::string(" and rho_a") : std::string()) + ")";
}

}  // namespace detail

/// The measurements of a table (a CSV file's, or one made in memory by io::make_table) with the
/// lab columns (see the file comment); its source names it in messages.
inline Dataset read_table(const io::CsvTable& table, const ReadOptions& options = {}) {
  using namespace detail;
  std::optional<io::CsvTable> without_groups;  // a copy only when a group column is taken out
  Dataset d;
  std::vector<std::string> groups;
  if (!options.group_by.empty()) {
    without_groups = table;
    groups = take_group_column(*without_groups, options.group_by, d.warnings);
  }
  const io::CsvTable& t = without_groups ? *without_groups : table;
  const std::string& file = t.source;
  d.source = file;
  const io::Schema schema = lab_schema();
  const io::BoundHeader b = io::bind_header(t, schema, options.only_columns);
  io::require_fields(t, schema, b);
  if (!b.has(lab_psi_a) && !b.has(lab_phi_a)) {
    throw input_error(file, t.header.line(), t.header_end_column(),
                      "missing required column 'psi_a' or 'phi_a'");
  }
  if (b.has(lab_G) == b.has(lab_Vs)) {
    const std::string both =
        b.has(lab_G) ? "ambiguous: both '" + t.header.cells[*b.column_of_field[lab_G]].text +
                           "' and '" + t.header.cells[*b.column_of_field[lab_Vs]].text +
                           "' give the modulus; keep one, or choose one with a column selection"
                     : std::string(
                           "missing required column 'G_<unit>' (G_Pa, G_MPa or G_GPa; "
                           "also Gmax_<unit>, G0_<unit>) or 'Vs_<unit>' (Vs_mps or "
                           "Vs_m_per_s)");
    throw input_error(file, t.header.line(), t.header_end_column(), both);
  }
  if (b.has(lab_rho) && !b.has(lab_Vs)) {
    throw input_error(file, t.header.line(), t.header.cells[*b.column_of_field[lab_rho]].column,
                      "column 'rho' (bulk density) is read with a velocity column Vs_<unit> "
                      "only; remove it, or give Vs instead of G");
  }
  d.columns = io::column_mapping(t, schema, b);
  if (!options.group_by.empty())
    d.columns.insert(d.columns.begin(), options.group_by + " -> group");
  const double default_rho_f = options.rho_f.value_or(units::quartz_density);
  const double default_rho_a = options.rho_a.value_or(units::quartz_density);
  const io::CsvCell* e_min_cell = nullptr;
  std::vector<double> velocity;
  std::vector<double> bulk;
  d.rows.reserve(t.rows.size());
  for (const io::CsvRecord& rec : t.rows) {
    Measurement m;
    m.line = rec.line();
    m.rho_f = default_rho_f;
    m.rho_a = default_rho_a;
    if (!groups.empty()) m.group = groups[d.rows.size()];
    std::optional<double> phi;
    const io::CsvCell* phi_cell = nullptr;
    const io::CsvCell* e_cell = nullptr;
    for (std::size_t c = 0; c < rec.cells.size(); ++c) {
      const std::size_t field = b.field_of_column[c];
      if (field == io::BoundHeader::not_read) continue;
      const io::CsvCell& cell = rec.cells[c];
      if (field == lab_group) {
        m.group = cell.text;
        continue;
      }
      const double v = lab_value(t, cell, field, t.header.cells[c].text, b.to_si[c]);
      switch (field) {
        case lab_e:
          m.e = v;
          e_cell = &cell;
          break;
        case lab_psi_a:
          m.psi_a = v;
          break;
        case lab_phi_a:
          phi = v;
          phi_cell = &cell;
          break;
        case lab_sigma3:
          m.sigma3 = v;
          break;
        case lab_G:
          m.G = v;
          break;
        case lab_Vs:
          velocity.push_back(v);
          break;
        case lab_rho:
          if (v < bulk_density_min || v > bulk_density_max) {
            throw input_error(file, cell.line, cell.column,
                              "column 'rho': value " + cell.text +
                                  " out of range (a bulk density in kg/m3, " +
                                  io::format_significant(bulk_density_min, 4) + " to " +
                                  io::format_significant(bulk_density_max, 4) + ")");
          }
          bulk.push_back(v);
          break;
        case lab_rho_f:
          m.rho_f = v;
          break;
        case lab_rho_a:
          m.rho_a = v;
          break;
        case lab_mu_sigma:
          m.mu_sigma = v;
          break;
        case lab_e_max_a:
          m.e_max_a = v;
          break;
        default:  // lab_e_min_a
          if (d.e_min_a && *d.e_min_a != v) {
            throw input_error(file, cell.line, cell.column,
                              "column 'e_min_a': " + cell.text + " differs from " +
                                  e_min_cell->text + " on line " +
                                  std::to_string(e_min_cell->line) +
                                  " (one aggregate, one densest packing: give the same value on "
                                  "every row)");
          }
          d.e_min_a = v;
          e_min_cell = &cell;
          break;
      }
    }
    if (phi) {
      // The solids' aggregate share s = phi_a (1 + e) must be below 1 (Eq. 2).
      if (!(*phi * (1.0 + m.e) < 1.0)) {
        throw input_error(file, phi_cell->line, phi_cell->column,
                          "column 'phi_a': value " + phi_cell->text +
                              " impossible with e = " + e_cell->text + " (need phi_a (1 + e) < 1)");
      }
      m.psi_a = coarse_mass_fraction(*phi, m.e, m.rho_f, m.rho_a);
    }
    d.rows.push_back(std::move(m));
  }
  d.modulus_from = b.has(lab_Vs)
                       ? moduli_from_velocity(d.rows, velocity, bulk, t, b, options)
                       : "the column '" + t.header.cells[*b.column_of_field[lab_G]].text + "'";
  const bool coarse = d.matrix_rows() < d.rows.size();
  std::vector<std::string> w = column_warnings(b, options, coarse);
  d.warnings.insert(d.warnings.end(), w.begin(), w.end());
  return d;
}

/// Parses CSV text (see the file comment for the format). `file` names the source in messages.
inline Dataset parse_csv(std::string_view text, const std::string& file,
                         const ReadOptions& options = {}) {
  return read_table(io::parse_csv(text, file), options);
}

/// Reads a CSV file (see parse_csv); a missing or unreadable file is an input_error too.
inline Dataset read_csv(const std::string& path, const ReadOptions& options = {}) {
  return parse_csv(io::read_file(path), path, options);
}

}  // namespace gapstiff::calibration
