/// @file
/// The error types of the library's outer parts (files, programs, the DEM, the fits), one per
/// kind of failure; the model's own refusal of a state is `invalid_state` (diagnostic.hpp).
/// - `input_error`: an input refused before any work is done: a file (named with its line and
///   column), a command-line option or a setting; the reason names the quantity, its value and
///   what is allowed. Programs exit with code 2 on it.
/// - `output_error`: an output that cannot be written: the path and the system's reason.
/// - `run_error`: a computation that failed while it ran (a DEM run that blew up, a fit that did
///   not converge): what failed, where, and why; `cancelled`, one of them, a computation its
///   caller stopped (cancel.hpp).
/// Every `what()` is one line: control characters in file names or values are escaped.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace gapstiff {

/// The text with control characters escaped (\n, \r, \t, \xHH), so a message stays on one line.
inline std::string one_line(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

/// An input refused: `what()` is "SOURCE:LINE:COLUMN: error: REASON", with LINE and COLUMN left
/// out where they are 0 (a whole file, an option: "--probe-steps: error: ...").
class input_error : public std::runtime_error {
 public:
  input_error(std::string source, std::size_t line, std::size_t column, std::string_view reason)
      : std::runtime_error(format(source, line, column, reason)),
        source_(std::move(source)),
        line_(line),
        column_(column),
        reason_(one_line(reason)) {}
  input_error(std::string source, std::string_view reason)
      : input_error(std::move(source), 0, 0, reason) {}

  /// The file, option or setting refused.
  [[nodiscard]] const std::string& source() const noexcept { return source_; }
  /// 1-based line in the file, 0 when not a file position.
  [[nodiscard]] std::size_t line() const noexcept { return line_; }
  /// 1-based character column, 0 when not a file position.
  [[nodiscard]] std::size_t column() const noexcept { return column_; }
  /// The reason alone, on one line.
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  static std::string format(const std::string& source, std::size_t line, std::size_t column,
                            std::string_view reason) {
    std::string m = one_line(source);
    if (line > 0) m += ":" + std::to_string(line);
    if (line > 0 && column > 0) m += ":" + std::to_string(column);
    m += ": error: ";
    m += one_line(reason);
    return m;
  }

  std::string source_;
  std::size_t line_;
  std::size_t column_;
  std::string reason_;
};

/// An output that cannot be written; the message names the path and the system's reason.
class output_error : public std::runtime_error {
 public:
  explicit output_error(std::string_view message) : std::runtime_error(one_line(message)) {}
};

/// A computation that failed while it ran; the message names what, where and why.
class run_error : public std::runtime_error {
 public:
  explicit run_error(std::string_view message) : std::runtime_error(one_line(message)) {}
};

/// A computation stopped because its caller asked (a gapstiff::Cancel that returned true,
/// cancel.hpp); the message names the call. The call returns nothing and writes nothing.
class cancelled : public run_error {
 public:
  explicit cancelled(std::string_view call) : run_error(std::string(call) + ": cancelled") {}
};

}  // namespace gapstiff
