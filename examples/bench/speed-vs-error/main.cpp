// gapstiff-speed-vs-error: every method's speed against its error, in one run.
//
//   gapstiff-speed-vs-error [--sections model,calibration,dem] [--states 1000000] [--repeats 5]
//                           [--cal-rows 30 1000 100000] [--csv FILE] [--plot FILE.svg]
//                           [--rev-plot FILE.svg] [--from-csv FILE]
//
// Prints Markdown tables (method, setting, median time, error). Times are medians over repeats
// on the machine that runs it; errors are against a reference in the same run (quad precision for the
// model, the generating constants for the calibration, a tight static probe for the DEM).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <gapstiff/errors.hpp>
#include <gapstiff/io/output_set.hpp>
#include <gapstiff/io/picture.hpp>
#include <gapstiff/io/same_file.hpp>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "calibration_rows.hpp"
#include "csv_rows.hpp"
#include "plot.hpp"
#include "report.hpp"
#include "vectorised_rows.hpp"

namespace {

const char* const known_sections[] = {"model", "calibration", "dem"};

/// The comma-separated section list, or throws naming the option, the value and what is allowed.
std::vector<std::string> parse_sections(const std::string& list) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    bool known = false;
    for (const char* k : known_sections) known = known || name == k;
    if (!known) {
      throw gapstiff::input_error("--sections", "unknown section '" + name + "' in '" + list +
                                                    "' (allowed: a comma-separated list of model, "
                                                    "calibration, dem)");
    }
    out.push_back(name);
    start = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapstiff-speed-vs-error: speed against error for every method"};
  int states = 1000000, repeats = 5;
  std::vector<std::string> from_csv;
  std::string csv, plot, rev_plot, sections = "model,calibration,dem";
  app.add_option("--states", states, "states for the model rows")
      ->check(CLI::Range(1000, 100000000))
      ->capture_default_str();
  app.add_option("--repeats", repeats, "repeats per timing (the median is reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--csv", csv, "also write the rows as CSV (with the picture: both or neither)");
  app.add_option("--plot", plot,
                 "draw time against error, one panel per section, into FILE.svg or FILE.png "
                 "(gnuplot; its data and script go to FILE.gp)");
  app.add_option("--rev-plot", rev_plot,
                 "draw the REV rows (spread and time per state against the fines) into FILE.svg "
                 "or FILE.png");
  app.add_option("--from-csv", from_csv,
                 "read the rows from CSVs this program wrote (one or more, in turn) instead of "
                 "running: their tables, --csv, --plot and --rev-plot again");
  app.add_option("--sections", sections, "comma-separated sections to run: model, calibration, dem")
      ->capture_default_str();
  speed_vs_error::CalibrationRowSettings cal;
  app.add_option("--cal-rows", cal.rows, "data set sizes (rows) of the calibration rows")
      ->check(CLI::Range(std::size_t{12}, std::size_t{10000000}))
      ->capture_default_str();
  app.add_option("--cal-noise", cal.noise, "log-normal noise on G of the calibration data")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  std::string cal_loss = "huber";
  app.add_option("--cal-loss", cal_loss, "robust loss of the calibration rows: huber or cauchy")
      ->check(CLI::IsMember({"huber", "cauchy"}))
      ->capture_default_str();
  speed_vs_error::DemRowSettings dem;
  app.add_option("--dem-fines", dem.fines, "fines of the DEM probe-row packing")
      ->check(CLI::Range(std::size_t{50}, std::size_t{1000000}))
      ->capture_default_str();
  app.add_option("--dem-steps", dem.probe_steps,
                 "dynamic probe step counts (eps_a = 1e-5), e.g. 1000 4000 16000")
      ->check(CLI::Range(std::uint64_t{10}, std::uint64_t{100000000}))
      ->capture_default_str();
  app.add_option("--dem-rev", dem.rev_fines, "REV sizes (fines), e.g. 500 1000 2000 5000 20000")
      ->check(CLI::Range(std::size_t{50}, std::size_t{1000000}))
      ->capture_default_str();
  app.add_option("--dem-seeds", dem.rev_seeds, "seeds per REV size")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<std::string> chosen = parse_sections(sections);
    if (!plot.empty()) speed_vs_error::check_picture_name(plot, "--plot");
    if (!rev_plot.empty()) speed_vs_error::check_picture_name(rev_plot, "--rev-plot");
    gapstiff::io::check_output_paths(
        [&] {
          std::vector<gapstiff::io::NamedPath> in;
          for (const std::string& f : from_csv) in.push_back({"--from-csv", f});
          return in;
        }(),
        {{"--csv", csv},
         {"--plot", plot},
         {"--plot (its script)", plot.empty() ? "" : gapstiff::io::picture_script_path(plot)},
         {"--rev-plot", rev_plot},
         {"--rev-plot (its script)",
          rev_plot.empty() ? "" : gapstiff::io::picture_script_path(rev_plot)}});
    if ((!plot.empty() || !rev_plot.empty()) && !gapstiff::io::gnuplot_available()) {
      std::fprintf(stderr,
                   "gapstiff-speed-vs-error: warning: gnuplot (%s) not found: the pictures' data "
                   "and scripts (.gp) will be written, not the pictures\n",
                   gapstiff::io::gnuplot_program().c_str());
    }
    cal.robust = cal_loss == "cauchy" ? gapstiff::calibration::LossKind::cauchy
                                      : gapstiff::calibration::LossKind::huber;
    std::vector<speed_vs_error::Row> rows;
    for (const std::string& f : from_csv) {
      for (speed_vs_error::Row& r : speed_vs_error::rows_from_csv(f)) rows.push_back(std::move(r));
    }
    std::string load = "unknown";
    if (std::ifstream in("/proc/loadavg"); in) {
      std::string a, b, c;
      if (in >> a >> b >> c) load = a + " " + b + " " + c;
    }
    if (from_csv.empty()) {
      std::printf(
          "# gapstiff speed against error\n\nmachine: %u hardware threads, load average %s at "
          "the start; model rows: %d states, median of %d runs\n",
          std::thread::hardware_concurrency(), load.c_str(), states, repeats);
    } else {
      std::string files;
      for (const std::string& f : from_csv) files += (files.empty() ? "" : ", ") + f;
      std::printf("# gapstiff speed against error\n\nrows read from %s (not measured now)\n",
                  files.c_str());
    }
    auto want = [&](const std::string& name) {
      const bool yes = std::find(chosen.begin(), chosen.end(), name) != chosen.end();
      if (yes) std::fprintf(stderr, "gapstiff-speed-vs-error: section %s...\n", name.c_str());
      return yes;
    };
    const auto t_start = std::chrono::steady_clock::now();
    auto done = [&](const char* name) {
      std::fprintf(
          stderr, "gapstiff-speed-vs-error: section %s done, %.1f s since the start\n", name,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    };
    if (!from_csv.empty()) {
      for (const std::string& sec : speed_vs_error::sections_of(rows)) {
        speed_vs_error::print_markdown(rows, sec, speed_vs_error::panel_style(sec).title);
      }
    }
    if (from_csv.empty() && want("model")) {
      speed_vs_error::run_model_rows(rows, states, repeats);
      speed_vs_error::print_markdown(rows, "model", "Model evaluation (ns per state)");
      done("model");
    }
    if (from_csv.empty() && want("calibration")) {
      speed_vs_error::calibration_rows(rows, cal, repeats);
      speed_vs_error::print_markdown(
          rows, "calibration",
          "Calibration (dem-spherical truth; time per full fit, error against the truth)");
      done("calibration");
    }
    if (from_csv.empty() && want("dem")) {
      speed_vs_error::run_dem_rows(rows, dem, repeats);
      speed_vs_error::print_markdown(rows, "dem", "DEM probes (fines at 100 kPa, one core)");
      speed_vs_error::print_markdown(rows, "dem-rev",
                                     "DEM REV size (static probe, fines at 100 kPa)");
      done("dem");
    }
    gapstiff::io::OutputSet outputs;  // written together, all or none
    if (!csv.empty()) outputs.add(csv, speed_vs_error::rows_csv(rows));
    std::vector<std::string> messages;
    auto picture = [&](const std::string& path, auto script) {
      if (path.empty()) return;
      const auto format = gapstiff::io::picture_format(path);
      messages.push_back(gapstiff::io::stage_picture(outputs, path, [&](const std::string& to) {
                           return script(rows, format, to);
                         }).message);
    };
    picture(plot, speed_vs_error::speed_vs_error_script);
    picture(rev_plot, speed_vs_error::rev_script);
    outputs.commit();
    for (const std::string& m : messages) std::printf("\n%s\n", m.c_str());
    return 0;
  } catch (const gapstiff::output_error& ex) {
    std::cerr << "gapstiff-speed-vs-error: " << ex.what() << "\n";
    return 1;
  } catch (const std::exception& ex) {  // input_error and the model's invalid_state
    std::cerr << "gapstiff-speed-vs-error: " << ex.what() << "\n";
    return 2;
  }
}
