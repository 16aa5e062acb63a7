/// @file
/// Number formatting for reports, tables and written files: one small set, each the printf
/// conversion it names, so that a number reads the same wherever the project prints it.
/// - format_significant(x, d): d significant digits (%.*g): 0.12345, 3 -> "0.123";
/// - format_or_dash(x, d): the same, "-" where x is not finite (a table's empty cell);
/// - format_fixed(x, d, w): d decimals (%*.*f): 3.14159, 2 -> "3.14";
/// - format_exponent(x, d, w): d decimals in exponent form (%*.*e): 1234.5, 2 -> "1.23e+03";
/// - format_duration(s): seconds with a unit chosen for them: "12.35 ns", "4.20 us", "2.00 s";
/// - pad_right(t, w), pad_left(t, w): text aligned in a column of w characters.
/// w is a minimum width (right-aligned), 0 for none.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace gapstiff::io {

namespace detail {
/// One double through printf's %*.*g, %*.*f or %*.*e (`conversion` 'g', 'f' or 'e').
inline std::string printf_double(char conversion, int width, int precision, double x) {
  auto print = [&](char* out, std::size_t size) {
    switch (conversion) {
      case 'f':
        return std::snprintf(out, size, "%*.*f", width, precision, x);
      case 'e':
        return std::snprintf(out, size, "%*.*e", width, precision, x);
      default:
        return std::snprintf(out, size, "%*.*g", width, precision, x);
    }
  };
  const int n = print(nullptr, 0);
  if (n < 0) return {};
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  print(out.data(), out.size());
  out.resize(static_cast<std::size_t>(n));
  return out;
}
}  // namespace detail

/// x with `digits` significant digits (printf %.*g).
inline std::string format_significant(double x, int digits = 6, int width = 0) {
  return detail::printf_double('g', width, digits, x);
}

/// format_significant(x, digits), or "-" where x is not finite.
inline std::string format_or_dash(double x, int digits = 4) {
  return std::isfinite(x) ? format_significant(x, digits) : std::string("-");
}

/// x with `decimals` digits after the point (printf %.*f).
inline std::string format_fixed(double x, int decimals, int width = 0) {
  return detail::printf_double('f', width, decimals, x);
}

/// x in exponent form with `decimals` digits after the point (printf %.*e).
inline std::string format_exponent(double x, int decimals, int width = 0) {
  return detail::printf_double('e', width, decimals, x);
}

/// `text` padded with spaces on the right to `width` characters (left-aligned in a column).
inline std::string pad_right(std::string text, std::size_t width) {
  if (text.size() < width) text.append(width - text.size(), ' ');
  return text;
}

/// `text` padded with spaces on the left to `width` characters (right-aligned in a column).
inline std::string pad_left(std::string text, std::size_t width) {
  if (text.size() < width) text.insert(0, width - text.size(), ' ');
  return text;
}

/// A duration in seconds, in ns, us, ms or s with two decimals ("12.35 ns").
inline std::string format_duration(double seconds) {
  if (seconds < 1e-6) return format_fixed(seconds * 1e9, 2) + " ns";
  if (seconds < 1e-3) return format_fixed(seconds * 1e6, 2) + " us";
  if (seconds < 1.0) return format_fixed(seconds * 1e3, 2) + " ms";
  return format_fixed(seconds, 2) + " s";
}

}  // namespace gapstiff::io
