/// @file
/// A Table 2 preset as a command line or a table names it (presets.hpp), or the refusal that
/// names the option or the cell and lists the known keys.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "gapstiff/errors.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::io {

/// The preset named `key`, or input_error naming `source` (and its line and column, 0 for an
/// option): "--preset: error: unknown preset 'nope' (known: dem-spherical, ...)".
inline const Preset& find_preset(std::string_view key, const std::string& source,
                                 std::size_t line = 0, std::size_t column = 0) {
  if (const Preset* p = presets::find(key)) return *p;
  std::string known;
  for (const Preset& q : presets::table2) {
    known += (known.empty() ? "" : ", ") + std::string(q.key);
  }
  throw input_error(source, line, column,
                    "unknown preset '" + std::string(key) + "' (known: " + known + ")");
}

}  // namespace gapstiff::io
