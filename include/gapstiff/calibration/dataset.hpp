/// @file
/// Calibration data: one `Measurement` per test (resonant column, bender element, DEM probe), a
/// `Dataset` of them, and a strict CSV reader.
///
/// CSV format (RFC 4180 style, comma-separated):
/// - a header row, then one row per measurement; `#` comment lines and blank lines are skipped;
///   CRLF line ends, quoted fields ("a, b" and "" escapes) and a UTF-8 byte-order mark accepted;
/// - required columns: `e`; `psi_a` (coarse mass fraction) or `phi_a` (coarse volume fraction);
///   a confining stress `sigma3_Pa` | `sigma3_kPa` | `sigma3_MPa`; a modulus `G_Pa` | `G_MPa` |
///   `G_GPa` (the unit is part of the name);
/// - optional columns: `rho_f`, `rho_a` (particle densities, kg/m^3), `mu_sigma` (matrix stress
///   ratio, Eq. 12; default 1), `e_max_a` (loosest void ratio of the aggregates, flags phi_hat),
///   `e_min_a` (densest void ratio of the aggregates, gives phi_tilde = 1/(1 + e_min_a); must be
///   the same on every row), `group` (free text, e.g. a test series).
/// Every defect is reported by throwing `gapstiff::input_error` (errors.hpp), whose one-line
/// message names the file, the line, the column and the reason:
/// `data.csv:7:3: error: column 'G_MPa': not a number: "abc"`.
#pragma once

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "gapstiff/errors.hpp"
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
  std::optional<double> e_min_a{};  ///< from the e_min_a column (phi_tilde = 1/(1 + e_min_a))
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
  /// When not empty: read only these columns (by header name) and ignore the others, e.g. the
  /// extra columns of a gapstiff-dem-series CSV. Each listed column must exist.
  std::vector<std::string> only_columns{};
};

namespace detail {

struct Cell {
  std::string text;
  std::size_t line;
  std::size_t column;  ///< 1-based character column where the field starts
  bool quoted;
};
using Record = std::vector<Cell>;

inline std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return std::string(s.substr(first, last - first + 1));
}

/// Splits the text into records. Skips blank lines and lines whose first character (after
/// blanks) is '#'. Quoted fields may contain commas, doubled quotes and line breaks.
inline std::vector<Record> split_records(const std::string& file, std::string_view text) {
  std::vector<Record> records;
  std::size_t i = 0;
  std::size_t line = 1;
  std::size_t line_start = 0;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    i = 3;
    line_start = 3;
  }
  const std::size_t n = text.size();
  while (i < n) {
    // At the start of a line: skip blank and comment lines.
    std::size_t j = i;
    while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
    if (j == n || text[j] == '\n' || (text[j] == '\r' && j + 1 < n && text[j + 1] == '\n') ||
        text[j] == '#') {
      while (j < n && text[j] != '\n') ++j;
      i = j + 1;
      ++line;
      line_start = i;
      continue;
    }
    Record rec;
    bool end_of_record = false;
    while (!end_of_record) {
      Cell cell{{}, line, i - line_start + 1, false};
      std::size_t k = i;
      while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;
      if (k < n && text[k] == '"') {
        cell.quoted = true;
        cell.column = k - line_start + 1;
        const std::size_t open_line = line;
        const std::size_t open_col = cell.column;
        ++k;
        bool closed = false;
        while (k < n) {
          if (text[k] == '"') {
            if (k + 1 < n && text[k + 1] == '"') {
              cell.text.push_back('"');
              k += 2;
              continue;
            }
            closed = true;
            ++k;
            break;
          }
          if (text[k] == '\n') {
            ++line;
            line_start = k + 1;
          }
          cell.text.push_back(text[k]);
          ++k;
        }
        if (!closed) throw input_error(file, open_line, open_col, "unterminated quoted field");
        while (k < n && (text[k] == ' ' || text[k] == '\t')) ++k;
        if (k < n && text[k] == '\r' && k + 1 < n && text[k + 1] == '\n') ++k;
        if (k < n && text[k] != ',' && text[k] != '\n') {
          throw input_error(file, line, k - line_start + 1,
                            "unexpected character after the closing quote of a quoted field");
        }
      } else {
        std::size_t start = i;
        while (k < n && text[k] != ',' && text[k] != '\n') {
          if (text[k] == '"') {
            throw input_error(file, line, k - line_start + 1,
                              "quote inside an unquoted field (quote the whole field)");
          }
          ++k;
        }
        std::size_t stop = k;
        if (stop > start && text[stop - 1] == '\r') --stop;  // CRLF
        cell.text = trim(text.substr(start, stop - start));
        if (cell.text.find('\r') != std::string::npos) {
          throw input_error(file, line, cell.column, "stray carriage return inside a field");
        }
      }
      rec.push_back(std::move(cell));
      if (k >= n || text[k] == '\n') {
        end_of_record = true;
        i = k + 1;
        ++line;
        line_start = i;
      } else {  // comma
        i = k + 1;
      }
    }
    records.push_back(std::move(rec));
  }
  return records;
}

