/// @file
/// Reports of the fits of a file's groups (groups.hpp): a summary table with one line per group
/// (N, the ranges of e and sigma3, A, alpha and n with their intervals, the RMSE of ln G, the
/// rows flagged as outliers), the text report of each group's fit (report.hpp), and a JSON
/// document with one entry per group; for the groups' model comparisons, the ranking of the
/// void-ratio functions per group (each with R = 1 on the void ratio itself: the clean-material
/// form of every model) beside each group's full comparison.
#pragma once

#include <algorithm>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gapstiff/calibration/compare_report.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/groups.hpp"
#include "gapstiff/calibration/outliers.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/report.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::calibration {

namespace detail {

/// "lo-hi" of a quantity over a group's rows, with `digits` significant digits.
template <class Of>
std::string range_of_rows(const Dataset& d, Of of, int digits) {
  double lo = of(d.rows.front());
  double hi = lo;
  for (const Measurement& m : d.rows) {
    lo = std::min(lo, of(m));
    hi = std::max(hi, of(m));
  }
  const std::string a = io::format_significant(lo, digits);
  const std::string b = io::format_significant(hi, digits);
  return a == b ? a : a + "-" + b;
}

/// An estimate as the summary prints it: "1.32 [1.13, 1.52]", or "0.5 (unidentifiable)".
inline std::string estimate_cell(const Estimate& e, double scale) {
  const auto num = [](double x) { return io::format_or_dash(x, 3); };
  if (e.has_interval()) {
    return num(e.value * scale) + " [" + num(e.lower * scale) + ", " + num(e.upper * scale) + "]";
  }
  return num(e.value * scale) + " (" + to_string(e.status) + ")";
}

}  // namespace detail

/// The summary of the groups' fits as a table (one line per group; a group without a fit gives
/// its reason instead of the constants).
inline std::string group_summary(const std::vector<GroupFit>& fits, const std::string& group_by) {
  const std::vector<std::string> head = {
      group_by,       "N",        "e",         "sigma3 (kPa)", "A (MPa/kPa) [95 %]",
      "alpha [95 %]", "n [95 %]", "RMSE ln G", "flagged lines"};
  std::vector<std::vector<std::string>> lines;
  for (const GroupFit& g : fits) {
    std::vector<std::string> l = {
        g.name, std::to_string(g.data.rows.size()),
        detail::range_of_rows(
            g.data, [](const Measurement& m) { return m.e; }, 3),
        detail::range_of_rows(
            g.data, [](const Measurement& m) { return m.sigma3 / 1e3; }, 3)};
    if (g.result) {
      const auto& P = g.result->parameters;
      l.push_back(detail::estimate_cell(P[ln_A], 1.0 / A_printed_to_SI));
      l.push_back(detail::estimate_cell(P[alpha_index], 1.0));
      l.push_back(detail::estimate_cell(P[n_index], 1.0));
      l.push_back(io::format_fixed(g.result->goodness.rmse_ln, 4));
      l.push_back(outlier_lines(*g.result));
    } else {
      l.push_back("not fitted: " + g.failure);
    }
    lines.push_back(std::move(l));
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) width[c] = head[c].size();
  for (const auto& l : lines) {
    // A group without a fit: its reason runs to the end of its line.
    const std::size_t sized = l.size() == head.size() ? l.size() : l.size() - 1;
    for (std::size_t c = 0; c < sized; ++c) width[c] = std::max(width[c], l[c].size());
  }
  const auto row = [&](const std::vector<std::string>& l) {
    std::string s = " ";
    for (std::size_t c = 0; c < l.size(); ++c) {
      s += " " + (c == 1 ? io::pad_left(l[c], width[c]) : io::pad_right(l[c], width[c])) + " ";
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s + "\n";
  };
  std::string out = row(head);
  for (const auto& l : lines) out += row(l);
  return out;
}

/// The text report of a grouped run: the summary, then each group's report.
inline std::string group_text_report(const std::vector<GroupFit>& fits, const std::string& input,
                                     const std::string& group_by, const Preset* preset) {
  std::size_t fitted = 0;
  for (const GroupFit& g : fits) {
    if (g.result) ++fitted;
  }
  std::string out = "gapstiff-calibrate: " + input + ", " + std::to_string(fits.size()) +
                    " groups by '" + group_by + "' (" + std::to_string(fitted) +
                    " fitted), each fitted on its own\n\n";
  out += group_summary(fits, group_by);
  out += "  (flagged: |studentized residual| > " + io::format_significant(outlier_threshold, 2) +
         ", the lines in the file)\n";
  for (const GroupFit& g : fits) {
    out += "\n" + std::string(78, '=') + "\n";
    if (g.result) {
      out += text_report(g.data, *g.result, ReportContext{input, preset, g.name});
    } else {
      out += "gapstiff-calibrate: " + input + ", group '" + g.name + "': not fitted: " + g.failure +
             "\n";
    }
  }
  return out;
}

/// A grouped run as JSON: the input, the grouping column and one entry per group (the fit's
/// json_report with its group, or the group, its rows and why it has no fit).
inline nlohmann::json group_json(const std::vector<GroupFit>& fits, const std::string& input,
                                 const std::string& group_by, const Preset* preset) {
  nlohmann::json groups = nlohmann::json::array();
  for (const GroupFit& g : fits) {
    if (g.result) {
      groups.push_back(json_report(g.data, *g.result, ReportContext{input, preset, g.name}));
    } else {
      groups.push_back({{"group", g.name}, {"rows", g.data.rows.size()}, {"error", g.failure}});
    }
  }
  return {{"input", input}, {"group_by", group_by}, {"groups", groups}};
}

/// The void-ratio functions as the groups' comparisons rank them: per group, each function's
/// AIC above the group's best of the four (dAIC) and its RMSE of ln G, and the one preferred.
inline std::string void_ratio_ranking(const std::vector<GroupComparison>& groups,
                                      const std::string& group_by) {
  const VoidRatioFunction functions[] = {
      VoidRatioFunction::power_law, VoidRatioFunction::hardin_richart_round,
      VoidRatioFunction::hardin_richart_angular, VoidRatioFunction::hardin_1978};
  std::string t = "| " + group_by + " | N |";
  for (const VoidRatioFunction f : functions) t += std::string(" ") + to_string(f) + " |";
  t += " preferred |\n|---|---|---|---|---|---|---|\n";
  for (const GroupComparison& g : groups) {
    const ModelScore* best[4] = {nullptr, nullptr, nullptr, nullptr};
    const ModelScore* top = nullptr;
    for (std::size_t k = 0; k < 4; ++k) {
      for (const ModelScore& s : g.scores) {
        if (s.fitted && s.spec == ModelSpec{functions[k], MixtureLaw::matrix_only}) best[k] = &s;
      }
      if (best[k] && (!top || best[k]->aic < top->aic)) top = best[k];
    }
    t += "| " + g.name + " | " + std::to_string(g.data.rows.size()) + " |";
    for (const ModelScore* s : best) {
      t += s ? " dAIC " + io::format_fixed(s->aic - top->aic, 1) + ", RMSE " +
                   io::format_fixed(s->rmse_ln, 4) + " |"
             : std::string(" - |");
    }
    t += std::string(" ") + (top ? to_string(top->spec.f) : "none fitted") + " |\n";
  }
  return t + "\ndAIC: AIC above the group's best of the four; dAIC > 2: clearly worse.\n";
}

}  // namespace gapstiff::calibration
