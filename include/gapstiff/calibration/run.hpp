/// @file
/// A calibration run as gapstiff-calibrate makes it, from what its options say to its report and
/// its output files, so that a program is option parsing over it: --fix and --preset turned into
/// FitOptions, the outputs checked before any work (picture formats; no output is the input or
/// another output), the data read, the fit or the model comparison, the text report, and every
/// output (JSON, residuals, picture and its script) staged in one io::OutputSet to commit all or
/// none. With a group column (ReadOptions::group_by) every group is fitted or compared on its own:
/// a summary, a report per group, one JSON document with an entry per group, one residual CSV,
/// and one faceted picture of the fits (a panel per group); the comparisons draw a picture per
/// group (FILE-GROUP.svg beside FILE.svg).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/compare.hpp"
#include "gapstiff/calibration/compare_report.hpp"
#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/calibration/fit_card.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/group_plot.hpp"
#include "gapstiff/calibration/group_report.hpp"
#include "gapstiff/calibration/groups.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/calibration/report.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/abaqus_card.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/io/output_set.hpp"
#include "gapstiff/io/picture.hpp"
#include "gapstiff/io/same_file.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::calibration {

/// What one run is asked to do.
struct RunRequest {
  std::string input;  ///< the CSV file
  ReadOptions read{};
  FitOptions fit{};
  const Preset* preset = nullptr;  ///< the Table 2 row shown beside the fit, if any
  bool compare = false;            ///< rank every model (compare.hpp) instead of the fit
  CompareOptions compare_options{};
  std::string json{};          ///< output paths; empty: not asked for
  std::string residuals{};     ///< (not with compare)
  std::string plot{};          ///< FILE.svg or FILE.png; its gnuplot script goes to FILE.gp
  std::string abaqus_props{};  ///< the fit's *USER MATERIAL card (fit_card.hpp; one fit only)
  CardMaterial card{};         ///< the card's material
};

/// What a run leaves: the text for standard output, the outputs to commit (all or none), and
/// notes for standard error (a picture not drawn because gnuplot is missing).
struct RunOutcome {
  std::string report;
  io::OutputSet outputs;
  std::vector<std::string> notes;
};

/// The constant `name` held at `value` (A in SI or A_paper in Table 2's MPa/kPa, alpha, n, eta,
/// phi_tilde) as (its index, its value in SI). Throws input_error(option) quoting `spec` for an
/// unknown name or a value out of the physical range.
inline std::pair<int, double> fixed_constant(std::string name, double value,
                                             const std::string& spec,
                                             const std::string& option = "--fix") {
  double scale = 1.0;
  if (name == "A_paper") {
    name = "A";
    scale = A_printed_to_SI;
  }
  const int k = parameter_index(name);
  if (k < 0) {
    throw input_error(option, "'" + spec + "': unknown parameter '" + name +
                                  "' (A, A_paper, alpha, n, eta, phi_tilde)");
  }
  // Checked as one constant among neutral others, by the core's parameter checks.
  std::array<double, parameter_count> probe{100.0, 1.0, 0.5, 1.0, 0.5};
  probe[static_cast<std::size_t>(k)] = value * scale;
  if (!check_parameters(parameters_of_values(probe, 1e5)).ok()) {
    throw input_error(option, "'" + spec +
                                  "': value out of the physical range (A > 0, alpha >= 0, "
                                  "0 <= n <= 1, eta >= 0, 0 < phi_tilde < 1)");
  }
  return {k, value * scale};
}

/// "name=value" of --fix as (the constant's index, its value in SI), see fixed_constant. Throws
/// input_error("--fix") naming the defect: no '=', an unknown name, not a number, a value out of
/// the physical range.
inline std::pair<int, double> parse_fix(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw input_error("--fix", "'" + spec + "': expected name=value");
  const std::string value = spec.substr(eq + 1);
  double v = 0.0;
  const io::NumberText read = io::read_number(value, v);
  if (read == io::NumberText::empty || read == io::NumberText::not_a_number) {
    throw input_error("--fix", "'" + spec + "': not a number: \"" + value + "\"");
  }
  // a number out of range or not finite is out of the physical range
  return fixed_constant(spec.substr(0, eq),
                        read == io::NumberText::ok ? v : std::numeric_limits<double>::quiet_NaN(),
                        spec);
}

