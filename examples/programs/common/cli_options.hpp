/// @file
/// What every program's command line shares: the exit codes, the numbers of options read one way
/// (io/option_number.hpp as CLI11 validators: the whole text, finite, in range; NaN, negative or
/// out-of-range values and trailing characters refused by name), and a parse whose refusals are
/// one line on stderr with exit code 2.
///
/// Exit codes: 0 done; 1 the run failed (run_error: a computation that broke down); 2 bad input
/// (input_error, a bad option: nothing was done, nothing written); 3 incomplete (some cases or
/// steps failed or are missing: what finished is written); 4 an output could not be written
/// (output_error: the previous files are left as they were).
#pragma once

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "gapstiff/errors.hpp"
#include "gapstiff/io/option_number.hpp"

namespace gapstiff::cli {

inline constexpr int exit_done = 0;
inline constexpr int exit_run_failed = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_incomplete = 3;
inline constexpr int exit_write_failed = 4;

/// A real option: the whole text a finite number in `range`, e.g. refused as
/// "--probe-strain: error: 'nan' is not a finite number (allowed: a number in (0, 0.01])".
inline CLI::Validator real(const io::RealRange& range) {
  return CLI::Validator(
      [range](std::string& text) {
        double v = 0.0;
        const std::string problem = io::real_option_problem(text, range, v);
        return problem.empty() ? problem : "error: " + one_line(problem);
      },
      range.describe());
}

/// A whole-number option: decimal digits only, in `range`, e.g. refused as
/// "--probe-steps: error: '-1' is not a whole number (allowed: a whole number from 1 to 100000000)".
inline CLI::Validator count(const io::CountRange& range) {
  return CLI::Validator(
      [range](std::string& text) {
        std::uint64_t n = 0;
        const std::string problem = io::count_option_problem(text, range, n);
        return problem.empty() ? problem : "error: " + one_line(problem);
      },
      range.describe());
}

/// Parses the command line: -1 to go on, else the exit code (0 after --help; 2 after a
/// refusal, printed as one line "PROGRAM: MESSAGE" on stderr).
inline int parse(CLI::App& app, int argc, char** argv, const std::string& program) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::cerr << program << ": " << one_line(e.what()) << "\n";
    return exit_bad_input;
  } catch (const input_error& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return exit_bad_input;
  }
}

/// The exit code of an error that ended a run (see the file comment).
inline int exit_code_of(const std::exception& e) {
  if (dynamic_cast<const input_error*>(&e) != nullptr) return exit_bad_input;
  if (dynamic_cast<const output_error*>(&e) != nullptr) return exit_write_failed;
  return exit_run_failed;
}

}  // namespace gapstiff::cli
