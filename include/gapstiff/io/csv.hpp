/// @file
/// A small strict CSV tokenizer for the example programs' input tables: RFC 4180 quoting
/// (doubled quotes inside quoted fields), CRLF or LF line ends, a UTF-8 byte-order mark, blank
/// lines and `#` comment lines skipped. Each record keeps the line it started on, so that errors
/// can name file, line and column. Numbers are parsed strictly (the whole cell, finite).
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/errors.hpp"

namespace gapstiff::io {

struct CsvRecord {
  std::size_t line = 0;  ///< 1-based line where the record starts
  std::vector<std::string> fields;
};

struct CsvTable {
  std::string file;
  std::vector<std::string> header;  ///< trimmed column names
  std::size_t header_line = 0;
  std::vector<CsvRecord> rows;

  /// Index of a column, or -1.
  [[nodiscard]] long column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<long>(i);
    }
    return -1;
  }
};

namespace detail {
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}
}  // namespace detail

/// Splits CSV text into records. Throws gapstiff::input_error for an unterminated quoted field or
/// text after a closing quote.
inline std::vector<CsvRecord> split_csv(const std::string& text, const std::string& file) {
  std::vector<CsvRecord> out;
  std::size_t i = 0;
  std::size_t line = 1;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // UTF-8 BOM
  const std::size_t n = text.size();
  while (i < n) {
    // Skip blank and comment lines.
    if (text[i] == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (text[i] == '\r' && i + 1 < n && text[i + 1] == '\n') {
      ++line;
      i += 2;
      continue;
    }
    if (text[i] == '#') {
      while (i < n && text[i] != '\n') ++i;
      continue;
    }
    CsvRecord rec;
    rec.line = line;
    std::string field;
    std::size_t column = 1;
    bool end_of_record = false;
    while (!end_of_record) {
      field.clear();
      // Leading spaces before a quote are allowed.
      std::size_t j = i;
      while (j < n && (text[j] == ' ' || text[j] == '\t')) ++j;
      if (j < n && text[j] == '"') {
        const std::size_t quote_line = line;
        i = j + 1;
        bool closed = false;
        while (i < n) {
          if (text[i] == '"') {
            if (i + 1 < n && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            closed = true;
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          field += text[i++];
        }
        if (!closed) {
          throw input_error(file, quote_line, column, "unterminated quoted field");
        }
        while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
        if (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
          throw input_error(file, line, column, "text after the closing quote of a field");
        }
      } else {
        while (i < n && text[i] != ',' && text[i] != '\n' && text[i] != '\r') field += text[i++];
        field = detail::trim(field);
      }
      rec.fields.push_back(field);
      if (i >= n) {
        end_of_record = true;
        break;
      }
      if (text[i] == ',') {
        ++i;
        ++column;
        continue;
      }
      if (text[i] == '\r') {
        if (i + 1 < n && text[i + 1] == '\n')
          ++i;
        else
          throw input_error(file, line, column, "stray carriage return");
      }
      ++i;  // '\n'
      ++line;
      end_of_record = true;
    }
    out.push_back(std::move(rec));
  }
  return out;
}

/// Reads a whole file; throws input_error naming it when it cannot be read.
inline std::string read_text_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw input_error(file, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw input_error(file, 0, 0, "read error");
  return ss.str();
}

/// Parses CSV text with a header row (`file` names it in messages). Refuses an empty file, a header
/// with empty or duplicate names, and rows whose field count differs from the header's.
inline CsvTable parse_csv(const std::string& text, const std::string& file) {
  CsvTable t;
  t.file = file;
  std::vector<CsvRecord> recs = split_csv(text, file);
  if (recs.empty()) throw input_error(file, 0, 0, "empty file: expected a header row");
  t.header_line = recs.front().line;
  for (std::size_t c = 0; c < recs.front().fields.size(); ++c) {
    const std::string name = detail::trim(recs.front().fields[c]);
    const std::size_t col = c + 1;
    if (name.empty()) throw input_error(file, t.header_line, col, "empty column name");
    for (const std::string& h : t.header) {
      if (h == name) throw input_error(file, t.header_line, col, "duplicate column '" + name + "'");
    }
    t.header.push_back(name);
  }
  for (std::size_t r = 1; r < recs.size(); ++r) {
    if (recs[r].fields.size() != t.header.size()) {
      throw input_error(file, recs[r].line, 0,
                        "expected " + std::to_string(t.header.size()) +
                            " fields (as the header), found " +
                            std::to_string(recs[r].fields.size()));
    }
    t.rows.push_back(std::move(recs[r]));
  }
  return t;
}

/// Reads and parses a CSV file (see parse_csv).
inline CsvTable read_csv(const std::string& file) { return parse_csv(read_text_file(file), file); }

/// Parses a whole cell as a finite number; throws input_error naming the cell otherwise.
inline double parse_number(const CsvTable& t, const CsvRecord& row, long column) {
  const auto index = static_cast<std::size_t>(column);
  const std::string& s = row.fields[index];
  const std::string where = "column '" + t.header[index] + "'";
  if (s.empty()) throw input_error(t.file, row.line, index + 1, "empty cell in " + where);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0') {
    throw input_error(t.file, row.line, index + 1, "not a number in " + where + ": '" + s + "'");
  }
  if (!std::isfinite(v) || errno == ERANGE) {
    throw input_error(t.file, row.line, index + 1,
                      "not a finite number in " + where + ": '" + s + "'");
  }
  return v;
}

}  // namespace gapstiff::io
