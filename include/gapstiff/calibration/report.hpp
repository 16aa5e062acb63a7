/// @file
/// Reports of a FitResult: a text table in the layout of the paper's Table 2 (with intervals,
/// correlations, goodness of fit, solver summary and warnings), a JSON document with everything,
/// and a per-row residual CSV.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit_file.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/outliers.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/io/columns.hpp"
#include "gapstiff/io/csv.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/presets.hpp"

namespace gapstiff::calibration {

namespace detail {

/// A correlation as the report prints it: three decimals and a sign ("+0.081", "-0.998").
inline std::string signed_correlation(double c) {
  const std::string digits = io::format_fixed(c, 3);
  return std::signbit(c) ? digits : "+" + digits;
}

/// The name of a file without its folder.
inline std::string file_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace detail

/// What to say about the input in the report.
struct ReportContext {
  std::string input;               ///< file name
  const Preset* preset = nullptr;  ///< Table 2 row to compare with, if any
  std::string group{};             ///< the group the fit is of, if the file has several
};

/// The text report (several lines, ends with a newline).
inline std::string text_report(const Dataset& data, const FitResult& r, const ReportContext& ctx) {
  const auto num = [](double x, int digits = 4) { return io::format_or_dash(x, digits); };
  const auto pad = [](std::string text, std::size_t w) {
    return io::pad_right(std::move(text), w);
  };
  const auto lpad = [](std::string text, std::size_t w) {
    return io::pad_left(std::move(text), w);
  };
  std::string out;
  const std::size_t nm = data.matrix_rows();
  out += "gapstiff-calibrate: " + ctx.input +
         (ctx.group.empty() ? std::string() : ", group '" + ctx.group + "'") + "\n";
  out += std::to_string(data.rows.size()) + " rows (" + std::to_string(nm) + " pure fines, " +
         std::to_string(data.rows.size() - nm) + " mixtures); " + to_string(r.stage) +
         " fit; loss " + to_string(r.loss) + "\n";
  if (!data.columns.empty()) {
    std::string cols;
    for (const std::string& c : data.columns) cols += (cols.empty() ? "" : ", ") + c;
    out += "  columns: " + cols + "\n";
  }
  if (!data.modulus_from.empty()) out += "  modulus: " + data.modulus_from + "\n";
  for (const auto& s : r.stages) {
    std::string f;
    for (int k : s.free)
      f += std::string(f.empty() ? "" : ", ") + parameter_names[static_cast<std::size_t>(k)];
    out += "  " + pad(s.name + " stage:", 18) + std::to_string(s.rows) +
           " rows, free: " + (f.empty() ? "none" : f) + "\n";
  }
  const int pct = static_cast<int>(std::lround(100.0 * r.confidence));
  out += "\nParameters (Table 2 layout; " + std::to_string(pct) +
         " % confidence intervals from Student's t)\n";
  out += "  " + pad("parameter", 22) + lpad("estimate", 10) + "   " +
         pad(std::to_string(pct) + " % interval", 24) + lpad("std. error", 11) + "   " +
         (ctx.preset ? pad("Table 2", 9) : std::string()) + "status\n";
  struct Row {
    const char* label;
    int k;
    double scale;
  };
  const Row rows[] = {{"eta", eta_index, 1.0},
                      {"A (paper, MPa/kPa)", ln_A, 1.0 / A_printed_to_SI},
                      {"A (SI, G_m/sigma_r)", ln_A, 1.0},
                      {"alpha", alpha_index, 1.0},
                      {"n", n_index, 1.0},
                      {"phi_tilde", phi_tilde_index, 1.0}};
  for (const Row& row : rows) {
    const Estimate& e = r.parameters[static_cast<std::size_t>(row.k)];
    std::string interval =
        e.has_interval() ? "[" + num(e.lower * row.scale) + ", " + num(e.upper * row.scale) + "]"
                         : std::string("-");
    std::string ref;
    if (ctx.preset) {
      const double v = values_of(ctx.preset->parameters)[static_cast<std::size_t>(row.k)];
      ref = pad(num(v * row.scale, 3), 9);
    }
    std::string status = to_string(e.status);
    if (!e.note.empty()) status += ": " + e.note;
    out += "  " + pad(row.label, 22) + lpad(num(e.value * row.scale), 10) + "   ";
    out += pad(interval, 24) + lpad(num(e.se * row.scale, 3), 11) + "   ";
    out += ref + status + "\n";
  }

  // Table 2 row itself; the first column as wide as its longest name.
  const std::string this_fit =
      "this fit (" + (ctx.group.empty() ? detail::file_name(ctx.input) : ctx.group) + ")";
  std::size_t source_width = std::max<std::size_t>(40, this_fit.size() + 2);
  if (ctx.preset) source_width = std::max(source_width, ctx.preset->source.size() + 2);
  out += "\n  " + pad("Sources", source_width) + pad("eta", 8) + pad("A", 8) + pad("alpha", 8) +
         pad("n", 8) + "phi_tilde\n";
  auto t2 = [&](const std::string& name, double eta, double A, double alpha, double n, double pt) {
    out += "  " + pad(name, source_width) + pad(num(eta, 3), 8) + pad(num(A, 2), 8) +
           pad(num(alpha, 2), 8) + pad(num(n, 2), 8) + num(pt, 2) + "\n";
  };
  const auto& P = r.parameters;
  t2(this_fit, P[eta_index].value, P[ln_A].value / A_printed_to_SI, P[alpha_index].value,
     P[n_index].value, P[phi_tilde_index].value);
  if (ctx.preset) {
    const auto& p = ctx.preset->parameters;
    t2(std::string(ctx.preset->source), p.eta, ctx.preset->A_printed, p.alpha, p.n, p.phi_tilde);
  }

  // Correlations.
  std::vector<int> ci;
  for (int k = 0; k < parameter_count; ++k) {
    if (r.parameters[static_cast<std::size_t>(k)].has_interval()) ci.push_back(k);
  }
  if (ci.size() >= 2) {
    out += "\nCorrelation matrix (of ln A, alpha, n, eta, phi_tilde)\n  " + pad("", 11);
    for (int k : ci)
      out += lpad(k == ln_A ? "ln A" : parameter_names[static_cast<std::size_t>(k)], 10);
    out += "\n";
    for (int i : ci) {
      out += "  " + pad(i == ln_A ? "ln A" : parameter_names[static_cast<std::size_t>(i)], 11);
      for (int j : ci) {
        const double c = r.correlation(i, j);
        out += lpad(std::isfinite(c) ? detail::signed_correlation(c) : std::string("-"), 10);
      }
      out += "\n";
    }
  }

  const Goodness& g = r.goodness;
  out += "\nGoodness of fit (all rows, final constants)\n";
  out += "  N = " + std::to_string(g.N) + ", RMSE of ln G = " + num(g.rmse_ln, 3) +
         ", R^2 of G = " + num(g.r2_G, 5) +
         ", max |relative error| = " + num(100.0 * g.max_relative_error, 3) + " % (line " +
         std::to_string(data.rows[g.max_relative_row].line) + ")\n";
  const std::vector<std::size_t> flagged = outlier_rows(r);
  out += "\nOutliers (|studentized residual| > " + num(outlier_threshold, 2) + "): " +
         (flagged.empty() ? std::string("none") : std::to_string(flagged.size()) + " row(s)") +
         "\n";
  for (const std::size_t i : flagged) {
    const RowResult& rr = r.rows[i];
    out += "  line " + std::to_string(rr.line) + ": G = " + num(data.rows[i].G / 1e6, 4) +
           " MPa, model " + num(rr.G_model / 1e6, 4) + " MPa, ln G residual " +
           io::format_fixed(rr.residual_ln, 3) + ", studentized " +
           io::format_fixed(rr.studentized, 2) + "\n";
  }
  out += "\nSolver (Ceres, DENSE_QR, closed-form start)\n";
  for (const auto& s : r.stages) {
    out += "  " + pad(s.name, 10) + " " + lpad(std::to_string(s.iterations), 3) + " iterations, " +
           io::format_fixed(1e3 * s.seconds, 3) + " ms, dof " + std::to_string(s.dof) +
           ", s = " + num(std::sqrt(s.s2), 3) + ": " + s.termination + "\n";
  }
  if (!data.warnings.empty() || !r.warnings.empty()) {
    out += "\nWarnings\n";
    for (const auto& w : data.warnings) out += "  WARNING: " + w + "\n";
    for (const auto& w : r.warnings) out += "  WARNING: " + w + "\n";
  }
  return out;
}

namespace detail {

/// The particle densities rho_f and rho_a of the rows, each where every row has the same.
inline std::pair<std::optional<double>, std::optional<double>> common_densities(const Dataset& d) {
  std::optional<double> f, a;
  if (d.rows.empty()) return {f, a};
  f = d.rows.front().rho_f;
  a = d.rows.front().rho_a;
  for (const Measurement& m : d.rows) {
    if (f && m.rho_f != *f) f.reset();
    if (a && m.rho_a != *a) a.reset();
  }
  return {f, a};
}

}  // namespace detail

/// Everything as JSON: the fit file (fit_file.hpp; its schema in
/// examples/programs/calibrate/README.md), which the programs that use a fit read back.
inline nlohmann::json json_report(const Dataset& data, const FitResult& r,
                                  const ReportContext& ctx) {
  using nlohmann::json;
  auto fin = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["schema"] = std::string(fit_schema_name);
  j["version"] = fit_schema_version;
  j["input"] = ctx.input;
  if (!ctx.group.empty()) j["group"] = ctx.group;
  j["rows"] = data.rows.size();
  j["matrix_rows"] = data.matrix_rows();
  j["columns"] = data.columns;
  j["modulus_from"] = data.modulus_from;
  j["stage"] = to_string(r.stage);
  j["loss"] = to_string(r.loss);
  j["converged"] = r.converged;
  j["confidence"] = r.confidence;
  if (ctx.preset) j["preset"] = std::string(ctx.preset->key);
  json params = json::object();
  for (int k = 0; k < parameter_count; ++k) {
    const Estimate& e = r.parameters[static_cast<std::size_t>(k)];
    json p;
    p["value"] = fin(e.value);
    p["status"] = to_string(e.status);
    p["note"] = e.note;
    p["std_error"] = fin(e.se);
    p["interval"] = json::array({fin(e.lower), fin(e.upper)});
    p["interval_dof"] = fin(e.dof);
    if (k == ln_A) {
      p["unit"] = "dimensionless (G_m / sigma_r, sigma_r = 100 kPa)";
      p["value_paper_MPa_per_kPa"] = fin(e.value / A_printed_to_SI);
      p["interval_paper_MPa_per_kPa"] =
          json::array({fin(e.lower / A_printed_to_SI), fin(e.upper / A_printed_to_SI)});
    }
    params[parameter_names[static_cast<std::size_t>(k)]] = p;
  }
  j["parameters"] = params;
  json corr = json::array();
  json cov = json::array();
  for (int i = 0; i < 5; ++i) {
    json ci = json::array(), vi = json::array();
    for (int k = 0; k < 5; ++k) {
      ci.push_back(fin(r.correlation(i, k)));
      vi.push_back(r.covariance(i, k));
    }
    corr.push_back(ci);
    cov.push_back(vi);
  }
  j["correlation"] = {{"names", theta_names}, {"matrix", corr}};
  j["covariance"] = {{"names", theta_names}, {"matrix", cov}};
  j["sigma_r_Pa"] = r.sigma_r;
  const bool has_dof = r.residual_dof > 0;
  j["prediction"] = {
      {"residual_variance", fin(r.residual_variance)},
      {"dof", r.residual_dof},
      {"t_quantile",
       has_dof ? fin(student_t_quantile(0.5 + 0.5 * r.confidence, r.residual_dof)) : json()}};
  const auto [rho_f, rho_a] = detail::common_densities(data);
  j["densities"] = {{"rho_f", rho_f ? json(*rho_f) : json()},
                    {"rho_a", rho_a ? json(*rho_a) : json()}};
  j["goodness"] = {{"N", r.goodness.N},
                   {"rmse_ln_G", r.goodness.rmse_ln},
                   {"r2_G", fin(r.goodness.r2_G)},
                   {"max_relative_error", r.goodness.max_relative_error},
                   {"max_relative_error_line", data.rows[r.goodness.max_relative_row].line}};
  json stages = json::array();
  for (const auto& s : r.stages) {
    json f = json::array();
    for (int k : s.free) f.push_back(parameter_names[static_cast<std::size_t>(k)]);
    stages.push_back({{"name", s.name},
                      {"rows", s.rows},
                      {"free", f},
                      {"converged", s.converged},
                      {"termination", s.termination},
                      {"iterations", s.iterations},
                      {"seconds", s.seconds},
                      {"cost", s.cost},
                      {"dof", s.dof},
                      {"residual_variance", fin(s.s2)},
                      {"t_quantile", fin(s.t_quantile)}});
  }
  j["stages"] = stages;
  json warn = json::array();
  for (const auto& w : data.warnings) warn.push_back(w);
  for (const auto& w : r.warnings) warn.push_back(w);
  j["warnings"] = warn;
  json rows = json::array();
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const Measurement& m = data.rows[i];
    const RowResult& rr = r.rows[i];
    rows.push_back({{"line", m.line},
                    {"group", m.group},
                    {"e", m.e},
                    {"e_m", m.e_m()},
                    {"psi_a", m.psi_a},
                    {"phi_a", m.phi_a()},
                    {"sigma3_Pa", m.sigma3},
                    {"G_Pa", m.G},
                    {"G_model_Pa", rr.G_model},
                    {"residual_ln", rr.residual_ln},
                    {"relative_error", rr.relative_error},
                    {"used_in", rr.used_in},
                    {"leverage", rr.leverage},
                    {"studentized", fin(rr.studentized)}});
  }
  j["residuals"] = rows;
  json outliers = json::array();
  for (const std::size_t i : outlier_rows(r)) {
    outliers.push_back({{"line", r.rows[i].line},
                        {"studentized", r.rows[i].studentized},
                        {"residual_ln", r.rows[i].residual_ln}});
  }
  j["outliers"] = {{"threshold", outlier_threshold}, {"rows", outliers}};
  j["checksum"] = fit_checksum(j);
  return j;
}

/// Per-row residuals as CSV (io::residual_columns).
inline std::string residual_csv(const Dataset& data, const FitResult& r) {
  std::string out;
  for (const io::Column& c : io::residual_columns) {
    if (!out.empty()) out += ',';
    out += c.name;
  }
  out += '\n';
  const auto g10 = [](double x) { return io::format_significant(x, 10); };
  const auto e6 = [](double x) { return io::format_exponent(x, 6); };
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const Measurement& m = data.rows[i];
    const RowResult& rr = r.rows[i];
    out += std::to_string(m.line) + ',' + io::csv_field(m.group) + ',' + g10(m.e) + ',' +
           g10(m.e_m()) + ',' + g10(m.psi_a) + ',' + g10(m.phi_a()) + ',' + g10(m.sigma3 / 1e3) +
           ',' + g10(m.G / 1e6) + ',' + g10(rr.G_model / 1e6) + ',' + e6(rr.residual_ln) + ',' +
           e6(rr.relative_error) + ',' + rr.used_in + '\n';
  }
  return out;
}

}  // namespace gapstiff::calibration