/// The preset as the run's reference (the values unidentifiable constants are held at) and, where
/// the options give none, its particle densities.
inline void use_preset(RunRequest& r, const Preset& preset) {
  r.preset = &preset;
  r.fit.reference = given_values(preset.parameters);
  r.fit.reference_name = "preset " + std::string(preset.key);
  if (!r.read.rho_f) r.read.rho_f = preset.rho_f;
  if (!r.read.rho_a) r.read.rho_a = preset.rho_a;
}

/// The outputs' checks, before any work: the picture's format, no output that is the input or
/// another output, none that cannot be a file (io/same_file.hpp). Throws input_error naming the option.
inline void check_outputs(const RunRequest& r) {
  if (!r.plot.empty() && !plot_format_of(r.plot)) {
    throw input_error("--plot",
                      "'" + r.plot + "': unknown picture format (use a .svg or .png file name)");
  }
  io::check_output_paths({{"the input", r.input}},
                         {{"--json", r.json},
                          {"--residuals", r.residuals},
                          {"--plot", r.plot},
                          {"--plot (its script)", r.plot.empty() ? "" : r.plot + ".gp"},
                          {"--abaqus-props", r.abaqus_props}});
  if (!r.abaqus_props.empty() && (r.compare || !r.read.group_by.empty())) {
    throw input_error("--abaqus-props", std::string("writes the card of one fit: not with ") +
                                            (r.compare ? "--compare" : "--group-by"));
  }
}

/// The comparison's options for these data: the request's, with the phi_tilde the fits would
/// hold (given_phi_tilde: --fix, the data's e_min_a, the preset).
inline CompareOptions comparison_options(const RunRequest& r, const Dataset& data) {
  CompareOptions co = r.compare_options;
  if (const auto given = given_phi_tilde(data, r.fit)) co.phi_tilde = given->value;
  return co;
}

