/// @file
/// gnuplot as the pictures' renderer, started without a shell (process.hpp): the program is
/// $GAPSTIFF_GNUPLOT when set, else `gnuplot` on PATH; a script is fed on its standard input
/// (`gnuplot /dev/stdin`: batch mode, it stops at the first error) and the picture is read from
/// its standard output (`set output` with no file), so no file name is ever spliced into a
/// command, and the caller writes the picture like any other output (atomically, with the rest).
#pragma once

#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/process.hpp"

namespace gapstiff::io {

/// The gnuplot program: $GAPSTIFF_GNUPLOT if set and not empty, else "gnuplot" (found on PATH).
inline std::string gnuplot_program() {
  const char* env = std::getenv("GAPSTIFF_GNUPLOT");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string("gnuplot");
}

/// True when gnuplot_program() starts and answers `--version`.
inline bool gnuplot_available() { return program_runs({gnuplot_program(), "--version"}); }

/// A gnuplot string literal holding `text` exactly: single-quoted ('' for a quote) when the text
/// has no control characters, else double-quoted with backslash escapes (\n, \", \\, \ooo).
inline std::string gnuplot_string(std::string_view text) {
  bool control = false;
  for (const char c : text) control = control || static_cast<unsigned char>(c) < 0x20;
  std::string q;
  q.reserve(text.size() + 2);
  if (!control) {
    q += '\'';
    for (const char c : text) q += c == '\'' ? std::string_view("''") : std::string_view(&c, 1);
    q += '\'';
    return q;
  }
  q += '"';
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (c == '\n') {
      q += "\\n";
    } else if (u < 0x20) {
      q += '\\';
      q += static_cast<char>('0' + ((u >> 6) & 7));
      q += static_cast<char>('0' + ((u >> 3) & 7));
      q += static_cast<char>('0' + (u & 7));
    } else {
      q += c;
    }
  }
  q += '"';
  return q;
}

/// The script line that sends the picture to `path`, or to standard output when `path` is empty
/// (what render_gnuplot reads).
inline std::string gnuplot_set_output(std::string_view path) {
  return path.empty() ? std::string("set output\n") : "set output " + gnuplot_string(path) + "\n";
}

/// Runs gnuplot on `script` (whose output goes to standard output: gnuplot_set_output("")) and
/// returns the picture's bytes. Throws output_error naming `what` (the picture's path) with
/// gnuplot's reason when it cannot be started, fails, or draws nothing.
inline std::string render_gnuplot(const std::string& script, const std::string& what) {
  ProgramOptions options;
  options.input = script;
  const std::string program = gnuplot_program();
  ProgramRun run = run_program({program, "/dev/stdin"}, options);
  if (!run.started) {
    throw output_error("cannot draw '" + what + "': gnuplot (" + program + ") " + run.outcome() +
                       "; install it (Debian: apt-get install gnuplot-nox) or set "
                       "GAPSTIFF_GNUPLOT to its path");
  }
  if (!run.ok() || run.output.empty()) {
    const std::string reason = run.error_summary();
    throw output_error("gnuplot failed to draw '" + what + "' (" + run.outcome() +
                       (reason.empty() ? std::string() : ": " + reason) + ")");
  }
  return std::move(run.output);
}

}  // namespace gapstiff::io
