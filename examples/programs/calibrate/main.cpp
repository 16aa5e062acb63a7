// gapstiff-calibrate: fits A, alpha, n, eta (and phi_tilde when asked) to a CSV of small-strain
// shear moduli and prints a report in the layout of the paper's Table 2.
//
// Exit status: 0 success; 2 bad input (file, options, data that cannot support the fit, or a fit
// that did not converge); 1 an output could not be written. On any failure no output file is
// written (every output is built first, then committed atomically).

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/calibration.hpp"
#include "gapstiff/calibration/compare.hpp"
#include "gapstiff/presets.hpp"

namespace cal = gapstiff::calibration;

namespace {

constexpr int exit_bad_input = 2;
constexpr int exit_output_failed = 1;

int fail(const std::string& msg, int code) {
  std::cerr << "gapstiff-calibrate: " << msg << "\n";
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrates the gap-graded soil stiffness model (A, alpha, n, eta; phi_tilde on request) on "
      "a "
      "CSV of measured small-strain shear moduli, with 95 % confidence intervals.",
      "gapstiff-calibrate"};
  std::string input;
  std::string plot, json_out, residuals_out, preset_key;
  std::string stage = "two-stage";
  std::string loss = "none";
  double loss_scale = 0.1;
  std::vector<std::string> fixes;
  double rho_f = 0.0, rho_a = 0.0;
  bool fit_phi_tilde = false;
  bool compare = false;
  double nu_m = 0.25;
  int max_iterations = 200;
  app.add_option("data", input,
                 "CSV file (see examples/programs/calibrate/README.md for the columns)")
      ->required();
  app.add_option("--plot", plot,
                 "draw measured-vs-predicted and G-vs-phi_a into FILE.svg or FILE.png (gnuplot)");
  app.add_option("--json", json_out, "write every result as JSON to FILE");
  app.add_option("--residuals", residuals_out, "write the per-row residuals as CSV to FILE");
  app.add_option("--stage", stage, "two-stage (matrix, then structure; the paper's §7) or joint")
      ->check(CLI::IsMember({"two-stage", "joint"}));
  app.add_option("--loss", loss, "none, huber or cauchy (robust to outliers)")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}));
  app.add_option("--loss-scale", loss_scale,
                 "residual in ln G where the robust loss starts (default 0.1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fix", fixes,
                 "hold a constant: A=VALUE (SI, dimensionless), A_paper=VALUE (Table 2's MPa/kPa), "
                 "alpha=, n=, eta=, phi_tilde= (repeatable)");
  app.add_option("--rho-f", rho_f,
                 "particle density of the fines, kg/m3 (when the CSV has no rho_f)")
      ->check(CLI::PositiveNumber);
  app.add_option("--rho-a", rho_a,
                 "particle density of the aggregates, kg/m3 (when the CSV has no rho_a)")
      ->check(CLI::PositiveNumber);
  std::vector<std::string> only_columns;
  app.add_option("--columns", only_columns,
                 "read only these columns and ignore the others (comma-separated), e.g. "
                 "e,psi_a,sigma3_kPa,G_MPa,mu_sigma for a gapstiff-dem-series CSV")
      ->delimiter(',');
  app.add_option("--preset", preset_key,
                 "Table 2 row to compare with and to fall back on for constants the data cannot "
                 "identify: dem-spherical, dem-natural, gonzalez-hurtado-newson, ruan-et-al");
  app.add_flag("--compare", compare,
               "fit every model combination (4 void-ratio functions x 6 mixture laws) on the same "
               "data and rank them by AIC");
  app.add_option("--nu-m", nu_m,
                 "matrix Poisson's ratio for Mori-Tanaka / self-consistent (--compare)")
      ->check(CLI::Range(0.0, 0.4999))
      ->capture_default_str();
  app.add_flag("--fit-phi-tilde", fit_phi_tilde,
               "estimate phi_tilde too (only if the data identify it)");
  app.add_option("--max-iterations", max_iterations,
                 "Ceres iteration limit per stage (default 200)")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_bad_input;
  }

  try {
    cal::FitOptions options;
    options.stage = stage == "joint" ? cal::Stage::joint : cal::Stage::two_stage;
    options.loss = loss == "huber"    ? cal::LossKind::huber
                   : loss == "cauchy" ? cal::LossKind::cauchy
                                      : cal::LossKind::none;
    options.loss_scale = loss_scale;
    options.fit_phi_tilde = fit_phi_tilde;
    options.max_iterations = max_iterations;
    const gapstiff::Preset* preset = nullptr;
    if (!preset_key.empty()) {
      preset = gapstiff::presets::find(preset_key);
      if (!preset) {
        return fail("--preset " + preset_key +
                        ": unknown preset (dem-spherical, dem-natural, gonzalez-hurtado-newson, "
                        "ruan-et-al)",
                    exit_bad_input);
      }
      const auto& p = preset->parameters;
      options.reference = {p.A, p.alpha, p.n, p.eta, p.phi_tilde};
      options.reference_name = "preset " + std::string(preset->key);
    }
    for (const std::string& f : fixes) {
      const auto eq = f.find('=');
      if (eq == std::string::npos)
        return fail("--fix " + f + ": expected name=value", exit_bad_input);
      std::string name = f.substr(0, eq);
      const std::string value = f.substr(eq + 1);
      double scale = 1.0;
      if (name == "A_paper") {
        name = "A";
        scale = gapstiff::A_printed_to_SI;
      }
      const int k = cal::parameter_index(name);
      if (k < 0) {
        return fail("--fix " + f + ": unknown parameter '" + name +
                        "' (A, A_paper, alpha, n, eta, phi_tilde)",
                    exit_bad_input);
      }
      double v = 0.0;
      try {
        std::size_t used = 0;
        v = std::stod(value, &used);
        if (used != value.size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        return fail("--fix " + f + ": not a number: \"" + value + "\"", exit_bad_input);
      }
      const gapstiff::Parameters<double> probe{k == 0 ? v * scale : 100.0, k == 1 ? v : 1.0,
                                               k == 2 ? v : 0.5, k == 3 ? v : 1.0,
                                               k == 4 ? v : 0.5};
      const gapstiff::Diagnostic d = gapstiff::check_parameters(probe);
      if (!std::isfinite(v) || !d.ok()) {
        return fail("--fix " + f +
                        ": value out of the physical range (A > 0, alpha >= 0, "
                        "0 <= n <= 1, eta >= 0, 0 < phi_tilde < 1)",
                    exit_bad_input);
      }
      options.fixed[static_cast<std::size_t>(k)] = v * scale;
    }
    std::optional<cal::PlotFormat> plot_format;
    if (!plot.empty()) plot_format = cal::plot_format(plot);

    cal::ReadOptions read;
    read.only_columns = only_columns;
    if (rho_f > 0.0)
      read.rho_f = rho_f;
    else if (preset)
      read.rho_f = preset->rho_f;
    if (rho_a > 0.0)
      read.rho_a = rho_a;
    else if (preset)
      read.rho_a = preset->rho_a;
    const cal::Dataset data = cal::read_csv(input, read);
    if (compare) {
      cal::CompareOptions co;
      co.nu_m = nu_m;
      if (options.fixed[4])
        co.phi_tilde = *options.fixed[4];
      else if (data.e_min_a)
        co.phi_tilde = 1.0 / (1.0 + *data.e_min_a);
      else if (preset)
        co.phi_tilde = preset->parameters.phi_tilde;
      const auto scores = cal::compare_models(data, co);
      std::printf(
          "gapstiff-calibrate --compare: %s\n%zu rows; residual ln G; nu_m = %g; phi_tilde = "
          "%.4g\n\n%s",
          input.c_str(), data.rows.size(), nu_m, co.phi_tilde.value_or(std::nan("")),
          cal::comparison_table(scores).c_str());
      std::printf(
          "\nAIC = N ln(RSS/N) + 2(k + 1), BIC = N ln(RSS/N) + (k + 1) ln N; dAIC > 2: "
          "clearly worse than the best.\n");
      if (!plot.empty()) {
        const std::string title = input.substr(input.find_last_of('/') == std::string::npos
                                                   ? 0
                                                   : input.find_last_of('/') + 1) +
                                  ": the best three models by AIC";
        const std::string script = cal::comparison_gnuplot_script(data, scores, plot, title);
        if (cal::gnuplot_available()) {
          try {
            const std::string tmp =
                cal::render_script_to_temporary(plot, [&](const std::string& out) {
                  return cal::comparison_gnuplot_script(data, scores, out, title);
                });
            gapstiff::io::write_file_atomically(plot + ".gp", script);
            if (std::rename(tmp.c_str(), plot.c_str()) != 0) {
              std::remove(tmp.c_str());
              return fail("cannot rename the picture onto " + plot, exit_output_failed);
            }
            std::printf("\npicture: %s (gnuplot script: %s.gp)\n", plot.c_str(), plot.c_str());
          } catch (const std::exception& e) {
            return fail(e.what(), exit_output_failed);
          }
        } else {
          gapstiff::io::write_file_atomically(plot + ".gp", script);
          std::printf("\ngnuplot not found: the picture was NOT drawn; run `gnuplot %s.gp`\n",
                      plot.c_str());
        }
      }
      return 0;
    }
    const cal::FitResult result = cal::calibrate(data, options);
    if (!result.converged) {
      return fail(input + ": " + result.failure + "; no result is reported", exit_bad_input);
    }

    // Build every output before writing any.
    const cal::ReportContext ctx{input, preset};
    const std::string report = cal::text_report(data, result, ctx);
    std::string json_text, residual_text, plot_script, plot_tmp;
    if (!json_out.empty()) json_text = cal::json_report(data, result, ctx).dump(2) + "\n";
    if (!residuals_out.empty()) residual_text = cal::residual_csv(data, result);
    std::string plot_note;
    if (!plot.empty()) {
      std::string base = input.substr(
          input.find_last_of('/') == std::string::npos ? 0 : input.find_last_of('/') + 1);
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s - %s fit, N = %zu, RMSE ln G = %.3f, R² = %.4f",
                    base.c_str(), cal::to_string(result.stage), result.goodness.N,
                    result.goodness.rmse_ln, result.goodness.r2_G);
      plot_script = cal::gnuplot_script(data, result, plot, buf);
      if (cal::gnuplot_available()) {
        try {
          plot_tmp = cal::render_plot_to_temporary(data, result, plot, buf);
          plot_note = "picture: " + plot + " (gnuplot script: " + plot + ".gp)";
        } catch (const std::exception& e) {
          return fail(e.what(), exit_output_failed);
        }
      } else {
        plot_note = "gnuplot (" + cal::gnuplot_command() +
                    ") not found: the picture was NOT drawn; "
                    "run `gnuplot " +
                    plot + ".gp` once gnuplot is installed";
      }
    }
    // Commit: every output to a temporary next to it, then rename them all into place, so a
    // failure leaves none of them (not one of several).
    std::vector<std::pair<std::string, std::string>> staged;  // temporary, final
    auto unstage = [&] {
      for (const auto& t : staged) std::remove(t.first.c_str());
      if (!plot_tmp.empty()) std::remove(plot_tmp.c_str());
    };
    try {
      auto stage_file = [&](const std::string& path, const std::string& text) {
        const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
        gapstiff::io::write_file_atomically(tmp, text);
        staged.emplace_back(tmp, path);
      };
      if (!json_out.empty()) stage_file(json_out, json_text);
      if (!residuals_out.empty()) stage_file(residuals_out, residual_text);
      if (!plot.empty()) stage_file(plot + ".gp", plot_script);
      if (!plot_tmp.empty()) staged.emplace_back(plot_tmp, plot);
      for (const auto& t : staged) {
        if (std::rename(t.first.c_str(), t.second.c_str()) != 0) {
          throw gapstiff::output_error("cannot rename '" + t.first + "' to '" + t.second +
                                       "': " + std::strerror(errno));
        }
      }
    } catch (const std::exception& e) {
      unstage();
      return fail(e.what(), exit_output_failed);
    }
    std::cout << report;
    if (!plot_note.empty() || !json_out.empty() || !residuals_out.empty())
      std::cout << "\nOutputs\n";
    if (!plot_note.empty()) std::cout << "  " << plot_note << "\n";
    if (!json_out.empty()) std::cout << "  json: " << json_out << "\n";
    if (!residuals_out.empty()) std::cout << "  residuals: " << residuals_out << "\n";
    if (!plot.empty() && plot_tmp.empty()) {
      std::cerr << "gapstiff-calibrate: warning: gnuplot not found; wrote " << plot
                << ".gp (data + script) instead of the picture\n";
    }
    return 0;
  } catch (const gapstiff::input_error& e) {
    return fail(e.what(), exit_bad_input);
  } catch (const gapstiff::invalid_state& e) {
    return fail(input + ": error: " + e.what(), exit_bad_input);
  } catch (const gapstiff::output_error& e) {
    return fail(e.what(), exit_output_failed);
  }
}