namespace detail {

/// The picture of group `name` beside `plot` (fit.svg -> fit-NAME.svg; in the name, characters
/// other than letters, digits, '.', '-' and '_' become '_'), made unique among `taken`.
inline std::string group_picture_path(const std::string& plot, const std::string& name,
                                      std::vector<std::string>& taken) {
  const auto dot = plot.find_last_of('.');
  std::string slug;
  for (const char c : name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '-' || c == '_';
    slug += keep ? c : '_';
  }
  if (slug.empty()) slug = "group";
  std::string path = plot.substr(0, dot) + "-" + slug + plot.substr(dot);
  for (int k = 2; std::find(taken.begin(), taken.end(), path) != taken.end(); ++k) {
    path = plot.substr(0, dot) + "-" + slug + "-" + std::to_string(k) + plot.substr(dot);
  }
  taken.push_back(path);
  return path;
}

/// The groups' pictures, one per drawn group: their paths, after the outputs' checks against the
/// input and the other outputs. `drawn` says which groups have a picture.
inline std::vector<std::string> group_pictures(const RunRequest& r,
                                               const std::vector<std::string>& names,
                                               const std::vector<bool>& drawn) {
  std::vector<std::string> taken;
  std::vector<std::string> paths(names.size());
  std::vector<io::NamedPath> outputs{{"--json", r.json}, {"--residuals", r.residuals}};
  for (std::size_t g = 0; g < names.size(); ++g) {
    if (!drawn[g]) continue;
    paths[g] = group_picture_path(r.plot, names[g], taken);
    outputs.push_back({"--plot (group " + names[g] + ")", paths[g]});
    outputs.push_back({"--plot (group " + names[g] + ", its script)", paths[g] + ".gp"});
  }
  io::check_output_paths({{"the input", r.input}}, outputs);
  return paths;
}

/// The model comparison's run.
inline RunOutcome run_comparison(const RunRequest& r, const Dataset& data) {
  const CompareOptions co = comparison_options(r, data);
  const std::vector<ModelScore> scores = compare_models(data, co);
  RunOutcome out;
  out.report = comparison_report(r.input, data, scores, co);
  if (!r.plot.empty()) {
    const std::string title = detail::file_name(r.input) + ": the best three models by AIC";
    // the script, and the picture where gnuplot runs (io/picture.hpp)
    const bool drawn =
        io::stage_picture(out.outputs, r.plot, [&](const std::string& to) {
          return comparison_gnuplot_script(data, scores, plot_format(r.plot), to, title);
        }).drawn;
    out.report +=
        drawn ? "\npicture: " + r.plot + " (gnuplot script: " + r.plot + ".gp)\n"
              : "\ngnuplot not found: the picture was NOT drawn; run `gnuplot " + r.plot + ".gp`\n";
  }
  if (!r.json.empty()) {
    out.outputs.add(r.json, comparison_json(r.input, data, scores, co).dump(2) + "\n");
    out.report += "\njson: " + r.json + "\n";
  }
  return out;
}

/// The fit's run.
inline RunOutcome run_fit(const RunRequest& r, const Dataset& data) {
  const FitResult result = calibrate(data, r.fit);
  require_converged(result, r.input);
  const ReportContext ctx{r.input, r.preset};
  RunOutcome out;
  out.report = text_report(data, result, ctx);
  std::vector<std::string> lines;
  if (!r.plot.empty()) {
    const std::string title = detail::file_name(r.input) + " - " + to_string(result.stage) +
                              " fit, N = " + std::to_string(result.goodness.N) +
                              ", RMSE ln G = " + io::format_fixed(result.goodness.rmse_ln, 3) +
                              ", R² = " + io::format_fixed(result.goodness.r2_G, 4);
    if (io::stage_picture(out.outputs, r.plot, [&](const std::string& to) {
          return gnuplot_script(data, result, plot_format(r.plot), to, title);
        }).drawn) {
      lines.push_back("picture: " + r.plot + " (gnuplot script: " + r.plot + ".gp)");
    } else {
      lines.push_back("gnuplot (" + io::gnuplot_program() +
                      ") not found: the picture was NOT drawn; run `gnuplot " + r.plot +
                      ".gp` once gnuplot is installed");
      out.notes.push_back("warning: gnuplot not found; wrote " + r.plot +
                          ".gp (data + script) instead of the picture");
    }
  }
  const std::string json = json_report(data, result, ctx).dump(2) + "\n";
  if (!r.json.empty()) {
    out.outputs.add(r.json, json);
    lines.push_back("json: " + r.json);
  }
  if (!r.abaqus_props.empty()) {
    // The card of the fit file as its readers read it: the same constants, bit for bit.
    const FitFile fit = parse_fit_file(json, r.json.empty() ? r.input : r.json);
    out.outputs.add(r.abaqus_props, io::user_material_card(umat_card(fit, r.card)));
    lines.push_back("Abaqus *USER MATERIAL card: " + r.abaqus_props);
  }
  if (!r.residuals.empty()) {
    out.outputs.add(r.residuals, residual_csv(data, result));
    lines.push_back("residuals: " + r.residuals);
  }
  if (!lines.empty()) out.report += "\nOutputs\n";
  for (const std::string& l : lines) out.report += "  " + l + "\n";
  return out;
}

/// Every group's model comparison: the void-ratio ranking, then each group's comparison (its
/// report, a picture per group, one JSON document with an entry per group).
inline RunOutcome run_group_comparisons(const RunRequest& r, const Dataset& data) {
  const std::string& by = r.read.group_by;
  const CompareOptions co = comparison_options(r, data);
  const std::vector<GroupComparison> groups = compare_groups(data, co);
  RunOutcome out;
  out.report = "gapstiff-calibrate --compare: " + r.input + ", " + std::to_string(groups.size()) +
               " groups by '" + by + "', each compared on its own\n\n" +
               void_ratio_ranking(groups, by);
  for (const GroupComparison& g : groups) {
    out.report += "\n" + std::string(78, '=') + "\n" + by + " " + g.name + ": " +
                  comparison_report(r.input, g.data, g.scores, co);
  }
  std::vector<std::string> lines;
  if (!r.plot.empty()) {
    std::vector<std::string> names;
    names.reserve(groups.size());
    for (const GroupComparison& g : groups) names.push_back(g.name);
    const std::vector<std::string> paths =
        group_pictures(r, names, std::vector<bool>(groups.size(), true));
    bool all_drawn = true;
    for (std::size_t k = 0; k < groups.size(); ++k) {
      const GroupComparison& g = groups[k];
      const std::string title =
          detail::file_name(r.input) + " - " + by + " " + g.name + ": the best three models by AIC";
      const bool drawn =
          io::stage_picture(out.outputs, paths[k], [&](const std::string& to) {
            return comparison_gnuplot_script(g.data, g.scores, plot_format(paths[k]), to, title);
          }).drawn;
      all_drawn = all_drawn && drawn;
      lines.push_back("picture of " + g.name + ": " + (drawn ? paths[k] : paths[k] + ".gp"));
    }
    if (!all_drawn)
      out.notes.emplace_back(
          "warning: gnuplot not found; wrote the .gp scripts instead of pictures");
  }
  if (!r.json.empty()) {
    nlohmann::json entries = nlohmann::json::array();
    for (const GroupComparison& g : groups) {
      nlohmann::json j = comparison_json(r.input, g.data, g.scores, co);
      j["group"] = g.name;
      entries.push_back(std::move(j));
    }
    const nlohmann::json doc = {{"input", r.input}, {"group_by", by}, {"groups", entries}};
    out.outputs.add(r.json, doc.dump(2) + "\n");
    lines.push_back("json: " + r.json);
  }
  if (!lines.empty()) out.report += "\nOutputs\n";
  for (const std::string& l : lines) out.report += "  " + l + "\n";
  return out;
}

/// Every group's fit (see the file comment). Throws input_error when no group can be fitted.
inline RunOutcome run_group_fits(const RunRequest& r, const Dataset& data) {
  const std::string& by = r.read.group_by;
  const std::vector<GroupFit> fits = calibrate_groups(data, r.fit);
  const auto fitted = std::find_if(fits.begin(), fits.end(),
                                   [](const GroupFit& g) { return g.result.has_value(); });
  if (fitted == fits.end()) {
    throw input_error(r.input, "no group by '" + by + "' can be fitted (group '" +
                                   fits.front().name + "': " + fits.front().failure + ")");
  }
  RunOutcome out;
  out.report = group_text_report(fits, r.input, by, r.preset);
  std::vector<std::string> lines;
  if (!r.plot.empty()) {
    const std::string title = detail::file_name(r.input) + ": each " + by + " fitted on its own";
    if (io::stage_picture(out.outputs, r.plot, [&](const std::string& to) {
          return group_gnuplot_script(fits, plot_format(r.plot), to, title);
        }).drawn) {
      lines.push_back("picture: " + r.plot + " (a panel per " + by + "; gnuplot script: " + r.plot +
                      ".gp)");
    } else {
      lines.push_back("gnuplot (" + io::gnuplot_program() +
                      ") not found: the picture was NOT drawn; run `gnuplot " + r.plot + ".gp`");
      out.notes.push_back("warning: gnuplot not found; wrote " + r.plot +
                          ".gp (data + script) instead of the picture");
    }
  }
  if (!r.json.empty()) {
    out.outputs.add(r.json, group_json(fits, r.input, by, r.preset).dump(2) + "\n");
    lines.push_back("json: " + r.json);
  }
  if (!r.residuals.empty()) {
    std::string csv;
    for (const GroupFit& g : fits) {
      if (!g.result) continue;
      std::string part = residual_csv(g.data, *g.result);
      if (!csv.empty()) part.erase(0, part.find('\n') + 1);  // one header
      csv += part;
    }
    out.outputs.add(r.residuals, csv);
    lines.push_back("residuals: " + r.residuals);
  }
  if (!lines.empty()) out.report += "\nOutputs\n";
  for (const std::string& l : lines) out.report += "  " + l + "\n";
  return out;
}

}  // namespace detail

/// Runs the request: checks the outputs, reads the data, fits (or compares), reports. Throws
/// input_error for bad input (file, data the fit cannot support), run_error for a fit that did
/// not converge, output_error when gnuplot fails to draw; nothing is written (commit the
/// outcome's outputs, then print its report).
inline RunOutcome run(const RunRequest& r) {
  check_outputs(r);
  const Dataset data = read_csv(r.input, r.read);
  if (!r.read.group_by.empty()) {
    return r.compare ? detail::run_group_comparisons(r, data) : detail::run_group_fits(r, data);
  }
  return r.compare ? detail::run_comparison(r, data) : detail::run_fit(r, data);
}

}  // namespace gapstiff::calibration
