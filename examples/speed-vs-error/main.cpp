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

#include "dem_rows.hpp"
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
  app.add_option("--sections", sections, "comma-separated sections to run: model, dem")
      ->capture_default_str();
  speed_vs_error::DemRowSettings dem;
  app.add_option("--dem-fines", dem.fines, "fines of the DEM probe-row packing")
      ->capture_default_str();
  app.add_option("--dem-steps", dem.probe_steps, "dynamic probe step counts (eps_a = 1e-5)");
  app.add_option("--dem-rev", dem.rev_fines, "REV sizes (fines), e.g. 500 1000 2000 5000 20000");
  app.add_option("--dem-seeds", dem.rev_seeds, "seeds per REV size")->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<speed_vs_error::Row> rows;
    std::printf(
        "# gapstiff speed against error\n\nmachine: %u hardware threads; model rows: %d states, "
        "median of %d runs\n",
        std::thread::hardware_concurrency(), states, repeats);
    auto want = [&](const std::string& name) {
      return ("," + sections + ",").find("," + name + ",") != std::string::npos;
    };
    if (want("model")) {
      speed_vs_error::model_rows(rows, states, repeats);
      speed_vs_error::print_markdown(rows, "model", "Model evaluation (ns per state)");
    }
    if (want("dem")) {
      speed_vs_error::dem_rows(rows, dem, repeats);
      speed_vs_error::print_markdown(rows, "dem", "DEM probes (fines at 100 kPa, one core)");
      speed_vs_error::print_markdown(rows, "dem-rev",
                                     "DEM REV size (static probe, fines at 100 kPa)");
    }
    if (!csv.empty()) speed_vs_error::write_csv(rows, csv);
    return 0;
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-speed-vs-error: " << ex.what() << "\n";
    return 2;
  }
}