/// What a header name means.
enum class Column {
  e,
  psi_a,
  phi_a,
  sigma3,
  G,
  rho_f,
  rho_a,
  mu_sigma,
  e_max_a,
  e_min_a,
  group,
  ignored
};

inline const char* known_columns() {
  return "e, psi_a or phi_a, sigma3_Pa|sigma3_kPa|sigma3_MPa, G_Pa|G_MPa|G_GPa, and optionally "
         "rho_f, rho_a, mu_sigma, e_max_a, e_min_a, group";
}

inline double parse_number(const std::string& file, const Cell& c, const std::string& name) {
  if (c.text.empty()) {
    throw input_error(file, c.line, c.column, "column '" + name + "': empty cell");
  }
  const char* first = c.text.data();
  const char* last = first + c.text.size();
  if (*first == '+') ++first;  // from_chars refuses a leading '+'
  double v = 0.0;
  const auto res = std::from_chars(first, last, v);
  if (res.ec == std::errc::result_out_of_range) {
    throw input_error(file, c.line, c.column,
                      "column '" + name + "': number out of range: \"" + c.text + "\"");
  }
  if (res.ec != std::errc() || res.ptr != last) {
    throw input_error(file, c.line, c.column,
                      "column '" + name + "': not a number: \"" + c.text + "\"");
  }
  if (!std::isfinite(v)) {
    throw input_error(file, c.line, c.column,
                      "column '" + name + "': not a finite number: \"" + c.text + "\"");
  }
  return v;
}

}  // namespace detail

