/// @file
/// A CSV header bound to a schema (columns.hpp): for each column, the field it gives and the
/// factor of its unit suffix to SI, or that it is known and not read. The rules, in order:
/// - a name outside a given selection (`--columns`) is not read;
/// - a field's name, or its stem and one of its unit suffixes (`sigma3_kPa`), gives that field;
/// - a name among the schema's other known columns (a gapstiff-dem-series file's) is not read;
/// - anything else is refused by name: a stem without a suffix (`sigma3`), a stem with an
///   unknown suffix (`sigma3_psi`), an unknown column (`mu_sigm`).
/// A field given twice (`sigma3_kPa` and `sigma3_MPa`) is refused; a field whose `unless` field
/// is also there (phi_a beside psi_a) is not read. Linear in the number of columns.
#pragma once

#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/columns.hpp"
#include "gapstiff/io/csv.hpp"

namespace gapstiff::io {

/// The fields a reader takes and the other columns it knows and does not read.
struct Schema {
  const Field* fields = nullptr;
  std::size_t field_count = 0;
  const Column* others = nullptr;
  std::size_t other_count = 0;
  std::string_view others_name{};  ///< what the other columns are, for messages

  [[nodiscard]] const Field& field(std::size_t k) const { return fields[k]; }
};

/// Where the columns of a header go.
struct BoundHeader {
  static constexpr std::size_t not_read = static_cast<std::size_t>(-1);
  std::vector<std::size_t> field_of_column;  ///< per column: its field, or not_read
  std::vector<double> to_si;                 ///< per column: the factor of its unit suffix
  std::vector<std::optional<std::size_t>> column_of_field;  ///< per field: its column
  std::size_t others_not_read = 0;      ///< columns of the schema's others (not read)
  std::size_t not_selected = 0;         ///< columns outside the selection
  std::vector<std::size_t> superseded;  ///< fields not read because their `unless` is there

