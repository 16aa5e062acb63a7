// gapstiff-umat-driver: calls libgapstiff_umat like an FE code over four stress paths
// (isotropic compression 10 -> 400 kPa; drained triaxial probes to 1e-4 axial strain at 50, 100,
// 200 kPa; an oedometric path; a small stress cycle: stress_paths.hpp), prints the secant G next
// to the closed-form shear_modulus at each state, and plots both with gnuplot (paths_report.hpp).
// The constants and densities are a Table 2 preset's (--preset) or a fit file's (--fit, of
// gapstiff-calibrate --json); or the whole material is an Abaqus *USER MATERIAL card's (--props,
// of gapstiff-calibrate --abaqus-props).
#include <CLI/CLI.hpp>
#include <gapstiff/calibration/fit_file.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/abaqus_card.hpp>
#include <gapstiff/umat_props.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "../common/cli_options.hpp"
#include "paths_report.hpp"
#include "stress_paths.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "Drive libgapstiff_umat over four stress paths (isotropic, triaxial, oedometric, a cycle); "
      "table + gnuplot picture"};
  std::string preset_key = "dem-spherical";
  double psi_a = 0.20;
  gapstiff_umat::PathMaterial s;
  std::string rule_name = "midpoint";
  std::string out = "gapstiff-umat-paths";
  std::string fit_file;
  std::string props_file;
  bool no_plot = false;
  app.add_option("--preset", preset_key,
                 "Table 2 preset: dem-spherical, dem-natural, "
                 "gonzalez-hurtado-newson, ruan-et-al")
      ->capture_default_str();
  app.add_option("--fit", fit_file,
                 "fit file of gapstiff-calibrate --json: its constants and densities in place of "
                 "the preset's");
  app.add_option("--props", props_file,
                 "Abaqus *USER MATERIAL card (of gapstiff-calibrate --abaqus-props): its PROPS "
                 "in place of the preset and the options of the material");
  using gapstiff::io::RealRange;
  app.add_option("--psi-a", psi_a, "coarse mass fraction")
      ->capture_default_str()
      ->check(gapstiff::cli::real(RealRange{0.0, 1.0, false, true}));
  app.add_option("--e0", s.e0, "void ratio at 10 kPa (zero strain)")
      ->capture_default_str()
      ->check(gapstiff::cli::real(RealRange::positive()));
  app.add_option("--nu", s.nu, "Poisson's ratio")
      ->capture_default_str()
      ->check(gapstiff::cli::real(RealRange::open(-1.0, 0.5)));
  app.add_option("--rule", rule_name, "forward-euler, midpoint or backward-euler")
      ->capture_default_str();
  app.add_option("--out", out, "output prefix: <out>.dat, <out>.gp, <out>.png")
      ->capture_default_str();
  app.add_flag("--no-plot", no_plot, "do not run gnuplot");
  bool check = false;
  app.add_flag("--check", check,
               "exit non-zero unless: isotropic/oedometric G == closed form to 1e-12, each "
               "triaxial secant between the closed form at the probe's start and at its current "
               "state, K0 == nu/(1 - nu) to 1e-9, and (without --no-plot) the picture is drawn");
  if (const int rc = gapstiff::cli::parse(app, argc, argv, "gapstiff-umat-driver"); rc >= 0) {
    return rc;
  }

  const gapstiff::Preset* preset = gapstiff::presets::find(preset_key);
  if (preset == nullptr) {
    std::cerr << "gapstiff-umat-driver: unknown preset '" << preset_key << "'\n";
    return 2;
  }
  if (rule_name == "forward-euler") {
    s.rule = gapstiff::Integration::forward_euler;
  } else if (rule_name == "midpoint") {
    s.rule = gapstiff::Integration::midpoint;
  } else if (rule_name == "backward-euler") {
    s.rule = gapstiff::Integration::backward_euler;
  } else {
    std::cerr << "gapstiff-umat-driver: unknown rule '" << rule_name << "'\n";
    return 2;
  }
  s.parameters = preset->parameters;
  s.mixture.psi_a = psi_a;
  s.mixture.rho_f = preset->rho_f;
  s.mixture.rho_a = preset->rho_a;
  std::string source = "preset " + std::string(preset->key);
  if (!fit_file.empty()) {
    try {
      if (app.count("--preset") > 0) {
        throw gapstiff::input_error("--fit", "give either --fit FILE or --preset, not both");
      }
      const gapstiff::calibration::FitFile fit = gapstiff::calibration::read_fit_file(fit_file);
      fit.require_structure("--psi-a", psi_a);
      s.parameters = fit.model();
      s.mixture.rho_f = fit.rho_f.value_or(preset->rho_f);
      s.mixture.rho_a = fit.rho_a.value_or(preset->rho_a);
      for (const std::string& n : fit.notes()) std::cerr << "gapstiff-umat-driver: " << n << '\n';
      source = "fit " + fit_file;
    } catch (const std::exception& ex) {
      std::cerr << "gapstiff-umat-driver: " << ex.what() << '\n';
      return 2;
    }
  }
  if (!props_file.empty()) {
    try {
      for (const char* option : {"--fit", "--preset", "--psi-a", "--e0", "--nu", "--rule"}) {
        if (app.count(option) > 0) {
          throw gapstiff::input_error(option, "give either --props FILE or " + std::string(option) +
                                                  ", not both (the card holds the whole material)");
        }
      }
      const gapstiff::io::UserMaterialCard card = gapstiff::io::read_user_material_card(props_file);
      const gapstiff::UmatPropsReading read = gapstiff::umat_material_of_props(
          card.constants.data(), static_cast<int>(card.constants.size()));
      if (!read.problem.empty()) throw gapstiff::input_error(props_file, read.problem);
      const gapstiff::Diagnostic d = gapstiff::check_umat_material(read.material);
      if (!d.ok()) throw gapstiff::input_error(props_file, "invalid PROPS: " + d.message());
      static_cast<gapstiff::UmatMaterial&>(s) = read.material;
      psi_a = s.mixture.psi_a;
      rule_name = gapstiff::to_string(s.rule);
      source = "card " + props_file;
    } catch (const std::exception& ex) {
      std::cerr << "gapstiff-umat-driver: " << ex.what() << '\n';
      return 2;
    }
  }
  try {
    (void)s.closed_form(s.e0, 10e3);
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-umat-driver: the initial state is invalid: " << ex.what() << '\n';
    return 2;
  }

  const gapstiff_umat::StressPaths paths = gapstiff_umat::run_stress_paths(s);
  umat_driver::print_table(std::cout, {source, psi_a, s.e0, s.nu, rule_name}, paths);
  bool plotted = false;
  try {
    plotted =
        umat_driver::write_outputs(out, umat_driver::paths_data(paths), source, psi_a, no_plot);
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-umat-driver: " << ex.what() << '\n';
    return gapstiff::cli::exit_code_of(ex);  // 4: an output could not be written
  }
  if (!paths.accepted) {
    std::cerr << "gapstiff-umat-driver: the UMAT refused an increment (see the log above)\n";
    return 1;
  }
  if (check) {
    std::vector<std::string> failures = gapstiff_umat::check_stress_paths(paths, s.nu);
    if (!no_plot && !plotted) failures.emplace_back("no picture");
    for (const std::string& f : failures) std::cerr << "check failed: " << f << '\n';
    std::cout << "check: " << (failures.empty() ? "passed" : "FAILED") << '\n';
    if (!failures.empty()) return 3;
  }
  return 0;
}
