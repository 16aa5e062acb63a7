/// @file
/// The one CSV reader of the project: a strict RFC 4180 tokenizer and a table with a header row.
/// - quoted fields ("a, b", "" for a quote, line breaks inside quotes), CRLF or LF line ends, a
///   UTF-8 byte-order mark; blank lines and lines whose first character (after blanks) is '#'
///   are skipped; unquoted fields are trimmed of spaces and tabs;
/// - refused, by file:line:column: an unterminated quoted field, text after a closing quote, a
///   quote inside an unquoted field, a stray carriage return, an empty file or one with no
///   header, an empty or duplicate column name, a header with no rows after it, a row whose field
///   count differs from the header's;
/// - numbers are whole cells, finite, parsed by std::from_chars (a leading '+' allowed).
/// The column names' meaning (units, schema) is bound by header.hpp.
#pragma once

#include <charconv>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/read_file.hpp"

namespace gapstiff::io {

/// One field: its text (without the quotes; trimmed when unquoted) and where it starts.
struct CsvCell {
  std::string text;
  std::size_t line;    ///< 1-based line
  std::size_t column;  ///< 1-based character column
  bool quoted;
};

/// One record: its fields, and the line it starts on.
struct CsvRecord {
  std::vector<CsvCell> cells;
  [[nodiscard]] std::size_t line() const { return cells.empty() ? 0 : cells.front().line; }
};

namespace detail {

inline bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }

inline std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

/// Reads a quoted field starting at text[k] == '"' into `cell`; returns the index after it.
inline std::size_t read_quoted(std::string_view text, std::size_t k, const std::string& source,
                               std::size_t& line, std::size_t& line_start, CsvCell& cell) {
  const std::size_t n = text.size();
  cell.quoted = true;
  cell.column = k - line_start + 1;
  const std::size_t open_line = line;
  ++k;
  for (;;) {
    if (k >= n) throw input_error(source, open_line, cell.column, "unterminated quoted field");
    if (text[k] == '"') {
      if (k + 1 < n && text[k + 1] == '"') {
        cell.text.push_back('"');
        k += 2;
        continue;
      }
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
  while (k < n && is_blank(text[k])) ++k;
  if (k < n && text[k] == '\r' && k + 1 < n && text[k + 1] == '\n') ++k;
  if (k < n && text[k] != ',' && text[k] != '\n') {
    throw input_error(source, line, k - line_start + 1,
                      "unexpected character after the closing quote of a quoted field");
  }
  return k;
}

/// Reads an unquoted field from text[start] into `cell`; returns the index of its end.
inline std::size_t read_unquoted(std::string_view text, std::size_t start,
                                 const std::string& source, std::size_t line,
                                 std::size_t line_start, CsvCell& cell) {
  const std::size_t n = text.size();
  std::size_t k = start;
  while (k < n && text[k] != ',' && text[k] != '\n') {
    if (text[k] == '"') {
      throw input_error(source, line, k - line_start + 1,
                        "quote inside an unquoted field (quote the whole field)");
    }
    ++k;
  }
  std::size_t stop = k;
  if (stop > start && text[stop - 1] == '\r' && (k >= n || text[k] == '\n')) --stop;  // CRLF
  const std::string_view field = trim(text.substr(start, stop - start));
  if (field.find('\r') != std::string_view::npos) {
    throw input_error(source, line, cell.column, "stray carriage return inside a field");
  }
  cell.text.assign(field);
  return k;
}

}  // namespace detail

/// Splits CSV text into records (see the file comment); `source` names it in messages.
inline std::vector<CsvRecord> split_csv(std::string_view text, const std::string& source) {
  std::vector<CsvRecord> records;
  std::size_t i = 0;
  std::size_t line = 1;
  std::size_t line_start = 0;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") {
    i = 3;
    line_start = 3;
  }
  const std::size_t n = text.size();
  while (i < n) {
    // At the start of a line: skip blank and comment lines.
    std::size_t j = i;
    while (j < n && detail::is_blank(text[j])) ++j;
    if (j == n || text[j] == '\n' || (text[j] == '\r' && j + 1 < n && text[j + 1] == '\n') ||
        text[j] == '#') {
      while (j < n && text[j] != '\n') ++j;
      i = j + 1;
      ++line;
      line_start = i;
      continue;
    }
    CsvRecord record;
    for (;;) {
      CsvCell cell{{}, line, i - line_start + 1, false};
      std::size_t k = i;
      while (k < n && detail::is_blank(text[k])) ++k;
      k = k < n && text[k] == '"' ? detail::read_quoted(text, k, source, line, line_start, cell)
                                  : detail::read_unquoted(text, i, source, line, line_start, cell);
      record.cells.push_back(std::move(cell));
      i = k + 1;
      if (k >= n || text[k] == '\n') {
        ++line;
        line_start = i;
        break;
      }
    }
    records.push_back(std::move(record));
  }
  return records;
}

/// A CSV file with a header row: the names (trimmed) and the data rows, each as long as the
/// header.
struct CsvTable {
  std::string source;  ///< the file name, for messages
  CsvRecord header;
  std::vector<CsvRecord> rows;

  /// The header's names.
  [[nodiscard]] std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    out.reserve(header.cells.size());
    for (const CsvCell& c : header.cells) out.emplace_back(c.text);
    return out;
  }
  /// The index of the column named `name`, if there is one.
  [[nodiscard]] std::optional<std::size_t> column(std::string_view name) const {
    for (std::size_t c = 0; c < header.cells.size(); ++c) {
      if (header.cells[c].text == name) return c;
    }
    return std::nullopt;
  }
  /// The character column just after the header's last name (where a missing column would go).
  [[nodiscard]] std::size_t header_end_column() const {
    const CsvCell& last = header.cells.back();
    return last.column + last.text.size();
  }
};

