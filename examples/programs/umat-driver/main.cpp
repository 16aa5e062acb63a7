// gapstiff-umat-driver: calls libgapstiff_umat like an FE code over the stress paths of issue 6
// (isotropic compression 10 -> 400 kPa; drained triaxial probes to 1e-4 axial strain at 50, 100,
// 200 kPa; an oedometric path; a small strain cycle), prints the secant G next to the closed-form
// shear_modulus at each state, and plots both with gnuplot. The constants and densities are a
// Table 2 preset's (--preset) or a fit file's (--fit, of gapstiff-calibrate --json).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <gapstiff/calibration/fit_file.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/output_set.hpp>
#include <iostream>
#include <sstream>
#include <string>

#include "umat_caller.hpp"

using gapstiff_umat::MaterialPoint;
using gapstiff_umat::Vec6;

namespace {

struct Setup {
  gapstiff::Parameters<double> par;
  gapstiff::Mixture mix;
  double nu = 0.2;
  double e0 = 0.55;
  int rule = 1;

  [[nodiscard]] std::vector<double> props() const {
    return {par.A,     par.alpha, par.n, par.eta, par.phi_tilde, mix.psi_a,
            mix.rho_f, mix.rho_a, nu,    e0,      par.sigma_r,   double(rule)};
  }
  /// A material point at the isotropic stress p with the initial state variables set.
  [[nodiscard]] MaterialPoint point(double p) const {
    MaterialPoint mp(props(), gapstiff_umat::isotropic_stress(p));
    mp.initialize_statev({e0, gapstiff::coarse_volume_fraction(e0, mix.psi_a, mix.rho_f, mix.rho_a),
                          0.0, closed_form(e0, p), p});
    return mp;
  }
  [[nodiscard]] double closed_form(double e, double sigma3) const {
    return gapstiff::shear_modulus(par, mix, gapstiff::State<double>(e, sigma3));
  }
};

// The secant shear modulus of a small, uncommitted simple-shear probe d gamma_12 from the
// committed state (what a resonant-column test measures), Pa.
double probe_secant_G(const MaterialPoint& mp, double dgamma = 1e-6) {
  Vec6 d = Vec6::Zero();
  d(3) = dgamma;
  const auto t = mp.trial(d);
  if (!t.accepted()) return std::nan("");
  return (t.stress(3) - mp.stress()(3)) / dgamma;
}

struct Row {
  std::string path;
  double strain, p, sigma3, e, phi_a, G_secant, G_closed;
  double G_closed_p = 0.0;  // closed form at (e, p') of the row's state
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

void print_row(std::ostream& os, const Row& r) {
  os << r.path;
  for (std::size_t i = r.path.size(); i < 16; ++i) os << ' ';
  os << fmt("%11.3e", r.strain) << fmt("%10.2f", r.p / 1e3) << fmt("%10.2f", r.sigma3 / 1e3)
     << fmt("%9.5f", r.e) << fmt("%9.5f", r.phi_a) << fmt("%12.4f", r.G_secant / 1e6)
     << fmt("%12.4f", r.G_closed / 1e6) << fmt("%11.2e", (r.G_secant - r.G_closed) / r.G_closed)
     << fmt("%13.4f", r.G_closed_p / 1e6) << '\n';
}

/// The gnuplot script of the two panels: the data from `data` (a quoted file name or a
/// datablock), the picture into `output` (standard output when empty).
std::string paths_script(const std::string& data, const std::string& output,
                         const std::string& preset, double psi_a) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,520 font ',10'\n"
     << gapstiff::io::gnuplot_set_output(output)
     << "set termoption noenhanced\nset multiplot layout 1,2\n"
     << "set title 'G of libgapstiff_umat vs closed-form shear_modulus (" << preset
     << ", psi_a = " << psi_a << ")'\n"
     << "set xlabel \"sigma_3 [kPa]\"\nset ylabel 'G [MPa]'\nset logscale xy\nset xrange "
        "[8:500]\nset key top left\n"
     << "plot " << data
     << " index 0 using 3:7 with lines lw 2 title \"closed form, "
        "isotropic (e, p')\", \\\n"
     << "     '' index 0 using 3:6 with points pt 6 ps 1.5 title 'UMAT, isotropic', \\\n"
     << "     '' index 1 using 3:7 with lines lw 2 dt 2 title 'closed form, oedometric', \\\n"
     << "     '' index 1 using 3:6 with points pt 4 title 'UMAT, oedometric', \\\n"
     << "     '' index 2 using 3:7 with points pt 7 ps 1.5 title 'closed form, triaxial start', "
        "\\\n"
     << "     '' index 2 using 3:6 with points pt 2 ps 2 title 'UMAT q/(3 eps_s) at 1e-4'\n"
     << "unset logscale\nset autoscale xy\nset title \"closed stress cycle at p' = 100 kPa: strain "
        "path (does not close)\"\n"
     << "set xlabel 'eps_v'\nset ylabel 'eps_s'\nset key bottom right\n"
     << "plot " << data
     << " index 3 using 1:2 with linespoints pt 7 ps 0.5 title "
        "'UMAT'\n"
     << "unset multiplot\nset output\n";
  return gp.str();
}

/// Writes <out>.dat, <out>.gp and, unless `no_plot`, <out>.png, all or none: the picture is
/// drawn from the same script with the data inline, sent to gnuplot's standard output (no shell,
/// io/gnuplot.hpp). Without gnuplot the data and the script are written and the user is told.
/// Returns whether the picture was drawn; throws output_error.
bool write_outputs(const std::string& out, const std::string& dat, const std::string& preset,
                   double psi_a, bool no_plot) {
  const std::string png = out + ".png";
  gapstiff::io::OutputSet outputs;
  outputs.add(out + ".dat", dat);
  outputs.add(out + ".gp",
              paths_script(gapstiff::io::gnuplot_string(out + ".dat"), png, preset, psi_a));
  const bool draw = !no_plot && gapstiff::io::gnuplot_available();
  if (draw) {
    const std::string script =
        "$paths << EOD\n" + dat + "EOD\n" + paths_script("$paths", "", preset, psi_a);
    outputs.add(png, gapstiff::io::render_gnuplot(script, png));
  }
  outputs.commit();
  std::cout << "\nwrote " << out << ".dat and " << out << ".gp\n";
  if (draw) std::cout << "wrote " << png << '\n';
  if (!no_plot && !draw) {
    std::cerr << "gapstiff-umat-driver: gnuplot (" << gapstiff::io::gnuplot_program()
              << ") not found: the picture was NOT drawn; run 'gnuplot " << out
              << ".gp' once gnuplot is installed\n";
  }
  return draw;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Drive libgapstiff_umat over the issue-6 stress paths; table + gnuplot picture"};
  std::string preset_key = "dem-spherical";
  std::string fit_file;
  double psi_a = 0.20;
  Setup s;
  std::string rule_name = "midpoint";
  std::string out = "gapstiff-umat-paths";
  bool no_plot = false;
  app.add_option("--preset", preset_key,
                 "Table 2 preset: dem-spherical, dem-natural, "
                 "gonzalez-hurtado-newson, ruan-et-al")
      ->capture_default_str();
  app.add_option("--fit", fit_file,
                 "fit file of gapstiff-calibrate --json: its constants and densities in place of "
                 "the preset's");
  app.add_option("--psi-a", psi_a, "coarse mass fraction")->capture_default_str();
  app.add_option("--e0", s.e0, "void ratio at 10 kPa (zero strain)")->capture_default_str();
  app.add_option("--nu", s.nu, "Poisson's ratio")->capture_default_str();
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
  CLI11_PARSE(app, argc, argv);

  const gapstiff::Preset* preset = gapstiff::presets::find(preset_key);
  if (preset == nullptr) {
    std::cerr << "gapstiff-umat-driver: unknown preset '" << preset_key << "'\n";
    return 2;
  }
  if (rule_name == "forward-euler") {
    s.rule = 0;
  } else if (rule_name == "midpoint") {
    s.rule = 1;
  } else if (rule_name == "backward-euler") {
    s.rule = 2;
  } else {
    std::cerr << "gapstiff-umat-driver: unknown rule '" << rule_name << "'\n";
    return 2;
  }
  s.par = preset->parameters;
  s.mix.psi_a = psi_a;
  s.mix.rho_f = preset->rho_f;
  s.mix.rho_a = preset->rho_a;
  std::string source = "preset " + std::string(preset->key);
  if (!fit_file.empty()) {
    try {
      if (app.count("--preset") > 0) {
        throw gapstiff::input_error("--fit", "give either --fit FILE or --preset, not both");
      }
      const gapstiff::calibration::FitFile fit = gapstiff::calibration::read_fit_file(fit_file);
      fit.require_structure("--psi-a", psi_a);
      s.par = fit.model();
      s.mix.rho_f = fit.rho_f.value_or(preset->rho_f);
      s.mix.rho_a = fit.rho_a.value_or(preset->rho_a);
      for (const std::string& n : fit.notes()) std::cerr << "gapstiff-umat-driver: " << n << '\n';
      source = "fit " + fit_file;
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

  std::vector<Row> rows;
  std::ostringstream cycle_data;
  bool ok = true;
  auto state_row = [&](const std::string& path, const MaterialPoint& mp, double strain,
                       double sigma3_closed) {
    const double e = mp.statev()[0];
    rows.push_back(Row{path, strain, mp.mean_stress(), sigma3_closed, e, mp.statev()[1],
                       probe_secant_G(mp), s.closed_form(e, sigma3_closed),
                       s.closed_form(e, mp.mean_stress())});
  };
  const double p_start = 10e3;

  // 1. isotropic compression 10 -> 400 kPa (stress-controlled, equal steps in ln p')
  {
    MaterialPoint mp = s.point(p_start);
    state_row("isotropic", mp, 0.0, p_start);
    ok &= gapstiff_umat::isotropic_path(mp, 400e3, 20, [&](const MaterialPoint& m) {
      state_row("isotropic", m, -(m.strain()(0) + m.strain()(1) + m.strain()(2)), m.mean_stress());
    });
  }

  // 2. drained triaxial probes: isotropic to p0, then axial strain to 1e-4 at constant cell
  // pressure; secant G = q / (3 eps_s) against the closed form at the probe's state.
  std::vector<Row> triax;
  for (double p0 : {50e3, 100e3, 200e3}) {
    MaterialPoint mp = s.point(p_start);
    ok &= gapstiff_umat::isotropic_path(mp, p0, 20, [](const MaterialPoint&) {});
    const double e_start = mp.statev()[0];
    const Vec6 s_start = mp.stress();
    const Vec6 eps_start = mp.strain();
    const int steps = 10;
    for (int k = 1; k <= steps; ++k) {
      Vec6 de = Vec6::Zero();
      de(0) = -1e-4 / steps;  // axial compression (tension-positive strain)
      std::array<bool, 6> sc{false, true, true, false, false, false};
      ok &= mp.mixed_increment(sc, s_start, de);
      const Vec6 deps = mp.strain() - eps_start;
      const double eps_a = -deps(0), eps_r = -deps(1);
      const double eps_s = 2.0 / 3.0 * (eps_a - eps_r);
      const double q = -(mp.stress()(0) - mp.stress()(1));
      const double e = mp.statev()[0];
      const std::string name = "triaxial-" + std::to_string(int(p0 / 1e3));
      // secant G of the probe, against the closed form at its start (the state a lab reports)
      Row r{name,
            eps_a,
            mp.mean_stress(),
            p0,
            e,
            mp.statev()[1],
            q / (3 * eps_s),
            s.closed_form(e_start, p0),
            s.closed_form(e, mp.mean_stress())};
      rows.push_back(r);
      if (k == steps) triax.push_back(r);
    }
    // the same secant with sigma3 = p' along the probe (this library's convention): its
    // average over the probe, for the note below
    (void)s_start;
  }

  // 3. oedometric: from 50 kPa isotropic, axial strain with zero lateral strain to sigma_v = 400
  // kPa (stress-controlled in sigma_v)
  double k0 = 0.0;
  {
    MaterialPoint mp = s.point(p_start);
    ok &= gapstiff_umat::isotropic_path(mp, 50e3, 10, [](const MaterialPoint&) {});
    const Vec6 s_start = mp.stress();
    const double sv0 = -s_start(0), sh0 = -s_start(1);
    const int steps = 16;
    for (int k = 1; k <= steps; ++k) {
      const double sv = sv0 * std::pow(400e3 / sv0, double(k) / steps);
      Vec6 target = s_start;
      target(0) = -sv;
      std::array<bool, 6> sc{true, false, false, false, false, false};
      ok &= mp.mixed_increment(sc, target, Vec6::Zero());
      state_row("oedometric", mp, -mp.strain()(0), mp.mean_stress());
    }
    k0 = (-mp.stress()(1) - sh0) / (-mp.stress()(0) - sv0);
  }

  // 4. a small closed stress cycle at 100 kPa in the (p', q) plane: p' 100 -> 120 kPa, q 0 -> 20
  // kPa, p' back to 100 kPa, q back to 0 (10 stress-controlled increments per leg). The work over
  // it, which an elastic (hyperelastic) law would make zero, is the hypoelastic energy drift.
  double cycle_work = 0.0, cycle_leg_work = 0.0, residue_eps_v = 0.0, residue_eps_s = 0.0;
  {
    MaterialPoint mp = s.point(p_start);
    ok &= gapstiff_umat::isotropic_path(mp, 100e3, 20, [](const MaterialPoint&) {});
    const Vec6 eps_start = mp.strain();
    const double sse0 = mp.sse();
    const int per_leg = 10;
    const double pA = 100e3, dp = 20e3, dq = 20e3;
    std::array<bool, 6> sc{true, true, true, true, true, true};
    auto go_to = [&](double p, double q) {
      Vec6 target = Vec6::Zero();
      target(0) = -(p + 2.0 * q / 3.0);  // axial
      target(1) = target(2) = -(p - q / 3.0);
      ok &= mp.mixed_increment(sc, target, Vec6::Zero());
      const Vec6 deps = mp.strain() - eps_start;
      cycle_data << -deps.head<3>().sum() << ' ' << 2.0 / 3.0 * (-deps(0) + deps(1)) << ' '
                 << p / 1e3 << ' ' << q / 1e3 << '\n';
    };
    cycle_data << "0 0 " << pA / 1e3 << " 0\n";
    const double legs[5][2] = {{pA, 0}, {pA + dp, 0}, {pA + dp, dq}, {pA, dq}, {pA, 0}};
    for (int leg = 0; leg < 4; ++leg) {
      for (int k = 1; k <= per_leg; ++k) {
        const double f = double(k) / per_leg;
        go_to(legs[leg][0] + f * (legs[leg + 1][0] - legs[leg][0]),
              legs[leg][1] + f * (legs[leg + 1][1] - legs[leg][1]));
      }
      if (leg == 0) cycle_leg_work = mp.sse() - sse0;
    }
    cycle_work = mp.sse() - sse0;
    const Vec6 deps = mp.strain() - eps_start;
    residue_eps_v = -deps.head<3>().sum();
    residue_eps_s = 2.0 / 3.0 * (-deps(0) + deps(1));
  }

  // --- the table --------------------------------------------------------------------------------
  std::cout << "gapstiff-umat-driver: " << source << ", psi_a = " << psi_a << ", e0 = " << s.e0
            << " at 10 kPa, nu = " << s.nu << ", rule = " << rule_name << "\n"
            << "sigma3 of the closed form: p' on isotropic and oedometric paths (the UMAT's "
               "convention), the cell pressure for triaxial probes\n"
            << "G_secant: isotropic/oedometric = d tau / d gamma of a 1e-6 shear probe; triaxial = "
               "q / (3 eps_s) of the probe so far, against G_cf at its start state (e0, cell "
               "pressure); last column: the closed form at the row's own (e, p')\n\n";
  std::cout << "path              strain      p'[kPa] s3[kPa]   e        phi_a    "
               "G_sec[MPa]  G_cf[MPa]   rel.diff  G(e,p')[MPa]\n";
  for (const Row& r : rows) print_row(std::cout, r);
  std::cout << "\noedometric K0 = d sigma_h / d sigma_v = " << k0
            << " (isotropic elasticity: nu / (1 - nu) = " << s.nu / (1 - s.nu) << ")\n";
  std::cout << "closed stress cycle (p' 100 -> 120 kPa, q 0 -> 20 kPa and back, 40 increments): "
               "work over the cycle = "
            << cycle_work << " J/m^3 = " << 100.0 * cycle_work / cycle_leg_work
            << " % of the work of its first leg (" << cycle_leg_work
            << " J/m^3; zero for a hyperelastic law); strain residue eps_v = " << residue_eps_v
            << ", eps_s = " << residue_eps_s << "\n";

  // --- data, script and picture (written together, all or none) --------------------------------
  std::ostringstream dat;
  dat << "# gapstiff-umat-driver: path strain p'[kPa] sigma3[kPa] e phi_a G_secant[MPa] "
         "G_closed[MPa]\n";
  auto block = [&](const std::string& prefix) {
    for (const Row& r : rows)
      if (r.path.rfind(prefix, 0) == 0)
        dat << r.strain << ' ' << r.p / 1e3 << ' ' << r.sigma3 / 1e3 << ' ' << r.e << ' ' << r.phi_a
            << ' ' << r.G_secant / 1e6 << ' ' << r.G_closed / 1e6 << '\n';
    dat << "\n\n";
  };
  block("isotropic");         // index 0
  block("oedometric");        // index 1
  for (const Row& r : triax)  // index 2: end of each triaxial probe
    dat << r.strain << ' ' << r.p / 1e3 << ' ' << r.sigma3 / 1e3 << ' ' << r.e << ' ' << r.phi_a
        << ' ' << r.G_secant / 1e6 << ' ' << r.G_closed / 1e6 << '\n';
  dat << "\n\n" << cycle_data.str();  // index 3: eps_v eps_s p'[kPa] q[kPa]
  bool plotted = false;
  try {
    plotted = write_outputs(out, dat.str(), source, psi_a, no_plot);
  } catch (const std::exception& ex) {
    std::cerr << "gapstiff-umat-driver: " << ex.what() << '\n';
    return 1;
  }
  if (!ok) {
    std::cerr << "gapstiff-umat-driver: the UMAT refused an increment (see the log above)\n";
    return 1;
  }
  if (check) {
    int failures = 0;
    for (const Row& r : rows) {
      const double rel = std::abs(r.G_secant - r.G_closed) / r.G_closed;
      const bool triaxial = r.path.rfind("triaxial", 0) == 0;
      // the secant averages G over the probe: between the start and the current state
      // (inclusive: forward Euler's first step uses the start G, backward Euler's the end G)
      const bool bad = triaxial ? !(r.G_secant >= r.G_closed * (1 - 1e-12) &&
                                    r.G_secant <= r.G_closed_p * (1 + 1e-12))
                                : !(rel <= 1e-12);
      if (bad) {
        ++failures;
        std::cerr << "check failed: " << r.path << " at strain " << r.strain << ": G_secant "
                  << r.G_secant << ", closed form " << r.G_closed << " (at own state "
                  << r.G_closed_p << ")\n";
      }
    }
    if (!(std::abs(k0 - s.nu / (1 - s.nu)) <= 1e-9)) {
      ++failures;
      std::cerr << "check failed: K0 = " << k0 << "\n";
    }
    if (!no_plot && !plotted) {
      ++failures;
      std::cerr << "check failed: no picture\n";
    }
    std::cout << "check: " << (failures == 0 ? "passed" : "FAILED") << '\n';
    if (failures != 0) return 3;
  }
  return 0;
}