  [[nodiscard]] bool has(std::size_t field) const { return column_of_field[field].has_value(); }
};

namespace detail {

/// The unit suffixes of a family (none for UnitFamily::none).
inline std::pair<const UnitSuffix*, std::size_t> units_of(UnitFamily family) noexcept {
  switch (family) {
    case UnitFamily::stress:
      return {std::data(stress_units), std::size(stress_units)};
    case UnitFamily::modulus:
      return {std::data(modulus_units), std::size(modulus_units)};
    case UnitFamily::none:
      break;
  }
  return {nullptr, 0};
}

/// A field's column names joined: "sigma3_Pa, sigma3_kPa or sigma3_MPa" (separator ", ", last
/// " or "), "sigma3_Pa|sigma3_kPa|sigma3_MPa" (both "|"); the name alone without units.
inline std::string column_names(const Field& f, std::string_view separator, std::string_view last) {
  const auto [units, count] = units_of(f.units);
  if (count == 0) return std::string(f.name);
  std::string s;
  for (std::size_t u = 0; u < count; ++u) {
    if (u > 0) s += u + 1 == count ? last : separator;
    s += f.name;
    s += '_';
    s += units[u].suffix;
  }
  return s;
}

struct FieldMatch {
  std::size_t field;
  double to_si;
};

/// The field a column name gives, with its unit's factor.
inline std::optional<FieldMatch> match_field(const Schema& s, std::string_view name) {
  for (std::size_t k = 0; k < s.field_count; ++k) {
    const Field& f = s.field(k);
    const auto [units, count] = units_of(f.units);
    if (count == 0) {
      if (name == f.name) return FieldMatch{k, 1.0};
      continue;
    }
    if (name.size() <= f.name.size() + 1 || name.substr(0, f.name.size()) != f.name ||
        name[f.name.size()] != '_') {
      continue;
    }
    const std::string_view suffix = name.substr(f.name.size() + 1);
    for (std::size_t u = 0; u < count; ++u) {
      if (suffix == units[u].suffix) return FieldMatch{k, units[u].to_si};
    }
  }
  return std::nullopt;
}

/// Whether `name` is one of the schema's other known columns.
inline bool is_other(const Schema& s, std::string_view name) {
  for (std::size_t k = 0; k < s.other_count; ++k) {
    if (s.others[k].name == name) return true;
  }
  return false;
}

}  // namespace detail

/// The fields of a schema as a message lists them: "e, psi_a, sigma3_Pa|sigma3_kPa|sigma3_MPa".
inline std::string known_columns(const Schema& s) {
  std::string out;
  for (std::size_t k = 0; k < s.field_count; ++k) {
    if (k > 0) out += ", ";
    out += detail::column_names(s.field(k), "|", "|");
  }
  if (s.other_count > 0) out += ", and the columns of " + std::string(s.others_name);
  return out;
}

/// Why a column name that is neither a field nor a known column is refused.
inline std::string unknown_column_reason(const Schema& s, std::string_view name,
                                         std::size_t header_width) {
  const std::string n(name);
  for (std::size_t k = 0; k < s.field_count; ++k) {
    const Field& f = s.field(k);
    if (f.units == UnitFamily::none) continue;
    std::string use = "(use ";
    use += detail::column_names(f, ", ", " or ");
    use += ")";
    if (name == f.name) {
      std::string reason = "column '" + n;
      reason += "' has no unit suffix " + use;
      return reason;
    }
    if (name.size() > f.name.size() && name.substr(0, f.name.size()) == f.name &&
        name[f.name.size()] == '_') {
      std::string reason = "column '" + n + "': unknown unit suffix '";
      reason += name.substr(f.name.size() + 1);
      reason += "' " + use;
      return reason;
    }
  }
  if (header_width == 1 && name.find(';') != std::string_view::npos) {
    return "the header has no commas; fields must be separated by ',' (found ';')";
  }
  return "unknown column '" + n + "' (known: " + known_columns(s) + ")";
}

/// Binds the header of `t` to the schema (see the file comment). `selection`, when not empty,
/// names the only columns to read; each of them must be there and be one the schema reads.
inline BoundHeader bind_header(const CsvTable& t, const Schema& s,
                               const std::vector<std::string>& selection = {}) {
  BoundHeader b;
  const std::size_t width = t.header.cells.size();
  b.field_of_column.assign(width, BoundHeader::not_read);
  b.to_si.assign(width, 1.0);
  b.column_of_field.assign(s.field_count, std::nullopt);
  const std::unordered_set<std::string_view> selected(selection.begin(), selection.end());
  for (std::size_t c = 0; c < width; ++c) {
    const CsvCell& cell = t.header.cells[c];
    const std::string_view name = cell.text;
    if (!selected.empty() && selected.count(name) == 0) {
      ++b.not_selected;
      continue;
    }
    const std::optional<detail::FieldMatch> match = detail::match_field(s, name);
    if (!match) {
      if (detail::is_other(s, name)) {
        ++b.others_not_read;
        continue;
      }
      throw input_error(t.source, cell.line, cell.column, unknown_column_reason(s, name, width));
    }
    std::optional<std::size_t>& slot = b.column_of_field[match->field];
    if (slot) {
      throw input_error(t.source, cell.line, cell.column,
                        "duplicate column '" + cell.text + "' (already given as '" +
                            t.header.cells[*slot].text + "', field " + std::to_string(*slot + 1) +
                            ")");
    }
    slot = c;
    b.field_of_column[c] = match->field;
    b.to_si[c] = match->to_si;
  }
  for (const std::string& wanted : selection) {
    const std::optional<std::size_t> c = t.column(wanted);
    if (!c || b.field_of_column[*c] == BoundHeader::not_read) {
      throw input_error(t.source, t.header.line(), t.header_end_column(),
                        "column '" + wanted + "' (asked for by the column selection) " +
                            (c ? "is not one this reader takes (known: " + known_columns(s) + ")"
                               : std::string("is not in the header")));
    }
  }
  for (std::size_t k = 0; k < s.field_count; ++k) {
    const Field& f = s.field(k);
    if (f.unless.empty() || !b.has(k)) continue;
    const std::optional<detail::FieldMatch> other = detail::match_field(s, f.unless);
    if (other && b.has(other->field)) {
      b.field_of_column[*b.column_of_field[k]] = BoundHeader::not_read;
      b.column_of_field[k].reset();
      b.superseded.push_back(k);
    }
  }
  return b;
}

/// Refuses a header without one of the schema's required fields, at the end of the header:
/// "missing required column 'e' (known: ...)", "missing required column 'sigma3_<unit>'
/// (sigma3_Pa, sigma3_kPa or sigma3_MPa)".
inline void require_fields(const CsvTable& t, const Schema& s, const BoundHeader& b) {
  for (std::size_t k = 0; k < s.field_count; ++k) {
    const Field& f = s.field(k);
    if (!f.required || b.has(k)) continue;
    const std::string n(f.name);
    throw input_error(t.source, t.header.line(), t.header_end_column(),
                      f.units == UnitFamily::none
                          ? "missing required column '" + n + "' (known: " + known_columns(s) + ")"
                          : "missing required column '" + n + "_<unit>' (" +
                                detail::column_names(f, ", ", " or ") + ")");
  }
}

}  // namespace gapstiff::io