/// A table from its records, the first one the header, checked as a file's are (see the file
/// comment): a header with names, none empty or given twice, and at least one row, each as long
/// as the header. Records made in memory (a table given as columns) carry their own positions:
/// line 0 for the header and the row's number from 1 for each row, column 0 (messages then name
/// the row, and the column by its name).
inline CsvTable make_table(std::vector<CsvRecord> records, const std::string& source) {
  if (records.empty() || records.front().cells.empty()) {
    throw input_error(source, "no header (no column names)");
  }
  CsvTable t;
  t.source = source;
  t.header = std::move(records.front());
  std::unordered_map<std::string_view, std::size_t> seen;
  seen.reserve(t.header.cells.size());
  for (std::size_t c = 0; c < t.header.cells.size(); ++c) {
    const CsvCell& cell = t.header.cells[c];
    if (cell.text.empty()) {
      throw input_error(source, cell.line, cell.column, "empty column name in the header");
    }
    const auto [it, inserted] = seen.emplace(cell.text, c);
    if (!inserted) {
      throw input_error(source, cell.line, cell.column,
                        "duplicate column '" + cell.text + "' (already given as field " +
                            std::to_string(it->second + 1) + ")");
    }
  }
  if (records.size() == 1) {
    const bool in_file = t.header.line() > 0;
    throw input_error(source, in_file ? t.header.line() + 1 : 0, in_file ? 1 : 0,
                      "header only: no data rows after the header");
  }
  const std::size_t width = t.header.cells.size();
  t.rows.reserve(records.size() - 1);
  for (std::size_t r = 1; r < records.size(); ++r) {
    CsvRecord& rec = records[r];
    if (rec.cells.size() != width) {
      const CsvCell& last = rec.cells.back();
      throw input_error(
          source, rec.line(),
          rec.cells.size() < width ? last.column + last.text.size() : rec.cells[width].column,
          "expected " + std::to_string(width) + " fields (as in the header), found " +
              std::to_string(rec.cells.size()));
    }
    t.rows.push_back(std::move(rec));
  }
  return t;
}

/// Parses CSV text with a header row (see the file comment); `source` names it in messages.
inline CsvTable parse_csv(std::string_view text, const std::string& source) {
  if (text.empty() || text == "\xEF\xBB\xBF") {
    throw input_error(source, 1, 1, "empty file (expected a header row)");
  }
  std::vector<CsvRecord> records = split_csv(text, source);
  if (records.empty()) {
    throw input_error(source, 1, 1, "no header row (the file has only comments or blank lines)");
  }
  return make_table(std::move(records), source);
}

/// Reads and parses a CSV file (read_file.hpp, then parse_csv).
inline CsvTable read_csv(const std::string& path) { return parse_csv(read_file(path), path); }

/// How a text reads as a number.
enum class NumberText { ok, empty, not_a_number, out_of_range, not_finite };

/// The whole of `text` as a double (std::from_chars; a leading '+' allowed; no blanks, no
/// trailing characters); `value` is set only when the result is NumberText::ok.
inline NumberText read_number(std::string_view text, double& value) noexcept {
  if (text.empty()) return NumberText::empty;
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') ++first;  // from_chars refuses a leading '+'
  double v = 0.0;
  const auto res = std::from_chars(first, last, v);
  if (res.ec == std::errc::result_out_of_range) return NumberText::out_of_range;
  if (res.ec != std::errc() || res.ptr != last) return NumberText::not_a_number;
  if (!std::isfinite(v)) return NumberText::not_finite;
  value = v;
  return NumberText::ok;
}

/// A whole cell as a finite number; throws input_error naming the cell and `column_name`.
inline double parse_number(const CsvCell& c, const std::string& source,
                           std::string_view column_name) {
  const std::string where = "column '" + std::string(column_name) + "': ";
  double v = 0.0;
  switch (read_number(c.text, v)) {
    case NumberText::ok:
      return v;
    case NumberText::empty:
      throw input_error(source, c.line, c.column, where + "empty cell");
    case NumberText::out_of_range:
      throw input_error(source, c.line, c.column,
                        where + "number out of range: \"" + c.text + "\"");
    case NumberText::not_finite:
      throw input_error(source, c.line, c.column,
                        where + "not a finite number: \"" + c.text + "\"");
    case NumberText::not_a_number:
      break;
  }
  throw input_error(source, c.line, c.column, where + "not a number: \"" + c.text + "\"");
}

/// `text` as a quoted CSV field ("" for a quote), whatever it holds.
inline std::string csv_quoted(std::string_view text) {
  std::string q;
  q.reserve(text.size() + 2);
  q += '"';
  for (const char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

/// A CSV field written so that parse_csv reads it back as `text`: quoted (with ""
/// for a quote) when it holds a comma, a quote, a line break, leading or trailing blanks, or
/// starts with '#'; as it is otherwise.
inline std::string csv_field(std::string_view text) {
  const bool quote = text.find_first_of(",\"\n\r") != std::string_view::npos ||
                     (!text.empty() && (detail::is_blank(text.front()) ||
                                        detail::is_blank(text.back()) || text.front() == '#'));
  if (!quote) return std::string(text);
  return csv_quoted(text);
}

}  // namespace gapstiff::io
