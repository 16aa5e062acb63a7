/// @file
/// The numbers of command-line options, read one way by every program: the whole text as a
/// number (std::from_chars: no blanks, no trailing characters, no hexadecimal), finite, inside the
/// option's range. A refusal is an input_error naming the option, quoting the text (at most
/// 40 characters of it) and saying what is allowed, e.g.
/// "--probe-steps: error: '-1' is not allowed (allowed: a whole number from 1 to 100000000)".
/// Numbers in messages have at most 6 significant digits.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::io {

/// The values a real option allows: an interval, each end closed or open (infinite: no bound).
struct RealRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  /// Every finite number.
  static RealRange any() { return {}; }
  /// x > 0.
  static RealRange positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  /// x >= 0.
  static RealRange non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  /// lo <= x <= hi.
  static RealRange closed(double lo, double hi) { return {lo, hi}; }
  /// lo < x < hi.
  static RealRange open(double lo, double hi) { return {lo, hi, true, true}; }
  /// lo < x <= hi.
  static RealRange above_up_to(double lo, double hi) { return {lo, hi, true, false}; }

  [[nodiscard]] bool contains(double x) const noexcept {
    if (!std::isfinite(x)) return false;
    const bool above = lo_open ? x > lo : x >= lo;
    const bool below = hi_open ? x < hi : x <= hi;
    return above && below;
  }

  /// "a number > 0", "a number in [1e-08, 0.001]", "any finite number", ...
  [[nodiscard]] std::string describe() const {
    const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
    if (!has_lo && !has_hi) return "any finite number";
    if (!has_hi)
      return std::string("a number ") + (lo_open ? "> " : ">= ") + format_significant(lo);
    if (!has_lo)
      return std::string("a number ") + (hi_open ? "< " : "<= ") + format_significant(hi);
    return std::string("a number in ") + (lo_open ? "(" : "[") + format_significant(lo) + ", " +
           format_significant(hi) + (hi_open ? ")" : "]");
  }
};

/// The values a whole-number option allows: lo <= n <= hi.
struct CountRange {
  std::uint64_t lo = 0;
  std::uint64_t hi = std::numeric_limits<std::uint64_t>::max();

  [[nodiscard]] bool contains(std::uint64_t n) const noexcept { return n >= lo && n <= hi; }
  /// "a whole number from 1 to 100000000", "a whole number >= 1".
  [[nodiscard]] std::string describe() const {
    if (hi == std::numeric_limits<std::uint64_t>::max()) {
      return "a whole number >= " + std::to_string(lo);
    }
    return "a whole number from " + std::to_string(lo) + " to " + std::to_string(hi);
  }
};

namespace detail {

/// The text as a message quotes it: in single quotes, at most 40 characters ("..." past them).
inline std::string quoted_option_text(std::string_view text) {
  constexpr std::size_t most = 40;
  std::string q = "'";
  q += text.size() <= most ? std::string(text) : std::string(text.substr(0, most)) + "...";
  q += "'";
  return q;
}

}  // namespace detail

/// What is wrong with `text` as a finite number inside `range` ("" when nothing is: the number
/// is stored in `value`), e.g. "'nan' is not a finite number (allowed: a number > 0)".
inline std::string real_option_problem(std::string_view text, const RealRange& range,
                                       double& value) {
  const std::string allowed = range.describe();
  const auto problem = [&](const char* what) {
    return detail::quoted_option_text(text) + " " + what + " (allowed: " + allowed + ")";
  };
  if (text.empty()) return problem("is empty");
  const char* first = text.data();
  const char* last = first + text.size();
  if (*first == '+') {  // from_chars refuses a leading '+', and a sign after it ("+-4")
    ++first;
    if (first != last && (*first == '-' || *first == '+')) return problem("is not a number");
  }
  double v = 0.0;
  const auto res = std::from_chars(first, last, v, std::chars_format::general);
  if (res.ec == std::errc::result_out_of_range) return problem("is out of the range of a double");
  if (res.ec != std::errc() || res.ptr != last || first == last) return problem("is not a number");
  if (!std::isfinite(v)) return problem("is not a finite number");
  if (!range.contains(v)) return problem("is out of range");
  value = v;
  return {};
}

/// What is wrong with `text` as a whole number (decimal digits, an optional leading '+') inside
/// `range` ("" when nothing is: the number is stored in `value`): a sign '-', a fraction, an
/// exponent, a number past 2^64 - 1 are refused.
inline std::string count_option_problem(std::string_view text, const CountRange& range,
                                        std::uint64_t& value) {
  const std::string allowed = range.describe();
  const auto problem = [&](const char* what) {
    return detail::quoted_option_text(text) + " " + what + " (allowed: " + allowed + ")";
  };
  if (text.empty()) return problem("is empty");
  std::string_view digits = text;
  if (digits.front() == '+') digits.remove_prefix(1);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos) {
    return problem("is not a whole number");
  }
  std::uint64_t n = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  if (res.ec == std::errc::result_out_of_range) return problem("is out of range");
  if (res.ec != std::errc() || res.ptr != digits.data() + digits.size()) {
    return problem("is not a whole number");
  }
  if (!range.contains(n)) return problem("is out of range");
  value = n;
  return {};
}

/// The whole of `text` as a finite number inside `range`; input_error naming `option` otherwise.
inline double read_real_option(std::string_view text, std::string_view option,
                               const RealRange& range = RealRange::any()) {
  double v = 0.0;
  const std::string problem = real_option_problem(text, range, v);
  if (!problem.empty()) throw input_error(std::string(option), problem);
  return v;
}

/// The whole of `text` as a whole number inside `range`; input_error naming `option` otherwise.
inline std::uint64_t read_count_option(std::string_view text, std::string_view option,
                                       const CountRange& range = {}) {
  std::uint64_t n = 0;
  const std::string problem = count_option_problem(text, range, n);
  if (!problem.empty()) throw input_error(std::string(option), problem);
  return n;
}

}  // namespace gapstiff::io
