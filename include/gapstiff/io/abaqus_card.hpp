/// @file
/// The *USER MATERIAL card of an Abaqus input file: comment lines ("**"), the keyword line
/// "*USER MATERIAL, CONSTANTS=N" and the N constants on data lines of eight values (Abaqus reads
/// eight per line; the last line holds the rest). Each constant is written with 17 significant
/// digits, so the card read back gives the same doubles bit for bit.
///
/// The reader takes what the writer writes and a deck around it: other keywords (*MATERIAL,
/// *DEPVAR) and their data lines are skipped, the next keyword line ends the card, blank lines
/// are skipped, keywords and parameters in any case, a trailing comma on a data line allowed. It
/// refuses, each by file:line (and column for a value): no *USER MATERIAL line, a second one, a
/// CONSTANTS parameter that is missing or not a whole number from 1 to 10000, a data line before
/// any keyword line, a value that is not a finite number, a data line of more than eight values or
/// a short one before the last, and fewer or more values than CONSTANTS says.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/read_file.hpp"

namespace gapstiff::io {

/// Abaqus's values per data line of *USER MATERIAL.
inline constexpr std::size_t abaqus_values_per_line = 8;

/// A *USER MATERIAL card: its constants (PROPS), the text of its comment lines, and whether the
/// material's tangent is unsymmetric (the UNSYMM parameter: Abaqus then keeps the whole DDSDDE).
struct UserMaterialCard {
  std::vector<double> constants;
  std::vector<std::string> comments;  ///< each without its leading "**" and one blank
  bool unsymmetric = false;
};

/// The card's text: each comment as "** TEXT", the keyword line, the data lines.
inline std::string user_material_card(const UserMaterialCard& card) {
  std::string out;
  for (const std::string& c : card.comments) out += "** " + one_line(c) + "\n";
  out += "*USER MATERIAL, CONSTANTS=" + std::to_string(card.constants.size()) +
         (card.unsymmetric ? ", UNSYMM\n" : "\n");
  for (std::size_t i = 0; i < card.constants.size(); ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", card.constants[i]);
    const bool first = i % abaqus_values_per_line == 0;
    const bool last = i + 1 == card.constants.size() || (i + 1) % abaqus_values_per_line == 0;
    out += std::string(first ? " " : ", ") + b + (last ? "\n" : "");
  }
  return out;
}

namespace detail {

inline std::string upper_case(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

inline std::string_view trimmed(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// The CONSTANTS parameter of a *USER MATERIAL keyword line (its text after the keyword), and
/// whether it has UNSYMM.
inline std::size_t constants_parameter(std::string_view params, const std::string& source,
                                       std::size_t line, bool& unsymmetric) {
  std::size_t count = 0;
  bool found = false;
  std::size_t at = 0;
  while (at <= params.size()) {
    const auto comma = std::min(params.find(',', at), params.size());
    const std::string_view p = trimmed(params.substr(at, comma - at));
    at = comma + 1;
    const auto eq = p.find('=');
    const std::string name = upper_case(trimmed(p.substr(0, eq)));
    if (name == "UNSYMM") unsymmetric = true;
    if (name != "CONSTANTS") continue;
    const std::string_view value = eq == std::string_view::npos ? "" : trimmed(p.substr(eq + 1));
    double v = 0.0;
    if (read_number(value, v) != NumberText::ok || !(v >= 1.0 && v <= 10000.0) ||
        v != std::floor(v)) {
      throw input_error(
          source, line, 0,
          "CONSTANTS = '" + std::string(value) + "' is not a whole number from 1 to 10000");
    }
    count = static_cast<std::size_t>(v);
    found = true;
  }
  if (!found) {
    throw input_error(source, line, 0, "*USER MATERIAL has no CONSTANTS=N parameter");
  }
  return count;
}

}  // namespace detail

/// The card in `text` (see the file comment); `source` names it in refusals (input_error).
inline UserMaterialCard parse_user_material_card(std::string_view text, const std::string& source) {
  UserMaterialCard card;
  std::size_t expected = 0;
  std::size_t keyword_line = 0;
  std::size_t short_line = 0;  // a data line of fewer than eight values, seen
  bool in_card = false, any_keyword = false;
  std::size_t line = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    const auto end = std::min(text.find('\n', begin), text.size());
    const std::string_view raw = text.substr(begin, end - begin);
    begin = end + 1;
    ++line;
    const std::string_view l = detail::trimmed(raw);
    if (l.empty()) continue;
    if (l.substr(0, 2) == "**") {
      std::string_view c = l.substr(2);
      if (!c.empty() && c.front() == ' ') c.remove_prefix(1);
      card.comments.emplace_back(c);
      continue;
    }
    if (l.front() == '*') {
      any_keyword = true;
      const auto comma = std::min(l.find(','), l.size());
      const std::string keyword = detail::upper_case(detail::trimmed(l.substr(1, comma - 1)));
      if (keyword == "USER MATERIAL") {
        if (keyword_line != 0) {
          throw input_error(source, line, 0,
                            "a second *USER MATERIAL (the first is on line " +
                                std::to_string(keyword_line) + "): one card per file");
        }
        keyword_line = line;
        expected = detail::constants_parameter(l.substr(std::min(comma + 1, l.size())), source,
                                               line, card.unsymmetric);
        in_card = true;
      } else {
        in_card = false;
      }
      continue;
    }
    if (!any_keyword) {
      throw input_error(source, line, 1,
                        "a data line before the *USER MATERIAL, CONSTANTS=N keyword line");
    }
    if (!in_card) continue;  // another keyword's data
    if (short_line != 0) {
      throw input_error(source, short_line, 0,
                        "a data line of fewer than 8 values before the last (Abaqus reads 8 "
                        "values per line of *USER MATERIAL)");
    }
    std::size_t values = 0;
    for (std::size_t at = 0; at < raw.size();) {
      const auto comma = std::min(raw.find(',', at), raw.size());
      const std::string_view field = raw.substr(at, comma - at);
      const std::string_view v = detail::trimmed(field);
      const std::size_t column =
          at + 1 + static_cast<std::size_t>(v.empty() ? 0 : v.data() - field.data());
      at = comma + 1;
      if (v.empty() && comma == raw.size() && values > 0) break;  // a trailing comma
      double x = 0.0;
      if (read_number(v, x) != NumberText::ok) {
        throw input_error(source, line, column,
                          "constant " + std::to_string(card.constants.size() + 1) + ": '" +
                              std::string(v) + "' is not a finite number");
      }
      if (card.constants.size() == expected) {
        throw input_error(source, line, column,
                          "more constants than CONSTANTS=" + std::to_string(expected) + " (line " +
                              std::to_string(keyword_line) + ") says");
      }
      card.constants.push_back(x);
      ++values;
    }
    if (values > abaqus_values_per_line) {
      throw input_error(source, line, 0,
                        std::to_string(values) +
                            " values on one data line (Abaqus reads 8 per line of *USER "
                            "MATERIAL)");
    }
    if (values < abaqus_values_per_line) short_line = line;
  }
  if (keyword_line == 0) {
    throw input_error(source, "no *USER MATERIAL, CONSTANTS=N keyword line");
  }
  if (card.constants.size() != expected) {
    throw input_error(source, keyword_line, 0,
                      "CONSTANTS=" + std::to_string(expected) + " but " +
                          std::to_string(card.constants.size()) + " constants follow");
  }
  return card;
}

/// The card of the file `path` (see parse_user_material_card); a missing or unreadable file is
/// an input_error too.
inline UserMaterialCard read_user_material_card(const std::string& path) {
  return parse_user_material_card(read_file(path), path);
}

}  // namespace gapstiff::io
