// gapstiff-evaluate: the homogenized small-strain shear modulus (Eq. 12 + 17) for one state given
// on the command line, or for every row of a CSV of states.
//
//   gapstiff-evaluate --preset dem-spherical --e 0.517 --psi-a 0.289 --sigma3-kPa 100
//   gapstiff-evaluate --states examples/data/table1-states.csv [--csv]
//   gapstiff-evaluate --fit fit.json --states states.csv [--csv]
//
// With --fit (a fit file of gapstiff-calibrate --json) the constants, the densities and the
// covariance are the fit's, and every state's G comes with its confidence and prediction
// intervals (calibration/prediction.hpp).
//
// CSV columns: e, psi_a, one of sigma3_Pa / sigma3_kPa / sigma3_MPa; optional label, preset,
// mu_sigma, rho_f, rho_a, e_max_a (a gapstiff-dem-series file is read as it is; any other column
// is refused). Exit codes: 0 ok, 2 bad input (one-line message on stderr).
#include <CLI/CLI.hpp>
#include <gapstiff/calibration/fit_file.hpp>
#include <gapstiff/calibration/prediction_table.hpp>
#include <gapstiff/errors.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/state_table.hpp>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "../common/cli_options.hpp"

int main(int argc, char** argv) {
  using namespace gapstiff;
  CLI::App app{
      "gapstiff-evaluate: small-strain shear modulus G of a gap-graded soil (Shi et al., "
      "Eq. 12 + 17) for one state or a CSV of states"};
  std::string preset_key = "dem-spherical", states_file, fit_file;
  std::optional<double> e, psi_a, sigma3_kPa;
  double mu_sigma = 1.0;
  bool csv = false;
  io::ParameterOverrides o;
  // every number the whole text of a finite number (the model checks the ranges by name)
  const CLI::Validator finite = cli::real(io::RealRange::any());
  app.add_option("--preset", preset_key,
                 "Table 2 row: dem-spherical, dem-natural, "
                 "gonzalez-hurtado-newson, ruan-et-al")
      ->capture_default_str();
  app.add_option("--states", states_file,
                 "CSV of states (columns e, psi_a, sigma3_kPa|_Pa|_MPa; "
                 "optional label, preset, mu_sigma, rho_f, rho_a, e_max_a)");
  app.add_option("--e", e, "overall void ratio [-]")->check(finite);
  app.add_option("--psi-a", psi_a, "coarse mass fraction [-], 0 <= psi_a < 1")->check(finite);
  app.add_option("--sigma3-kPa", sigma3_kPa, "effective confining stress [kPa]")->check(finite);
  app.add_option("--mu-sigma", mu_sigma, "stress ratio sigma3_m / sigma3 (Eq. 12)")
      ->capture_default_str()
      ->check(finite);
  app.add_option("--fit", fit_file,
                 "fit file of gapstiff-calibrate --json: its constants, densities and covariance "
                 "(G with its 95 % confidence and prediction intervals)");
  app.add_option("--A", o.A, "Hardin coefficient A, SI (dimensionless; = 1000 x Table 2's value)")
      ->check(finite);
  app.add_option("--A-printed", o.A_printed, "A in Table 2's units (MPa/kPa)")->check(finite);
  app.add_option("--alpha", o.alpha, "void-ratio exponent alpha")->check(finite);
  app.add_option("--n", o.n, "stress exponent n")->check(finite);
  app.add_option("--eta", o.eta, "structure parameter eta")->check(finite);
  app.add_option("--phi-tilde", o.phi_tilde, "densest packing fraction of the aggregates")
      ->check(finite);
  app.add_option("--rho-f", o.rho_f, "particle density of the fines [kg/m^3] (default: preset's)")
      ->check(finite);
  app.add_option("--rho-a", o.rho_a,
                 "particle density of the aggregates [kg/m^3] (default: preset's)")
      ->check(finite);
  app.add_option("--e-max-a", o.e_max_a,
                 "loosest void ratio of the aggregates (flags phi_a > phi_hat)")
      ->check(finite);
  app.add_flag("--csv", csv, "machine-readable CSV output (SI units, full precision)");
  if (const int rc = cli::parse(app, argc, argv, "gapstiff-evaluate"); rc >= 0) return rc;
  try {
    const Preset& named = io::find_preset(preset_key, "--preset");
    std::optional<calibration::FitFile> fit;
    Preset fit_preset{};
    if (!fit_file.empty()) {
      if (o.A || o.A_printed || o.alpha || o.n || o.eta || o.phi_tilde) {
        throw input_error("--fit",
                          "give either --fit FILE or the constants (--A, --A-printed, "
                          "--alpha, --n, --eta, --phi-tilde), not both");
      }
      if (app.count("--preset") > 0) {
        throw input_error("--fit", "give either --fit FILE or --preset, not both");
      }
      fit = calibration::read_fit_file(fit_file);
      fit_preset = calibration::preset_of_fit(*fit, named);
    }
    const Preset& preset = fit ? fit_preset : named;
    std::vector<io::StateRow> rows;
    if (!states_file.empty()) {
      if (e || psi_a || sigma3_kPa) {
        throw input_error("--states",
                          "give either --states FILE or --e/--psi-a/--sigma3-kPa, not both");
      }
      rows = io::read_state_table(states_file, preset, o);
    } else {
      if (!e || !psi_a || !sigma3_kPa) {
        throw input_error(!e       ? "--e"
                          : !psi_a ? "--psi-a"
                                   : "--sigma3-kPa",
                          "one state needs --e, --psi-a and --sigma3-kPa (or give --states FILE)");
      }
      rows.push_back(io::make_state_row("command line", preset, o, *e, *psi_a,
                                        *sigma3_kPa * units::kPa, mu_sigma));
    }
    if (fit) calibration::check_states_for_fit(*fit, fit_preset, rows);
    const std::vector<Evaluation> ev = io::evaluate_rows(rows);
    if (!fit) {
      std::cout << (csv ? io::evaluation_csv(rows, ev) : io::evaluation_table(rows, ev));
      return 0;
    }
    const auto intervals = calibration::intervals_at(*fit, rows);
    if (csv) {
      for (const std::string& n : fit->notes()) std::cerr << "gapstiff-evaluate: " << n << "\n";
      std::cout << calibration::interval_csv(rows, ev, intervals);
    } else {
      std::cout << calibration::fit_header(*fit) << io::evaluation_table(rows, ev) << "\n"
                << calibration::interval_table(rows, intervals, fit->confidence);
    }
    return 0;
  } catch (const std::exception& ex) {  // input_error, and the model's invalid_state
    std::cerr << "gapstiff-evaluate: " << ex.what() << "\n";
    return 2;
  }
}
