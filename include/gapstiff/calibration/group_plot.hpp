/// @file
/// One faceted picture of the fits of a file's groups (groups.hpp): a first panel of measured
/// against predicted G for every group (log-log, the 1:1 line and +-10 % bands, a colour per
/// group), then one panel per fitted group with its data and fitted curves (plot.hpp's panel (b):
/// G against the matrix void ratio per stress level for a clean material, against phi_a for a
/// mixture); outliers circled in red. A self-contained gnuplot script, rendered by gnuplot like the single fit's picture.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/groups.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::calibration {

/// The script of the faceted picture of the fitted groups into `output` (or to standard output
/// when empty: render_gnuplot). Throws input_error when no group has a fit.
inline std::string group_gnuplot_script(const std::vector<GroupFit>& fits, PlotFormat format,
                                        const std::string& output, const std::string& title) {
  std::vector<const GroupFit*> drawn;
  for (const GroupFit& g : fits) {
    if (g.result) drawn.push_back(&g);
  }
  if (drawn.empty()) throw input_error(output, "no group has a fit to draw");
  const std::size_t panels = drawn.size() + 1;
  const std::size_t cols = std::min<std::size_t>(panels, 4);
  const std::size_t rows = (panels + cols - 1) / cols;
  const auto g = [](double x, int digits) { return io::format_significant(x, digits); };
  std::string s = "# gapstiff-calibrate: " + title + "\n";
  s += "# Run: gnuplot THIS_FILE  (needs gnuplot >= 5 for datablocks)\n";
  s += format == PlotFormat::svg
           ? "set terminal svg size " + std::to_string(470 * cols) + "," +
                 std::to_string(430 * rows + 50) +
                 " dynamic enhanced font 'Helvetica,13' background rgb 'white'\n"
           : "set terminal pngcairo size " + std::to_string(705 * cols) + "," +
                 std::to_string(645 * rows + 75) +
                 " enhanced font 'Helvetica,19' background rgb 'white'\n";
  s += io::gnuplot_set_output(output);
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd' lw "
       "1\n";
  s += "set key top left reverse Left samplen 1 spacing 1.0 box lc rgb '#bbbbbb' opaque\n";
  std::vector<PlotLayout> layouts;
  double lo = 1e300;
  double hi = 0.0;
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    layouts.push_back(plot_layout(drawn[k]->data, *drawn[k]->result));
    lo = std::min(lo, layouts.back().lo);
    hi = std::max(hi, layouts.back().hi);
    s += detail::plot_data_blocks(drawn[k]->data, *drawn[k]->result, layouts.back(),
                                  "g" + std::to_string(k));
  }
  s += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " +
       io::gnuplot_string(title) + " noenhanced font ',15'\n";
  // The first panel: every group's measured against predicted G.
  s += "set title 'Measured against predicted'\nset logscale xy\nset size square\n";
  s += "set xrange [" + g(lo, 4) + ":" + g(hi, 4) + "]\nset yrange [" + g(lo, 4) + ":" + g(hi, 4) +
       "]\n";
  s += "set xlabel 'G predicted (MPa)'\nset ylabel 'G measured (MPa)'\n";
  const std::string ticks = detail::log_ticks(lo, hi);
  s += "set xtics (" + ticks + ")\nset ytics (" + ticks + ")\nset mxtics 10\nset mytics 10\n";
  s += "plot x w l lc rgb '#333333' lw 1.5 title '1:1', \\\n";
  s += "     1.1*x w l lc rgb '#888888' dt 2 lw 1.2 title '±10 %', 0.9*x w l lc rgb '#888888' dt 2 "
       "lw 1.2 notitle";
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    for (std::size_t l = 0; l < layouts[k].levels.size(); ++l) {
      s += ", \\\n     $g" + std::to_string(k) + "L" + std::to_string(l) +
           " u 1:2 w p pt 7 ps 1.1 lc rgb '" + detail::level_color(k) + "' " +
           (l == 0 ? "title " + io::gnuplot_string(drawn[k]->name) + " noenhanced"
                   : std::string("notitle"));
    }
  }
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    s += detail::outlier_clause(layouts[k], "g" + std::to_string(k), "1:2", false);
  }
  s += "\n";
  // One panel per group, its title on two lines, about four ticks along e_m.
  for (std::size_t k = 0; k < drawn.size(); ++k) {
    const auto& P = drawn[k]->result->parameters;
    const std::string panel_title =
        drawn[k]->name + "\nA = " + g(P[ln_A].value / A_printed_to_SI, 3) +
        " MPa/kPa, alpha = " + g(P[alpha_index].value, 3) + ", n = " + g(P[n_index].value, 3);
    const double span = layouts[k].e_hi - layouts[k].e_lo;
    const double decade = std::pow(10.0, std::floor(std::log10(span / 4.0)));
    double step = decade;
    for (const double f : {2.0, 5.0, 10.0}) {
      if (span / step > 5.0) step = f * decade;
    }
    s += detail::panel_against_structure(drawn[k]->data, *drawn[k]->result, layouts[k],
                                         "g" + std::to_string(k), panel_title,
                                         layouts[k].structure ? 0.0 : step);
  }
  s += "unset multiplot\nunset output\n";
  return s;
}

/// The faceted picture's script for `output` (format from its extension).
inline std::string group_gnuplot_script(const std::vector<GroupFit>& fits,
                                        const std::string& output, const std::string& title) {
  return group_gnuplot_script(fits, plot_format(output), output, title);
}

/// The faceted picture for `output` (its bytes, drawn by gnuplot). Throws output_error naming
/// `output` when gnuplot fails.
inline std::string render_group_plot(const std::vector<GroupFit>& fits, const std::string& output,
                                     const std::string& title) {
  return io::render_gnuplot(group_gnuplot_script(fits, plot_format(output), "", title), output);
}

}  // namespace gapstiff::calibration
