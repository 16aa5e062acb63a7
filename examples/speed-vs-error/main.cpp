// gapstiff-speed-vs-error: every method's speed against its error, in one run.
//
//   gapstiff-speed-vs-error [--states 1000000] [--repeats 5] [--csv FILE] [--plot FILE.svg]
//
// Prints Markdown tables (method, setting, median time, error). Times are medians over repeats
// on this machine; errors are against a reference in the same run (quad precision for the
// model).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "model_rows.hpp"
#include "report.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gapstiff-speed-vs-error: speed against error for every method"};
  int states = 1000000, repeats = 5;
  std::string csv, sections = "model";
  app.add_option("--states", states, "states for the model rows")
      ->check(CLI::Range(1000, 100000000))
      ->capture_default_str();
  app.add_option("--repeats", repeats, "repeats per timing (the median is reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--csv", csv, "also write the rows as CSV (atomically)");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<speed_vs_error::Row> rows;
    std::printf(
        "# gapstiff speed against error\n\nmachine: %u hardware threads; model rows: %d states, "
        "median of %d runs\n",
        std::thread::hardware_concurrency(), states, repeats);
    speed_vs_error::model_rows(rows, states, repeats);
    speed_vs_error::print_markdown(rows, "model", "Model evaluation (ns per state)");
    if (!csv.empty()) speed_vs_error::write_csv(rows, csv);
    return 0;
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-speed-vs-error: " << ex.what() << "\n";
    return 2;
  }
}