/// Parses CSV text (see the file comment for the format). `file` names the source in messages.
inline Dataset parse_csv(std::string_view text, const std::string& file,
                         const ReadOptions& options = {}) {
  using detail::Cell;
  using detail::Column;
  if (text.empty() || (text.size() == 3 && static_cast<unsigned char>(text[0]) == 0xEF)) {
    throw input_error(file, 1, 1, "empty file (expected a header row)");
  }
  std::vector<detail::Record> records = detail::split_records(file, text);
  if (records.empty()) {
    throw input_error(file, 1, 1, "no header row (the file has only comments or blank lines)");
  }
  const detail::Record& header = records.front();

  struct Binding {
    Column what;
    double scale;  // to SI
    std::string name;
  };
  std::vector<Binding> columns;
  std::optional<std::size_t> index[11];
  for (std::size_t c = 0; c < header.size(); ++c) {
    const Cell& cell = header[c];
    const std::string& name = cell.text;
    Binding b{Column::group, 1.0, name};
    if (name.empty()) {
      throw input_error(file, cell.line, cell.column, "empty column name in the header");
    } else if (!options.only_columns.empty() &&
               std::find(options.only_columns.begin(), options.only_columns.end(), name) ==
                   options.only_columns.end()) {
      columns.push_back(Binding{Column::ignored, 1.0, name});
      continue;
    } else if (name == "e") {
      b.what = Column::e;
    } else if (name == "psi_a") {
      b.what = Column::psi_a;
    } else if (name == "phi_a") {
      b.what = Column::phi_a;
    } else if (name.rfind("sigma3", 0) == 0) {
      b.what = Column::sigma3;
      if (name == "sigma3_Pa")
        b.scale = units::Pa;
      else if (name == "sigma3_kPa")
        b.scale = units::kPa;
      else if (name == "sigma3_MPa")
        b.scale = units::MPa;
      else if (name == "sigma3")
        throw input_error(file, cell.line, cell.column,
                          "column 'sigma3' has no unit suffix (use sigma3_Pa, sigma3_kPa or "
                          "sigma3_MPa)");
      else
        throw input_error(file, cell.line, cell.column,
                          "column '" + name + "': unknown unit suffix '" +
                              name.substr(std::min<std::size_t>(7, name.size())) +
                              "' (use sigma3_Pa, sigma3_kPa or sigma3_MPa)");
    } else if (name == "G" || name.rfind("G_", 0) == 0) {
      b.what = Column::G;
      if (name == "G_Pa")
        b.scale = units::Pa;
      else if (name == "G_MPa")
        b.scale = units::MPa;
      else if (name == "G_GPa")
        b.scale = units::GPa;
      else if (name == "G")
        throw input_error(file, cell.line, cell.column,
                          "column 'G' has no unit suffix (use G_Pa, G_MPa or G_GPa)");
      else
        throw input_error(file, cell.line, cell.column,
                          "column '" + name + "': unknown unit suffix '" + name.substr(2) +
                              "' (use G_Pa, G_MPa or G_GPa)");
    } else if (name == "rho_f") {
      b.what = Column::rho_f;
    } else if (name == "rho_a") {
      b.what = Column::rho_a;
    } else if (name == "mu_sigma") {
      b.what = Column::mu_sigma;
    } else if (name == "e_max_a") {
      b.what = Column::e_max_a;
    } else if (name == "e_min_a") {
      b.what = Column::e_min_a;
    } else if (name == "group") {
      b.what = Column::group;
    } else {
      std::string reason = "unknown column '" + name + "' (known: " + detail::known_columns() + ")";
      if (header.size() == 1 && name.find(';') != std::string::npos) {
        reason = "the header has no commas; fields must be separated by ',' (found ';')";
      }
      throw input_error(file, cell.line, cell.column, reason);
    }
    auto& slot = index[static_cast<int>(b.what)];
    if (slot) {
      throw input_error(file, cell.line, cell.column,
                        "duplicate column '" + name + "' (already given as '" +
                            columns[*slot].name + "' in column " + std::to_string(*slot + 1) + ")");
    }
    slot = c;
    columns.push_back(b);
  }
  auto has = [&](Column c) { return index[static_cast<int>(c)].has_value(); };
  const std::size_t end_col = header.back().column + header.back().text.size();
  std::size_t ignored = 0;
  for (const std::string& wanted : options.only_columns) {
    const bool found = std::any_of(columns.begin(), columns.end(), [&](const auto& b) {
      return b.name == wanted && b.what != Column::ignored;
    });
    if (!found) {
      throw input_error(
          file, header.front().line, end_col,
          "column '" + wanted + "' (asked for by the column selection) is not in the header");
    }
  }
  for (const auto& b : columns) ignored += b.what == Column::ignored ? 1 : 0;
  if (has(Column::psi_a) && has(Column::phi_a)) {
    const Cell& cell = header[*index[static_cast<int>(Column::phi_a)]];
    throw input_error(file, cell.line, cell.column,
                      "duplicate column: both psi_a and phi_a are given (give one of them)");
  }
  auto require = [&](Column c, const char* what) {
    if (!has(c)) {
      throw input_error(file, header.front().line, end_col,
                        std::string("missing required column ") + what +
                            " (known: " + detail::known_columns() + ")");
    }
  };
  require(Column::e, "'e'");
  if (!has(Column::psi_a) && !has(Column::phi_a)) {
    throw input_error(file, header.front().line, end_col,
                      "missing required column 'psi_a' or 'phi_a'");
  }
  require(Column::sigma3, "'sigma3_<unit>' (sigma3_Pa, sigma3_kPa or sigma3_MPa)");
  require(Column::G, "'G_<unit>' (G_Pa, G_MPa or G_GPa)");
  if (records.size() == 1) {
    throw input_error(file, header.front().line + 1, 1,
                      "header only: no data rows after the header");
  }

  Dataset d;
  d.source = file;
  const double default_rho_f = options.rho_f.value_or(units::quartz_density);
  const double default_rho_a = options.rho_a.value_or(units::quartz_density);
  if ((!has(Column::rho_f) && !options.rho_f) || (!has(Column::rho_a) && !options.rho_a)) {
    d.warnings.push_back(
        "particle densities not given (no rho_f/rho_a column or option): assumed " +
        std::to_string(static_cast<int>(units::quartz_density)) +
        " kg/m3 for the missing ones; only their ratio matters, through psi_a <-> phi_a and e_m");
  }
  if (ignored > 0) {
    d.warnings.push_back(std::to_string(ignored) + " column(s) not selected and ignored");
  }
  std::optional<Cell> e_min_cell;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const detail::Record& rec = records[r];
    if (rec.size() != header.size()) {
      const Cell& last = rec.back();
      throw input_error(
          file, rec.front().line,
          rec.size() < header.size() ? last.column + last.text.size() : rec[header.size()].column,
          "expected " + std::to_string(header.size()) + " fields (as in the header), found " +
              std::to_string(rec.size()));
    }
    Measurement m;
    m.line = rec.front().line;
    m.rho_f = default_rho_f;
    m.rho_a = default_rho_a;
    std::optional<double> phi;
    const Cell* phi_cell = nullptr;
    const Cell* e_cell = nullptr;
    for (std::size_t c = 0; c < rec.size(); ++c) {
      const Cell& cell = rec[c];
      const Binding& b = columns[c];
      if (b.what == Column::ignored) continue;
      if (b.what == Column::group) {
        m.group = cell.text;
        continue;
      }
      const double v = detail::parse_number(file, cell, b.name) * b.scale;
      auto refuse = [&](const std::string& range) {
        std::ostringstream os;
        os.precision(6);
        os << "column '" << b.name << "': value " << cell.text << " out of range (" << range << ")";
        throw input_error(file, cell.line, cell.column, os.str());
      };
      switch (b.what) {
        case Column::e:
          if (!(v > 0.0)) refuse("e > 0");
          m.e = v;
          e_cell = &cell;
          break;
        case Column::psi_a:
          if (!(v >= 0.0 && v < 1.0)) refuse("0 <= psi_a < 1");
          m.psi_a = v;
          break;
        case Column::phi_a:
          if (!(v >= 0.0 && v < 1.0)) refuse("0 <= phi_a < 1");
          phi = v;
          phi_cell = &cell;
          break;
        case Column::sigma3:
          if (!(v > 0.0)) refuse("sigma3 > 0");
          m.sigma3 = v;
          break;
        case Column::G:
          if (!(v > 0.0)) refuse("G > 0");
          m.G = v;
          break;
        case Column::rho_f:
          if (!(v > 0.0)) refuse("rho_f > 0, kg/m3");
          m.rho_f = v;
          break;
        case Column::rho_a:
          if (!(v > 0.0)) refuse("rho_a > 0, kg/m3");
          m.rho_a = v;
          break;
        case Column::mu_sigma:
          if (!(v > 0.0)) refuse("mu_sigma > 0");
          m.mu_sigma = v;
          break;
        case Column::e_max_a:
          if (!(v > 0.0)) refuse("e_max_a > 0");
          m.e_max_a = v;
          break;
        case Column::e_min_a:
          if (!(v > 0.0)) refuse("e_min_a > 0");
          if (d.e_min_a && *d.e_min_a != v) {
            throw input_error(file, cell.line, cell.column,
                              "column 'e_min_a': " + cell.text + " differs from " +
                                  e_min_cell->text + " on line " +
                                  std::to_string(e_min_cell->line) +
                                  " (one aggregate, one densest packing: give the same value on "
                                  "every row)");
          }
          d.e_min_a = v;
          e_min_cell = cell;
          break;
        case Column::group:
        case Column::ignored:
          break;
      }
    }
    if (phi) {
      // The solids' aggregate share s = phi_a (1 + e) must be below 1 (Eq. 2).
      const double s = *phi * (1.0 + m.e);
      if (!(s < 1.0)) {
        std::ostringstream os;
        os << "column 'phi_a': value " << phi_cell->text << " impossible with e = " << e_cell->text
           << " (need phi_a (1 + e) < 1)";
        throw input_error(file, phi_cell->line, phi_cell->column, os.str());
      }
      m.psi_a = coarse_mass_fraction(*phi, m.e, m.rho_f, m.rho_a);
    }
    d.rows.push_back(std::move(m));
  }
  return d;
}

/// Reads a CSV file (see parse_csv). Throws input_error for a missing or unreadable file too.
inline Dataset read_csv(const std::string& path, const ReadOptions& options = {}) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw input_error(path, 1, 1, "is a directory, not a CSV file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw input_error(path, 1, 1,
                      std::string("cannot open file for reading (") + std::strerror(errno) + ")");
  }
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw input_error(path, 1, 1, "read error");
  return parse_csv(text, path, options);
}

}  // namespace gapstiff::calibration
