/// @file
/// A CSV header bound to a schema (columns.hpp): for each column, the field it gives and the
/// factor of its unit suffix to SI, or that it is known and not read. The rules, in order:
/// - a name outside a given selection (`--columns`) is not read;
/// - a field's name, or its stem and one of its unit suffixes (`sigma3_kPa`), gives that field;
///   so does one of its aliases with a unit suffix (`sigma_kPa`, `Gmax_MPa`);
/// - a name among the schema's other known columns (a gapstiff-dem-series file's) is not read,
///   unless it is an alias of a field that the field's own name does not give (`p_kPa` is read
///   without `sigma3_kPa`, and is ambiguous beside `sigma_kPa`);
/// - anything else is refused by name: a stem without a suffix (`sigma3`), a stem with an
///   unknown suffix (`sigma3_psi`), an unknown column (`mu_sigm`).
/// A field given twice (`sigma3_kPa` and `sigma3_MPa`) is refused, and so is a field given by two
/// names (`sigma_kPa` and `p_kPa`: ambiguous); a field whose `unless` field is also there (phi_a
/// beside psi_a) is not read. Linear in the number of columns.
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
  std::vector<bool> alias;                   ///< per column: given by one of its field's aliases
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
    case UnitFamily::velocity:
      return {std::data(velocity_units), std::size(velocity_units)};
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
  bool alias;  ///< given by one of the field's aliases
};

/// The factor of `name` = `stem`_<one of the units>, if it is one.
inline std::optional<double> suffixed(std::string_view name, std::string_view stem,
                                      const UnitSuffix* units, std::size_t count) {
  if (name.size() <= stem.size() + 1 || name.substr(0, stem.size()) != stem ||
      name[stem.size()] != '_') {
    return std::nullopt;
  }
  const std::string_view suffix = name.substr(stem.size() + 1);
  for (std::size_t u = 0; u < count; ++u) {
    if (suffix == units[u].suffix) return units[u].to_si;
  }
  return std::nullopt;
}

/// The field a column name gives, with its unit's factor.
inline std::optional<FieldMatch> match_field(const Schema& s, std::string_view name) {
  for (std::size_t k = 0; k < s.field_count; ++k) {
    const Field& f = s.field(k);
    const auto [units, count] = units_of(f.units);
    if (count == 0) {
      if (name == f.name) return FieldMatch{k, 1.0, false};
      continue;
    }
    if (const auto to_si = suffixed(name, f.name, units, count))
      return FieldMatch{k, *to_si, false};
    for (std::size_t a = 0; a < f.aliases.count; ++a) {
      if (const auto to_si = suffixed(name, f.aliases.stems[a], units, count)) {
        return FieldMatch{k, *to_si, true};
      }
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
    const Field& f = s.field(k);
    out += detail::column_names(f, "|", "|");
    for (std::size_t a = 0; a < f.aliases.count; ++a) {
      out += a == 0 ? " (or " : ", ";
      out += f.aliases.stems[a];
      out += "_<unit>";
      if (a + 1 == f.aliases.count) out += ")";
    }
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
    for (std::size_t a = 0; a <= f.aliases.count; ++a) {
      const std::string_view stem = a == 0 ? f.name : f.aliases.stems[a - 1];
      if (name == stem) {
        std::string reason = "column '" + n;
        reason += "' has no unit suffix " + use;
        return reason;
      }
      if (name.size() > stem.size() && name.substr(0, stem.size()) == stem &&
          name[stem.size()] == '_') {
        std::string reason = "column '" + n + "': unknown unit suffix '";
        reason += name.substr(stem.size() + 1);
        reason += "' " + use;
        return reason;
      }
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
  b.alias.assign(width, false);
  b.column_of_field.assign(s.field_count, std::nullopt);
  const std::unordered_set<std::string_view> selected(selection.begin(), selection.end());
  const auto bind = [&](std::size_t c, const detail::FieldMatch& match) {
    const CsvCell& cell = t.header.cells[c];
    std::optional<std::size_t>& slot = b.column_of_field[match.field];
    if (slot) {
      const std::string& first = t.header.cells[*slot].text;
      if (match.alias || b.alias[*slot]) {
        throw input_error(t.source, cell.line, cell.column,
                          "ambiguous columns '" + first + "' and '" + cell.text + "': both give " +
                              std::string(s.field(match.field).name) + " (" +
                              std::string(s.field(match.field).meaning) +
                              "); keep one, or choose one with a column selection");
      }
      throw input_error(t.source, cell.line, cell.column,
                        "duplicate column '" + cell.text + "' (already given as '" + first +
                            "', field " + std::to_string(*slot + 1) + ")");
    }
    slot = c;
    b.field_of_column[c] = match.field;
    b.to_si[c] = match.to_si;
    b.alias[c] = match.alias;
  };
  std::vector<std::pair<std::size_t, detail::FieldMatch>> known_aliases;
  for (std::size_t c = 0; c < width; ++c) {
    const CsvCell& cell = t.header.cells[c];
    const std::string_view name = cell.text;
    if (!selected.empty() && selected.count(name) == 0) {
      ++b.not_selected;
      continue;
    }
    const std::optional<detail::FieldMatch> match = detail::match_field(s, name);
    const bool other = detail::is_other(s, name);
    if (match && match->alias && other) {
      known_aliases.emplace_back(c, *match);  // read only if nothing else gives the field
      continue;
    }
    if (!match) {
      if (other) {
        ++b.others_not_read;
        continue;
      }
      throw input_error(t.source, cell.line, cell.column, unknown_column_reason(s, name, width));
    }
    bind(c, *match);
  }
  for (const auto& [c, match] : known_aliases) {
    const std::optional<std::size_t>& slot = b.column_of_field[match.field];
    if (slot && !b.alias[*slot]) {
      ++b.others_not_read;
    } else {
      bind(c, match);
    }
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

/// What each column read gives, in header order: "sigma_kPa -> sigma3 (kPa)", "e -> e".
inline std::vector<std::string> column_mapping(const CsvTable& t, const Schema& s,
                                               const BoundHeader& b) {
  std::vector<std::string> out;
  for (std::size_t c = 0; c < b.field_of_column.size(); ++c) {
    const std::size_t k = b.field_of_column[c];
    if (k == BoundHeader::not_read) continue;
    const std::string& name = t.header.cells[c].text;
    const Field& f = s.field(k);
    std::string item = name + " -> " + std::string(f.name);
    if (f.units != UnitFamily::none) item += " (" + name.substr(name.find('_') + 1) + ")";
    out.push_back(std::move(item));
  }
  return out;
}

}  // namespace gapstiff::io
