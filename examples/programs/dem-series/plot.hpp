// The picture of a series CSV against the paper (gapstiff/io/picture.hpp draws and writes it):
// (a) G against phi_a per series and stress level (the paper's Fig. 3): our DEM states, the
//     Table 2 model at each state's e_m and mu_sigma, and the model fitted to our states;
// (b) our e and phi_a against Table 1's, case by case.
// The fit to our states is the exact least squares in ln G (calibration/linear_start.hpp) with
// phi_tilde held at Table 2's: A, alpha, n and eta on the spherical series and the loose fines
// (1, 2 and the additional fines), then eta alone on the natural series 3 (the same matrix).
// With fewer than three cases alpha is held at Table 2's too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/dem/series_table.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/io/picture.hpp"
#include "gapstiff/io/read_file.hpp"
#include "gapstiff/presets.hpp"
#include "gapstiff/units.hpp"

namespace dem_series_plot {

/// One state of the CSV: the fields the picture uses, as written there, and their values.
struct PlotState {
  std::string name;         ///< case
  int series = 0;           ///< 1, 2 (spherical), 3 (natural), 4 (loose fines)
  std::string sigma3_text;  ///< sigma3_target_kPa, as written
  std::string phi_a_text, G_text, e_text, paper_e_text, paper_phi_a_text;
  gapstiff::calibration::Measurement m;  ///< SI
  double sigma3_target_kPa = 0.0, phi_a = 0.0, paper_e = 0.0, paper_phi_a = 0.0;
};

/// The states of a series CSV (dem/series_table.hpp reads and checks it).
inline std::vector<PlotState> read_states(const std::string& path) {
  const gapstiff::dem::SeriesTable t =
      gapstiff::dem::read_series_csv(gapstiff::io::read_file(path), path);
  auto col = [](const char* name) { return gapstiff::dem::series_column_index(name); };
  const std::size_t c_case = col("case"), c_series = col("series"), c_s = col("sigma3_target_kPa"),
                    c_e = col("e"), c_psi = col("psi_a"), c_phi = col("phi_a"),
                    c_s3 = col("sigma3_kPa"), c_G = col("G_MPa"), c_mu = col("mu_sigma"),
                    c_pe = col("paper_e"), c_pphi = col("paper_phi_a");
  std::vector<PlotState> out;
  std::size_t line = 0;
  for (const auto& f : t.rows) {
    ++line;
    PlotState s;
    s.name = f[c_case];
    s.series = std::stoi(f[c_series]);
    s.sigma3_text = f[c_s];
    s.phi_a_text = f[c_phi];
    s.G_text = f[c_G];
    s.e_text = f[c_e];
    s.paper_e_text = f[c_pe];
    s.paper_phi_a_text = f[c_pphi];
    s.sigma3_target_kPa = std::stod(f[c_s]);
    s.phi_a = std::stod(f[c_phi]);
    s.paper_e = std::stod(f[c_pe]);
    s.paper_phi_a = std::stod(f[c_pphi]);
    s.m.e = std::stod(f[c_e]);
    s.m.psi_a = std::stod(f[c_psi]);
    s.m.sigma3 = std::stod(f[c_s3]) * gapstiff::units::kPa;
    s.m.G = std::stod(f[c_G]) * gapstiff::units::MPa;
    s.m.mu_sigma = std::stod(f[c_mu]);
    s.m.rho_f = s.m.rho_a = 2650.0;  // the DEM's grains (dem/constants.hpp)
    s.m.line = line;
    if (!(s.m.G > 0.0) || !(s.m.e > 0.0) || !(s.m.mu_sigma > 0.0) || !(s.m.sigma3 > 0.0)) {
      throw gapstiff::input_error(path, "state " + std::to_string(line) + " (" + s.name +
                                            "): G, e, sigma3 and mu_sigma must be positive to be "
                                            "drawn (G_MPa = " +
                                            f[c_G] + ")");
    }
    out.push_back(std::move(s));
  }
  return out;
}

/// The Table 2 row of a series: natural aggregates for series 3, spherical for the others.
inline const gapstiff::Preset& table2_of(int series) {
  return series == 3 ? gapstiff::presets::dem_natural : gapstiff::presets::dem_spherical;
}

/// The model fitted to our states (see the file comment): spherical and natural constants.
struct OurFit {
  gapstiff::Parameters<double> spherical, natural;
  bool has_spherical = false, has_natural = false;
  bool alpha_held = false;  ///< alpha is Table 2's (fewer than three cases)
};

inline OurFit fit_states(const std::vector<PlotState>& states) {
  namespace cal = gapstiff::calibration;
  OurFit f;
  std::vector<cal::Measurement> sph, nat;
  for (const PlotState& s : states) (s.series == 3 ? nat : sph).push_back(s.m);
  const double sigma_r = gapstiff::units::reference_stress;
  cal::Theta th{};
  th[cal::phi_tilde_index] = gapstiff::presets::dem_spherical.parameters.phi_tilde;
  const bool mixtures = std::any_of(sph.begin(), sph.end(), [](auto& m) { return !m.is_matrix(); });
  std::vector<std::string> cases;
  for (const PlotState& s : states) {
    if (s.series != 3 && std::find(cases.begin(), cases.end(), s.name) == cases.end()) {
      cases.push_back(s.name);
    }
  }
  // two cases (two matrix void ratios) cannot tell alpha from A and eta: alpha is Table 2's
  const bool alpha_free = cases.size() >= 3;
  f.alpha_held = !alpha_free;
  th[cal::alpha_index] = gapstiff::presets::dem_spherical.parameters.alpha;
  if (sph.size() >= 4) {
    cal::Mask free{true, alpha_free, true, mixtures, false};
    const cal::LinearSolution s = cal::linear_least_squares(sph, th, free, sigma_r);
    if (s.rank == static_cast<int>(std::count(free.begin(), free.end(), true))) {
      f.spherical = cal::parameters_of(s.theta.data(), sigma_r);
      f.has_spherical = true;
    }
  }
  if (f.has_spherical && !nat.empty()) {
    cal::Theta tn = cal::Theta{std::log(f.spherical.A), f.spherical.alpha, f.spherical.n, 0.0,
                               gapstiff::presets::dem_natural.parameters.phi_tilde};
    const cal::LinearSolution s =
        cal::linear_least_squares(nat, tn, cal::Mask{false, false, false, true, false}, sigma_r);
    if (s.rank == 1) {
      f.natural = cal::parameters_of(s.theta.data(), sigma_r);
      f.has_natural = true;
    }
  }
  return f;
}

/// G (MPa) of the model `p` at a state's own e, psi_a, sigma3 and mu_sigma (Eqs. 12, 17).
inline double model_G_MPa(const gapstiff::Parameters<double>& p, const PlotState& s) {
  const gapstiff::Mixture mix{s.m.psi_a, s.m.rho_f, s.m.rho_a};
  const gapstiff::State<double> st(s.m.e, s.m.sigma3, s.m.mu_sigma);
  return gapstiff::shear_modulus_unchecked(p, mix, st) / gapstiff::units::MPa;
}

namespace detail {
inline std::string g(double x, int d = 6) { return gapstiff::io::format_significant(x, d); }
inline std::string constants(const gapstiff::Parameters<double>& p) {
  return "A = " + g(p.A / gapstiff::A_printed_to_SI, 3) + ", α = " + g(p.alpha, 3) +
         ", n = " + g(p.n, 3) + ", η = " + g(p.eta, 3) + ", φ̃_a = " + g(p.phi_tilde, 3);
}
inline const char* level_color(double kPa) {
  return kPa < 75 ? "#0072B2" : (kPa < 150 ? "#D55E00" : "#009E73");
}
}  // namespace detail

/// The gnuplot script of the picture of `states` (read from `source`) into `output` (standard
/// output when empty). Datablock $D: one line per CSV row, in its order: case, series,
/// sigma3_target_kPa, phi_a, G_MPa, e, paper_e, paper_phi_a (as written in the CSV), then the
/// Table 2 model's and our fit's G (MPa) at that state.
inline std::string series_script(const std::vector<PlotState>& states, const std::string& source,
                                 gapstiff::io::PictureFormat format, const std::string& output) {
  using detail::g;
  using gapstiff::io::gnuplot_string;
  const OurFit fit = fit_states(states);
  std::string data;
  double gmax = 0.0, phimax = 0.0;
  for (const PlotState& s : states) {
    const bool ours = s.series == 3 ? fit.has_natural : fit.has_spherical;
    const double G_fit = ours ? model_G_MPa(s.series == 3 ? fit.natural : fit.spherical, s) : NAN;
    const double G_t2 = model_G_MPa(table2_of(s.series).parameters, s);
    data += "\"" + s.name + "\" " + std::to_string(s.series) + " " + s.sigma3_text + " " +
            s.phi_a_text + " " + s.G_text + " " + s.e_text + " " + s.paper_e_text + " " +
            s.paper_phi_a_text + " " + g(G_t2) + " " + (ours ? g(G_fit) : "NaN") + "\n";
    gmax = std::max({gmax, s.m.G / gapstiff::units::MPa, G_t2, ours ? G_fit : 0.0});
    phimax = std::max(phimax, s.phi_a);
  }
  std::string s = "# gapstiff-dem-series: " + source + " against the paper (Fig. 3, Table 1)\n";
  s += "# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $D: case, series, sigma3_target_kPa, "
       "phi_a, G_MPa, e, paper_e, paper_phi_a (as in the CSV), G of Table 2's model and of our "
       "fit (MPa); $M<series>_<kPa>: phi_a, the two models' G along a series; $T: per case e, "
       "Table 1's e, phi_a, Table 1's phi_a\n";
  s += gapstiff::io::gnuplot_terminal(format, 1400, 1120, 14);
  s += gapstiff::io::gnuplot_set_output(output);
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd'\n";
  s += gapstiff::io::gnuplot_datablock("D", data);
  const auto slash = source.find_last_of('/');
  std::string title = (slash == std::string::npos ? source : source.substr(slash + 1)) +
                      ": our DEM against the paper";
  if (fit.has_spherical) {
    title += "; our fit, spherical: " + detail::constants(fit.spherical) +
             (fit.alpha_held ? " (α held at Table 2's)" : "");
  }
  if (fit.has_natural) title += "; natural: η = " + g(fit.natural.eta, 3);
  std::string blocks;  // the model curves, written before the multiplot that draws them
  const std::string head = s;
  s = "set multiplot layout 2,2 title " + gnuplot_string(title) + " noenhanced font ',13'\n";
  s += "set key top left Left reverse samplen 2 spacing 1.1 box lc rgb '#bbbbbb' opaque "
       "font ',11'\n";
  s += "set xlabel 'coarse volume fraction φ_a (–)'\nset ylabel 'G (MPa)'\n";
  s += "set xrange [0:" + g(std::max(0.05, 1.1 * phimax + 0.02), 2) +
       "]\nset yrange [0:" + g(std::max(1.0, 1.15 * gmax), 3) + "]\n";
  const struct {
    int series;
    const char* title;
  } panels[] = {{1, "(a1) Series 1: spherical aggregates, dense matrix"},
                {2, "(a2) Series 2: spherical aggregates, medium matrix"},
                {3, "(a3) Series 3: natural aggregates, dense matrix"}};
  for (const auto& pn : panels) {
    std::vector<double> levels;
    for (const PlotState& st : states) {
      if (st.series == pn.series &&
          std::find(levels.begin(), levels.end(), st.sigma3_target_kPa) == levels.end()) {
        levels.push_back(st.sigma3_target_kPa);
      }
    }
    std::sort(levels.begin(), levels.end());
    s += "set title " + gnuplot_string(pn.title) + "\n";
    const std::string ser = std::to_string(pn.series);
    s += "plot NaN w l lw 2 lc rgb '#444444' dt 2 title " +
         gnuplot_string("Table 2 (" + std::string(table2_of(pn.series).key) + ")") +
         ", NaN w l lw 2 lc rgb '#444444' title 'fitted to our states'";
    if (levels.empty()) s += ", NaN w p pt 7 lc rgb '#999999' title 'no states of this series'";
    for (double lv : levels) {
      // the two models' curves of this series and level: its states in increasing phi_a
      std::vector<const PlotState*> path;
      for (const PlotState& st : states) {
        if (st.series == pn.series && st.sigma3_target_kPa == lv) path.push_back(&st);
      }
      std::sort(path.begin(), path.end(),
                [](const PlotState* a, const PlotState* b) { return a->phi_a < b->phi_a; });
      std::string curve;
      for (const PlotState* st : path) {
        const bool ours = st->series == 3 ? fit.has_natural : fit.has_spherical;
        curve += g(st->phi_a) + " " + g(model_G_MPa(table2_of(st->series).parameters, *st)) + " " +
                 (ours ? g(model_G_MPa(st->series == 3 ? fit.natural : fit.spherical, *st))
                       : std::string("NaN")) +
                 "\n";
      }
      const std::string name = "M" + ser + "_" + g(lv);
      blocks += gapstiff::io::gnuplot_datablock(name, curve);
      const std::string sel = "($2 == " + ser + " && $3 == " + g(lv) + " ? ";
      const std::string c = detail::level_color(lv);
      s += ", \\\n     $" + name + " u 1:2 w l lw 2 dt 2 lc rgb '" + c + "' notitle";
      s += ", \\\n     $" + name + " u 1:3 w l lw 2 lc rgb '" + c + "' notitle";
      s += ", \\\n     $D u 4:" + sel + "$5 : NaN) w p pt 7 ps 1.5 lc rgb '" + c + "' title " +
           gnuplot_string("DEM, σ_3 = " + g(lv, 3) + " kPa");
    }
    s += "\n";
  }
  // (b) e and phi_a per case at its first (lowest) stress, against Table 1
  std::string cases;
  std::vector<std::string> seen;
  for (const PlotState& st : states) {
    if (std::find(seen.begin(), seen.end(), st.name) != seen.end()) continue;
    seen.push_back(st.name);
    cases += "\"" + st.name + "\" " + st.e_text + " " + st.paper_e_text + " " + st.phi_a_text +
             " " + st.paper_phi_a_text + "\n";
  }
  blocks += gapstiff::io::gnuplot_datablock("T", cases);
  s += "set title '(b) Void ratio e and coarse fraction φ_a per case, against Table 1'\n";
  s += "set xlabel 'case (first stress level)'\nset ylabel 'e, φ_a (–)'\n";
  s += "set xrange [-0.7:" + g(static_cast<double>(seen.size()) - 0.3, 4) + "]\nset yrange [0:1]\n";
  s += "set xtics rotate by 45 right font ',10' noenhanced\n";
  s += "set key top center horizontal maxrows 2 width 1\n";
  s += "plot $T u 0:2:xticlabels(1) w p pt 7 ps 1.4 lc rgb '#0072B2' title 'e, our DEM', \\\n";
  s += "     $T u 0:3 w p pt 6 ps 2.0 lw 1.5 lc rgb '#0072B2' title 'e, Table 1', \\\n";
  s += "     $T u 0:4 w p pt 9 ps 1.4 lc rgb '#D55E00' title 'φ_a, our DEM', \\\n";
  s += "     $T u 0:5 w p pt 8 ps 2.0 lw 1.5 lc rgb '#D55E00' title 'φ_a, Table 1'\n";
  s += "unset multiplot\nunset output\n";
  return head + blocks + s;
}

}  // namespace dem_series_plot
