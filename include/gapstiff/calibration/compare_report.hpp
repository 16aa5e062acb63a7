/// @file
/// The model comparison's outputs (compare.hpp): the Markdown table and the text around it, a
/// JSON document with every model's score, constants and predictions, and a gnuplot picture of
/// the best models against the data.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gapstiff/calibration/compare.hpp"
#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/void_ratio_functions.hpp"

namespace gapstiff::calibration {

/// The comparison as a Markdown table.
inline std::string comparison_table(const std::vector<ModelScore>& scores) {
  std::string t =
      "| rank | void-ratio function | mixture law | k | RMSE ln G | max rel. error | AIC | BIC | "
      "dAIC | fitted constants |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const double best = scores.empty() || !scores.front().fitted ? 0.0 : scores.front().aic;
  auto rounded = [](double x, double scale) {
    return Diagnostic::format_number(std::round(x * scale) / scale);
  };
  int rank = 0;
  for (const ModelScore& s : scores) {
    const std::string models =
        " | " + std::string(to_string(s.spec.f)) + " | " + mixture_label(s.spec) + " | ";
    if (!s.fitted) {
      t += "| -" + models + "- | - | - | - | - | - | not applicable: " + s.note + " |\n";
      continue;
    }
    std::string constants = "A = " + rounded(s.A, 100) + ", n = " + rounded(s.n, 1e4);
    if (has_alpha(s.spec.f)) constants += ", alpha = " + rounded(s.alpha, 1e3);
    if (s.spec.void_ratio == VoidRatioMeasure::equivalent) {
      constants += ", b = " + rounded(s.extra, 1e3);
    } else if (s.spec.law == MixtureLaw::structure_variable) {
      constants += ", eta = " + rounded(s.extra, 1e3);
    }
    t += "| " + std::to_string(++rank) + models + std::to_string(s.k) + " | ";
    t += io::format_fixed(s.rmse_ln, 4) + " | " + io::format_fixed(100.0 * s.max_rel, 2);
    t += " % | " + io::format_fixed(s.aic, 1) + " | " + io::format_fixed(s.bic, 1);
    t += " | " + io::format_fixed(s.aic - best, 1) + " | " + constants + " |\n";
  }
  return t;
}

/// The comparison as the text gapstiff-calibrate --compare prints: what was compared, the
/// table, and how AIC and BIC are defined.
inline std::string comparison_report(const std::string& input, const Dataset& d,
                                     const std::vector<ModelScore>& scores,
                                     const CompareOptions& o) {
  return "gapstiff-calibrate --compare: " + input + "\n" + std::to_string(d.rows.size()) +
         " rows; residual ln G; nu_m = " + io::format_significant(o.nu_m) +
         "; phi_tilde = " + io::format_significant(o.phi_tilde.value_or(std::nan("")), 4) + "\n\n" +
         comparison_table(scores) +
         "\nAIC = N ln(RSS/N) + 2(k + 1), BIC = N ln(RSS/N) + (k + 1) ln N; dAIC > 2: "
         "clearly worse than the best.\n";
}

/// The comparison as JSON: the options, and every model's score, constants and predictions.
inline nlohmann::json comparison_json(const std::string& input, const Dataset& d,
                                      const std::vector<ModelScore>& scores,
                                      const CompareOptions& o) {
  using nlohmann::json;
  auto fin = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json models = json::array();
  int rank = 0;
  for (const ModelScore& s : scores) {
    json m;
    m["void_ratio_function"] = to_string(s.spec.f);
    m["mixture_law"] = mixture_label(s.spec);
    m["fitted"] = s.fitted;
    m["note"] = s.note;
    if (s.fitted) {
      m["rank"] = ++rank;
      m["free_parameters"] = s.k;
      m["rmse_ln_G"] = fin(s.rmse_ln);
      m["max_relative_error"] = fin(s.max_rel);
      m["aic"] = fin(s.aic);
      m["bic"] = fin(s.bic);
      json c;
      c["A"] = fin(s.A);
      c["n"] = fin(s.n);
      if (has_alpha(s.spec.f)) c["alpha"] = fin(s.alpha);
      if (s.spec.void_ratio == VoidRatioMeasure::equivalent) {
        c["b"] = fin(s.extra);
      } else if (s.spec.law == MixtureLaw::structure_variable) {
        c["eta"] = fin(s.extra);
      }
      m["constants"] = c;
      json g = json::array();
      for (const double x : s.predicted) g.push_back(fin(x));
      m["G_model_Pa"] = g;
    }
    models.push_back(m);
  }
  json j;
  j["input"] = input;
  j["rows"] = d.rows.size();
  j["nu_m"] = o.nu_m;
  j["phi_tilde"] = o.phi_tilde ? json(*o.phi_tilde) : json(nullptr);
  j["models"] = models;
  return j;
}

/// A gnuplot script overlaying the best `count` models on the data, drawn into `output` (or to
/// standard output when it is empty, for io::render_gnuplot): (a) measured against
/// predicted G with the 1:1 line, one symbol per model; (b) G against phi_a per stress level,
/// the data as points and each model's predictions at the data's own states joined per level.
inline std::string comparison_gnuplot_script(const Dataset& d,
                                             const std::vector<ModelScore>& scores,
                                             PlotFormat format, const std::string& output,
                                             const std::string& title, std::size_t count = 3) {
  using detail::g;
  std::vector<int> level_of;
  const std::vector<double> levels = detail::stress_levels(d, level_of);
  std::vector<const ModelScore*> best;
  for (const ModelScore& m : scores) {
    if (m.fitted && m.predicted.size() == d.rows.size() && best.size() < count) best.push_back(&m);
  }
  const char* colors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00"};
  std::string s = "# gapstiff-calibrate --compare: " + title + "\n";
  s += format == PlotFormat::svg ? "set terminal svg size 1280,560 dynamic enhanced "
                                   "font 'Helvetica,15' background rgb 'white'\n"
                                 : "set terminal pngcairo size 1920,840 enhanced font "
                                   "'Helvetica,21' background rgb 'white'\n";
  s += io::gnuplot_set_output(output) + "set encoding utf8\nset tics out nomirror\n";
  s += "set grid lc rgb '#dddddd'\nset key bottom right reverse Left box lc rgb '#bbbbbb' opaque "
       "font ',11'\n";
  // Data blocks: per row phi_a, G measured, level, then each model's prediction (MPa).
  s += "$rows << EOD\n";
  std::vector<std::size_t> order(d.rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // One line per stress level and group (e.g. a relative density), along phi_a; a blank line
  // breaks a line within a level's block, two blank lines start the next level's block.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (level_of[a] != level_of[b]) return level_of[a] < level_of[b];
    if (d.rows[a].group != d.rows[b].group) return d.rows[a].group < d.rows[b].group;
    return d.rows[a].phi_a() < d.rows[b].phi_a();
  });
  int previous_level = -1;
  const std::string* previous_group = nullptr;
  for (std::size_t i : order) {
    if (level_of[i] != previous_level && previous_level >= 0) {
      s += "\n\n";  // next gnuplot index
    } else if (previous_group != nullptr && *previous_group != d.rows[i].group) {
      s += "\n";  // same level, next group: break the line
    }
    previous_level = level_of[i];
    previous_group = &d.rows[i].group;
    s += g(d.rows[i].phi_a()) + " " + g(d.rows[i].G / 1e6);
    for (const ModelScore* m : best) s += " " + g(m->predicted[i] / 1e6);
    s += "\n";
  }
  s += "EOD\n";
  s += "set multiplot layout 1,2 title " + io::gnuplot_string(title) + "\n";
  s += "set title '(a) Measured against predicted'\nset logscale xy\nset xlabel 'G predicted "
       "(MPa)'\n"
       "set ylabel 'G measured (MPa)'\nset size ratio -1\n";
  s += "plot x w l lc rgb '#444444' title '1:1'";
  for (std::size_t k = 0; k < best.size(); ++k) {
    const std::string label = std::to_string(k + 1) + ". " + to_string(best[k]->spec.f) + " + " +
                              mixture_label(best[k]->spec);
    s += ", $rows u " + std::to_string(3 + k) + ":2 w p pt " +
         std::to_string(7 + 2 * static_cast<int>(k)) + " ps 0.8 lc rgb '" + colors[k % 5] +
         "' title " + io::gnuplot_string(label);
  }
  s += "\nunset logscale\nset size noratio\n";
  s += "set key top left reverse Left box lc rgb '#bbbbbb' opaque font ',11'\n";
  s += "set title '(b) G against {/Symbol f}_a per stress level: data, and models at the data "
       "states'\n";
  s += "set xlabel 'coarse volume fraction {/Symbol f}_a'\nset ylabel 'G (MPa)'\n";
  s += "plot ";
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::string idx = " index " + std::to_string(l);
    if (l > 0) s += ", ";
    s += "$rows" + idx + " u 1:2 w p pt 7 ps 0.9 lc rgb '#000000' title " +
         io::gnuplot_string(g(levels[l] / 1e3, 3) + " kPa data");
    for (std::size_t k = 0; k < best.size(); ++k) {
      s += ", $rows" + idx + " u 1:" + std::to_string(3 + k) + " w l lw 2 dt " +
           std::to_string(1 + k) + " lc rgb '" + colors[k % 5] + "' " +
           (l == 0 ? "title " + io::gnuplot_string(std::to_string(k + 1) + ".") : "notitle");
    }
  }
  s += "\nunset multiplot\nunset output\n";
  return s;
}

/// The script comparison_gnuplot_script writes for `output` (format from its extension).
inline std::string comparison_gnuplot_script(const Dataset& d,
                                             const std::vector<ModelScore>& scores,
                                             const std::string& output, const std::string& title,
                                             std::size_t count = 3) {
  return comparison_gnuplot_script(d, scores, plot_format(output), output, title, count);
}

/// The comparison picture for `output` (its bytes, drawn by gnuplot); throws output_error.
inline std::string render_comparison_plot(const Dataset& d, const std::vector<ModelScore>& scores,
                                          const std::string& output, const std::string& title) {
  return io::render_gnuplot(comparison_gnuplot_script(d, scores, plot_format(output), "", title),
                            output);
}

}  // namespace gapstiff::calibration
