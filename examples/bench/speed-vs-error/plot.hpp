// The picture of the report: time per unit against error on log-log axes, one point set per
// section, drawn by gnuplot (started without a shell, the picture read from its standard output)
// and written with the CSV, all or none.
#pragma once

#include <cmath>
#include <gapstiff/errors.hpp>
#include <gapstiff/io/format.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <map>
#include <string>
#include <vector>

#include "report.hpp"

namespace speed_vs_error {

/// Errors below this (exactly 0 included) are drawn at it: a log axis has no 0.
inline constexpr double plot_error_floor = 1e-17;

inline std::string section_label(const std::string& s) {
  if (s == "model") return "model evaluation (per state)";
  if (s == "calibration") return "calibration (per fit)";
  if (s == "dem") return "DEM probes (per probe)";
  if (s == "dem-rev") return "DEM REV size (per state; error = spread across seeds)";
  return s;
}

/// The gnuplot script drawing `rows` into `output` (SVG; standard output when empty).
inline std::string speed_vs_error_script(const std::vector<Row>& rows, const std::string& output) {
  std::vector<std::string> order;
  std::map<std::string, std::string> data;
  std::size_t clamped = 0, skipped = 0;
  for (const Row& r : rows) {
    if (!(r.seconds > 0.0) || !std::isfinite(r.seconds) || !std::isfinite(r.error)) {
      ++skipped;
      continue;
    }
    if (data.find(r.section) == data.end()) order.push_back(r.section);
    double e = std::abs(r.error);
    if (e < plot_error_floor) {
      e = plot_error_floor;
      ++clamped;
    }
    data[r.section] += gapstiff::io::format_exponent(r.seconds, 6) + " " +
                       gapstiff::io::format_exponent(e, 6) + "\n";
  }
  std::string title = "gapstiff: time per unit against error";
  if (clamped > 0)
    title +=
        " (" + std::to_string(clamped) + " errors below 1e-17, e.g. exactly 0, drawn at 1e-17)";
  if (skipped > 0)
    title += " (" + std::to_string(skipped) + " rows without a finite error left out)";
  std::string s = "# gapstiff-speed-vs-error picture; run: gnuplot THIS_FILE\n";
  s += "set terminal svg size 1000,650 dynamic font 'sans,12'\n";
  s += gapstiff::io::gnuplot_set_output(output);
  s += "set title " + gapstiff::io::gnuplot_string(title) + " noenhanced\n";
  s += "set logscale xy\nset format x '10^{%L}'\nset format y '10^{%L}'\n";
  s += "set xlabel 'median time per unit (s)'\n";
  s += "set ylabel 'error (each section''s own measure, see the tables)'\n";
  s += "set key outside bottom center horizontal noenhanced\nset grid\n";
  for (std::size_t k = 0; k < order.size(); ++k) {
    s += "$S" + std::to_string(k) + " << EOD\n" + data[order[k]] + "EOD\n";
  }
  const char* colors[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"};
  const int points[] = {7, 5, 9, 13, 11};
  if (order.empty()) {
    s += "set xrange [1e-9:1]\nset yrange [1e-17:1]\nplot 1/0 notitle\n";
  } else {
    s += "plot ";
    for (std::size_t k = 0; k < order.size(); ++k) {
      if (k > 0) s += ", \\\n     ";
      s += "$S" + std::to_string(k) + " u 1:2 w p pt " + std::to_string(points[k % 5]) +
           " ps 1.3 lc rgb '" + colors[k % 5] + "' title " +
           gapstiff::io::gnuplot_string(section_label(order[k]));
    }
    s += "\n";
  }
  s += "unset output\n";
  return s;
}

/// Throws input_error (--plot) unless `path` ends in .svg and gnuplot runs (the message says how
/// to install it or point $GAPSTIFF_GNUPLOT at it).
inline void check_plot_request(const std::string& path) {
  const std::string ext = ".svg";
  if (path.size() < ext.size() || path.compare(path.size() - ext.size(), ext.size(), ext) != 0) {
    throw gapstiff::input_error("--plot", "'" + path + "': the picture must be an .svg file");
  }
  if (!gapstiff::io::gnuplot_available()) {
    throw gapstiff::input_error("--plot", "'" + path + "': gnuplot (" +
                                              gapstiff::io::gnuplot_program() +
                                              ") not found: install it (Debian: apt-get install "
                                              "gnuplot-nox) or set GAPSTIFF_GNUPLOT to its path");
  }
}

/// The picture of `rows` for `path` (its bytes, drawn by gnuplot); throws output_error.
inline std::string render_plot(const std::vector<Row>& rows, const std::string& path) {
  return gapstiff::io::render_gnuplot(speed_vs_error_script(rows, ""), path);
}

}  // namespace speed_vs_error
