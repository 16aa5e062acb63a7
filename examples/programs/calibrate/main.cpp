// gapstiff-calibrate: fits A, alpha, n, eta (and phi_tilde when asked) to a CSV of small-strain
// shear moduli and prints a report in the layout of the paper's Table 2; or, with --compare,
// ranks the paper's model among the alternatives; with --group-by, for each group on its own. Option parsing over calibration/run.hpp.
//
// Exit status (common/cli_options.hpp): 0 success; 1 a fit that did not converge; 2 bad input
// (file, options, data that cannot support the fit); 4 an output could not be written. On any
// failure no output file is written (every output is built first, then committed together).

#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "../common/cli_options.hpp"
#include "gapstiff/calibration/run.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/named_preset.hpp"
#include "gapstiff/presets.hpp"

namespace cal = gapstiff::calibration;

namespace {

using gapstiff::cli::exit_bad_input;
using gapstiff::cli::exit_run_failed;
using gapstiff::cli::exit_write_failed;

int fail(const std::string& msg, int code) {
  std::cerr << "gapstiff-calibrate: " << msg << "\n";
  return code;
}

/// Refuses an option that the run would not use (given with --compare, or without it).
void refuse_unused(const CLI::App& app, bool compare) {
  const char* const fit_only[] = {"--residuals", "--stage", "--loss", "--loss-scale",
                                  "--fit-phi-tilde"};
  for (const char* option : fit_only) {
    if (compare && app.count(option) > 0) {
      throw gapstiff::input_error(option,
                                  "is not used by --compare (it ranks the models on "
                                  "the data; give it without --compare)");
    }
  }
  if (!compare && app.count("--nu-m") > 0) {
    throw gapstiff::input_error("--nu-m",
                                "is used by --compare only (the Mori-Tanaka and "
                                "self-consistent models)");
  }
}

/// The card's material options: each needed by --abaqus-props and used by it only.
void check_card_options(const CLI::App& app) {
  const bool card = app.count("--abaqus-props") > 0;
  for (const char* option : {"--psi-a", "--nu", "--e0", "--rule"}) {
    if (!card && app.count(option) > 0) {
      throw gapstiff::input_error(option, "is used by --abaqus-props only (the card's material)");
    }
  }
  const std::pair<const char*, const char*> needed[] = {{"--psi-a", "the coarse mass fraction"},
                                                        {"--nu", "Poisson's ratio"},
                                                        {"--e0", "the void ratio at zero strain"}};
  for (const auto& [option, what] : needed) {
    if (card && app.count(option) == 0) {
      throw gapstiff::input_error(
          option, std::string("is needed by --abaqus-props (") + what + " of the card's material)");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrates the gap-graded soil stiffness model (A, alpha, n, eta; phi_tilde on request) on "
      "a CSV of measured small-strain shear moduli, with 95 % confidence intervals.",
      "gapstiff-calibrate"};
  cal::RunRequest request;
  std::string preset_key;
  std::string stage = "two-stage";
  std::string loss = "none";
  std::vector<std::string> fixes;
  double rho_f = 0.0;
  double rho_a = 0.0;
  app.add_option("data", request.input,
                 "CSV file (see examples/programs/calibrate/README.md for the columns)")
      ->required();
  app.add_option("--plot", request.plot,
                 "draw measured-vs-predicted and G-vs-phi_a into FILE.svg or FILE.png (gnuplot)");
  app.add_option("--json", request.json, "write every result as JSON to FILE");
  app.add_option("--residuals", request.residuals, "write the per-row residuals as CSV to FILE");
  app.add_option("--stage", stage, "two-stage (matrix, then structure; the paper's §7) or joint")
      ->check(CLI::IsMember({"two-stage", "joint"}));
  app.add_option("--loss", loss, "none, huber or cauchy (robust to outliers)")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}));
  app.add_option("--loss-scale", request.fit.loss_scale,
                 "residual in ln G where the robust loss starts (default 0.1)")
      ->check(gapstiff::cli::real(gapstiff::io::RealRange::positive()));
  app.add_option("--fix", fixes,
                 "hold a constant: A=VALUE (SI, dimensionless), A_paper=VALUE (Table 2's MPa/kPa), "
                 "alpha=, n=, eta=, phi_tilde= (repeatable)");
  app.add_option("--rho-f", rho_f,
                 "particle density of the fines, kg/m3 (when the CSV has no rho_f)")
      ->check(gapstiff::cli::real(gapstiff::io::RealRange::positive()));
  app.add_option("--rho-a", rho_a,
                 "particle density of the aggregates, kg/m3 (when the CSV has no rho_a)")
      ->check(gapstiff::cli::real(gapstiff::io::RealRange::positive()));
  app.add_option("--columns", request.read.only_columns,
                 "read only these columns and ignore the others (comma-separated); a "
                 "gapstiff-dem-series CSV needs none")
      ->delimiter(',');
  app.add_option("--group-by", request.read.group_by,
                 "fit (or, with --compare, compare) each group of rows on its own: COLUMN is the "
                 "column whose text is a row's group (e.g. material, or group); a summary, a "
                 "report and a picture (FILE-GROUP.svg) per group, one JSON entry per group");
  app.add_option("--preset", preset_key,
                 "Table 2 row to compare with and to fall back on for constants the data cannot "
                 "identify: dem-spherical, dem-natural, gonzalez-hurtado-newson, ruan-et-al");
  app.add_flag("--compare", request.compare,
               "fit every model combination (4 void-ratio functions x 6 mixture laws) on the same "
               "data and rank them by AIC (with --json: every model's score as JSON)");
  app.add_option("--nu-m", request.compare_options.nu_m,
                 "matrix Poisson's ratio for Mori-Tanaka / self-consistent (--compare)")
      ->check(gapstiff::cli::real(gapstiff::io::RealRange{0.0, 0.5, false, true}))
      ->capture_default_str();
  app.add_flag("--fit-phi-tilde", request.fit.fit_phi_tilde,
               "estimate phi_tilde too (only if the data identify it)");
  app.add_option("--abaqus-props", request.abaqus_props,
                 "write the fit's Abaqus *USER MATERIAL card for libgapstiff_umat (its 12 PROPS, "
                 "a comment per constant) to FILE; needs --psi-a, --nu, --e0");
  using gapstiff::io::RealRange;
  app.add_option("--psi-a", request.card.psi_a,
                 "coarse mass fraction of the card's material (--abaqus-props)")
      ->check(gapstiff::cli::real(RealRange{0.0, 1.0, false, true}));
  app.add_option("--nu", request.card.nu, "Poisson's ratio of the card's material (--abaqus-props)")
      ->check(gapstiff::cli::real(RealRange::open(-1.0, 0.5)));
  app.add_option("--e0", request.card.e0,
                 "void ratio at zero strain of the card's material (--abaqus-props)")
      ->check(gapstiff::cli::real(RealRange::positive()));
  std::string rule = "midpoint";
  app.add_option("--rule", rule,
                 "the card's integration rule: forward-euler, midpoint (default) or backward-euler "
                 "(--abaqus-props)")
      ->check(CLI::IsMember({"forward-euler", "midpoint", "backward-euler"}));
  app.add_option("--max-iterations", request.fit.max_iterations,
                 "Ceres iteration limit per stage or model (default 200)")
      ->check(gapstiff::cli::count({0, 1000000}));
  if (const int rc = gapstiff::cli::parse(app, argc, argv, "gapstiff-calibrate"); rc >= 0) {
    return rc;
  }

  try {
    refuse_unused(app, request.compare);
    check_card_options(app);
    request.card.rule = rule == "forward-euler"    ? gapstiff::Integration::forward_euler
                        : rule == "backward-euler" ? gapstiff::Integration::backward_euler
                                                   : gapstiff::Integration::midpoint;
    request.card.rule_source = app.count("--rule") > 0 ? "--rule" : "--rule (its default)";
    request.fit.stage = stage == "joint" ? cal::Stage::joint : cal::Stage::two_stage;
    request.fit.loss = loss == "huber"    ? cal::LossKind::huber
                       : loss == "cauchy" ? cal::LossKind::cauchy
                                          : cal::LossKind::none;
    if (request.fit.loss == cal::LossKind::none && app.count("--loss-scale") > 0) {
      throw gapstiff::input_error("--loss-scale",
                                  "has no effect with --loss none (give --loss huber or cauchy)");
    }
    request.compare_options.max_iterations = request.fit.max_iterations;
    if (rho_f > 0.0) request.read.rho_f = rho_f;
    if (rho_a > 0.0) request.read.rho_a = rho_a;
    if (!preset_key.empty())
      cal::use_preset(request, gapstiff::io::find_preset(preset_key, "--preset"));
    for (const std::string& f : fixes) {
      const auto [k, value] = cal::parse_fix(f);
      if (request.compare && k != cal::phi_tilde_index) {
        throw gapstiff::input_error("--fix", "'" + f +
                                                 "': --compare holds phi_tilde only (it fits "
                                                 "every other constant of every model)");
      }
      request.fit.fixed[static_cast<std::size_t>(k)] = value;
    }
    cal::RunOutcome outcome = cal::run(request);
    outcome.outputs.commit();
    std::cout << outcome.report;
    for (const std::string& note : outcome.notes)
      std::cerr << "gapstiff-calibrate: " << note << "\n";
    return 0;
  } catch (const gapstiff::output_error& e) {
    return fail(e.what(), exit_write_failed);
  } catch (const gapstiff::invalid_state& e) {
    return fail(request.input + ": error: " + e.what(), exit_bad_input);
  } catch (const gapstiff::run_error& e) {  // a fit that did not converge
    return fail(e.what(), exit_run_failed);
  } catch (const std::exception& e) {  // input_error
    return fail(e.what(), exit_bad_input);
  }
}
