/// @file
/// The two pictures a geotechnical reader expects of a calibration (the paper's Figs 12 and 15):
/// (a) measured against predicted G with the 1:1 line and +-10 % bands (log-log), and
/// (b) G against the coarse volume fraction phi_a with the fitted curve of each stress level
/// (for pure fines only: G against the matrix void ratio, the paper's Fig. 8). Rows flagged as
/// outliers (outliers.hpp) are circled in red in both panels.
/// In (b) every measurement is normalised to a common matrix void ratio e_ref (the median e_m of
/// the pure fines) and to its stress level: G* = G (e_m / e_ref)^alpha (sigma_level / sigma3_m)^n,
/// so points and curves compare like with like; the curve is
/// G(phi_a) = A sigma_r e_ref^-alpha (sigma_level / sigma_r)^n (phi_tilde / (phi_tilde -
/// phi_a))^eta, drawn inside its 95 % confidence band (prediction.hpp: the delta method on ln G
/// with the fit's covariance, Student's t with its degrees of freedom) where the fit has degrees
/// of freedom left. Output is a self-contained gnuplot script (data in datablocks) rendered by gnuplot
/// to SVG or PNG (pngcairo), started without a shell (io/gnuplot.hpp). Where gnuplot is absent
/// the script is still written so the user can run it.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/outliers.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/prediction.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/io/gnuplot.hpp"
#include "gapstiff/io/picture.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

using PlotFormat = io::PictureFormat;

/// The format from a file name's extension (.svg or .png, any case), or nothing.
inline std::optional<PlotFormat> plot_format_of(const std::string& path) {
  return io::picture_format_of(path);
}

/// The format from a file name's extension, or throws input_error naming the file.
inline PlotFormat plot_format(const std::string& path) { return io::picture_format(path); }

namespace detail {

/// Stress levels: distinct values of mu_sigma sigma3 within 3 % (in logs); at most 8 (beyond,
/// 6 levels at quantiles). Returns the level values (Pa) and each row's level index.
inline std::vector<double> stress_levels(const Dataset& d, std::vector<int>& level_of_row) {
  std::vector<double> s;
  for (const auto& m : d.rows) s.push_back(m.mu_sigma * m.sigma3);
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::vector<double>> clusters;
  for (double x : sorted) {
    if (clusters.empty() || std::log(x / clusters.back().front()) > 0.03) clusters.emplace_back();
    clusters.back().push_back(x);
  }
  std::vector<double> levels;
  levels.reserve(clusters.size());
  for (const auto& c : clusters) levels.push_back(c[c.size() / 2]);
  if (levels.size() > 8) {
    std::vector<double> q;
    for (std::size_t i = 0; i < 6; ++i) q.push_back(sorted[i * (sorted.size() - 1) / 5]);
    levels = q;
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  }
  level_of_row.assign(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    double best = 1e300;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const double dist = std::abs(std::log(s[i] / levels[l]));
      if (dist < best) {
        best = dist;
        level_of_row[i] = static_cast<int>(l);
      }
    }
  }
  return levels;
}

inline std::string g(double x, int digits = 6) { return io::format_significant(x, digits); }

}  // namespace detail

/// What both panels are drawn from: the fitted constants, the stress levels and each row's
/// level, the reference matrix void ratio, the axes' ranges.
struct PlotLayout {
  Parameters<double> p;
  std::vector<double> levels;       ///< Pa
  std::vector<int> level_of;        ///< per row
  double e_ref = 0.0;               ///< median e_m of the pure fines (all rows if none), 3 digits
  bool structure = false;           ///< panel (b) against phi_a (else against e_m: pure fines only)
  double phi_end = 0.0;             ///< panel (b)'s phi_a range
  double lo = 1e300, hi = 0.0;      ///< panel (a)'s range, MPa
  double e_lo = 1e300, e_hi = 0.0;  ///< panel (b)'s e_m range (pure fines)
  std::vector<std::size_t> outliers;          ///< rows flagged as outliers
  std::optional<FitUncertainty> uncertainty;  ///< the curves' bands (none without dof left)
};

/// The layout of the picture of fit `r` of data `d`; throws std::invalid_argument when the fit is
/// of other data (another row count).
inline PlotLayout plot_layout(const Dataset& d, const FitResult& r) {
  using detail::g;
  if (r.rows.size() != d.rows.size() || d.rows.empty()) {
    throw std::invalid_argument("gnuplot_script: the fit has " + std::to_string(r.rows.size()) +
                                " rows, the data " + std::to_string(d.rows.size()) +
                                ": draw a fit with the data it was made on");
  }
  PlotLayout L;
  L.p = r.model();
  L.levels = detail::stress_levels(d, L.level_of);
  std::vector<double> em;
  for (const auto& m : d.rows) {
    if (m.is_matrix()) em.push_back(m.e_m());
  }
  if (em.empty()) {
    for (const auto& m : d.rows) em.push_back(m.e_m());
  }
  std::sort(em.begin(), em.end());
  L.e_ref = std::stod(g(em[em.size() / 2], 3));
  double max_phi = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    max_phi = std::max(max_phi, d.rows[i].phi_a());
    L.lo = std::min({L.lo, d.rows[i].G, r.rows[i].G_model});
    L.hi = std::max({L.hi, d.rows[i].G, r.rows[i].G_model});
  }
  L.lo /= 1e6 * 1.12;
  L.hi *= 1.12 / 1e6;
  L.structure = std::isfinite(r.parameters[eta_index].value) && max_phi > 0.0;
  L.phi_end = L.structure ? std::min(1.12 * max_phi + 0.01, 0.97 * L.p.phi_tilde) : 0.0;
  for (const auto& m : d.rows) {
    L.e_lo = std::min(L.e_lo, m.e_m());
    L.e_hi = std::max(L.e_hi, m.e_m());
  }
  L.e_lo = 0.97 * L.e_lo;
  L.e_hi = 1.03 * L.e_hi;
  L.outliers = outlier_rows(r);
  if (r.residual_dof > 0 && std::isfinite(r.residual_variance) && r.covariance.allFinite()) {
    L.uncertainty = uncertainty_of(r);
  }
  return L;
}

/// Panel (b)'s ordinate of row i: G normalised to e_ref (mixtures) and to the row's level.
inline double normalised_G(const Dataset& d, const PlotLayout& L, std::size_t i) {
  const Measurement& m = d.rows[i];
  const double lv = L.levels[static_cast<std::size_t>(L.level_of[i])];
  const double void_factor = L.structure ? std::pow(m.e_m() / L.e_ref, L.p.alpha) : 1.0;
  return m.G * void_factor * std::pow(lv / (m.mu_sigma * m.sigma3), L.p.n);
}

/// One point of a fitted curve of panel (b): phi_a (or e_m for pure fines), G and its 95 %
/// confidence band (NaN where the layout has no uncertainty), Pa.
struct CurvePoint {
  double x;
  double G;
  double G_lower = std::numeric_limits<double>::quiet_NaN();
  double G_upper = std::numeric_limits<double>::quiet_NaN();
};

/// A soil of matrix void ratio e_m and coarse volume fraction phi_a, as the model's inputs: the
/// void ratio from Eq. (2), e = e_m (1 - phi_a) / (1 + phi_a e_m), and equal particle densities
/// (only their ratio enters), so that psi_a is the aggregates' share of the solids phi_a (1 + e).
struct SoilAt {
  Mixture mixture;
  double e;
};
inline SoilAt soil_at(double e_m, double phi_a) {
  const double e = e_m * (1.0 - phi_a) / (1.0 + phi_a * e_m);
  return {Mixture{phi_a * (1.0 + e), units::quartz_density, units::quartz_density, {}}, e};
}

/// The fitted curve of stress level `level` in panel (b), `steps` + 1 points: G against phi_a
/// from 0 to phi_end at e_m = e_ref, or for pure fines G against e_m over the data's range; with
/// the layout's uncertainty, each point's confidence interval (shear_modulus_interval).
inline std::vector<CurvePoint> level_curve(const PlotLayout& L, std::size_t level,
                                           int steps = 200) {
  const Parameters<double>& p = L.p;
  std::vector<CurvePoint> c;
  c.reserve(static_cast<std::size_t>(steps) + 1);
  for (int k = 0; k <= steps; ++k) {
    const double x = L.structure ? L.phi_end * k / steps : L.e_lo + (L.e_hi - L.e_lo) * k / steps;
    const double e_m = L.structure ? L.e_ref : x;
    const double phi = L.structure ? x : 0.0;
    const double gm =
        p.A * p.sigma_r * std::pow(e_m, -p.alpha) * std::pow(L.levels[level] / p.sigma_r, p.n);
    CurvePoint point{x, L.structure ? gm * std::pow(p.phi_tilde / (p.phi_tilde - phi), p.eta) : gm};
    if (L.uncertainty) {
      const SoilAt soil = soil_at(e_m, phi);
      const auto band = shear_modulus_interval(*L.uncertainty, soil.mixture,
                                               State<double>(soil.e, L.levels[level]));
      point.G_lower = band.confidence_lower;
      point.G_upper = band.confidence_upper;
    }
    c.push_back(point);
  }
  return c;
}

namespace detail {

inline const char* level_color(std::size_t l) {
  const char* colors[8] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                           "#E69F00", "#56B4E9", "#000000", "#999999"};
  return colors[l % 8];
}

/// The data blocks: per stress level, $<prefix>Ll (G_model G_measured phi_a G_normalised, MPa)
/// and the fitted curve $<prefix>Cl (phi_a, or e_m for pure fines: the paper's Fig. 8; G; with
/// an uncertainty, the lower and upper ends of its 95 % confidence band; MPa); the prefix keeps
/// the blocks of several fits in one script apart.
inline std::string plot_data_blocks(const Dataset& d, const FitResult& r, const PlotLayout& L,
                                    const std::string& prefix = "") {
  std::string s;
  for (std::size_t l = 0; l < L.levels.size(); ++l) {
    s += "$" + prefix + "L" + std::to_string(l) + " << EOD\n";
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      if (L.level_of[i] != static_cast<int>(l)) continue;
      const Measurement& m = d.rows[i];
      s += g(r.rows[i].G_model / 1e6, 8) + " " + g(m.G / 1e6, 8) + " " +
           g(L.structure ? m.phi_a() : m.e_m(), 8) + " " + g(normalised_G(d, L, i) / 1e6, 8) + "\n";
    }
    s += "EOD\n";
    s += "$" + prefix + "C" + std::to_string(l) + " << EOD\n";
    for (const CurvePoint& c : level_curve(L, l)) {
      s += g(c.x, 8) + " " + g(c.G / 1e6, 8);
      if (L.uncertainty) s += " " + g(c.G_lower / 1e6, 8) + " " + g(c.G_upper / 1e6, 8);
      s += "\n";
    }
    s += "EOD\n";
  }
  if (!L.outliers.empty()) {
    s += "$" + prefix + "O << EOD\n";
    for (const std::size_t i : L.outliers) {
      const Measurement& m = d.rows[i];
      s += g(r.rows[i].G_model / 1e6, 8) + " " + g(m.G / 1e6, 8) + " " +
           g(L.structure ? m.phi_a() : m.e_m(), 8) + " " + g(normalised_G(d, L, i) / 1e6, 8) + "\n";
    }
    s += "EOD\n";
  }
  return s;
}

/// The plot clause that circles the outliers of block $<prefix>O, columns `using`; empty when
/// there are none.
inline std::string outlier_clause(const PlotLayout& L, const std::string& prefix,
                                  const std::string& using_columns, bool titled) {
  if (L.outliers.empty()) return {};
  return ", \\\n     $" + prefix + "O u " + using_columns +
         " w p pt 6 ps 2.6 lw 2 lc rgb '#E41A1C' " +
         (titled ? "title 'outlier (|t| > 3)'" : std::string("notitle"));
}

/// 1-2-5 tick labels of a log axis from lo to hi (denser for a short range).
inline std::string log_ticks(double lo, double hi) {
  std::string ticks;
  if (!(lo > 0.0) || !std::isfinite(hi)) return ticks;
  for (double dec = std::pow(10.0, std::floor(std::log10(lo))); dec <= hi; dec *= 10.0) {
    const std::vector<double> steps = hi / lo < 4.0 ? std::vector<double>{1, 1.5, 2, 3, 4, 5, 6, 8}
                                      : hi / lo < 20.0 ? std::vector<double>{1, 2, 3, 5}
                                                       : std::vector<double>{1, 2, 5};
    for (double f : steps) {
      const double t = f * dec;
      if (t >= lo && t <= hi) ticks += std::string(ticks.empty() ? "" : ", ") + g(t, 3);
    }
  }
  return ticks;
}

/// Panel (a): measured against predicted, log-log, with the 1:1 line and +-10 % bands.
inline std::string panel_measured_against_predicted(const PlotLayout& L) {
  std::string s = "set title '(a) Measured against predicted'\n";
  s += "set logscale xy\nset size square\n";
  s += "set xrange [" + g(L.lo, 4) + ":" + g(L.hi, 4) + "]\nset yrange [" + g(L.lo, 4) + ":" +
       g(L.hi, 4) + "]\n";
  s += "set xlabel 'G predicted (MPa)'\nset ylabel 'G measured (MPa)'\n";
  const std::string ticks = log_ticks(L.lo, L.hi);
  s += "set xtics (" + ticks + ")\nset ytics (" + ticks + ")\nset mxtics 10\nset mytics 10\n";
  s += "plot x w l lc rgb '#333333' lw 1.5 title '1:1', \\\n";
  s += "     1.1*x w l lc rgb '#888888' dt 2 lw 1.2 title '±10 %', 0.9*x w l lc rgb '#888888' dt 2 "
       "lw 1.2 notitle";
  for (std::size_t l = 0; l < L.levels.size(); ++l) {
    s += ", \\\n     $L" + std::to_string(l) + " u 1:2 w p pt 7 ps 1.5 lc rgb '" + level_color(l) +
         "' title '" + g(L.levels[l] / 1e3, 4) + " kPa'";
  }
  return s + outlier_clause(L, "", "1:2", true) + "\n";
}

/// Panel (b): G against phi_a with each level's curve (or against e_m for pure fines), the
/// ordinate clipped above the data (the curves rise to the pole at phi_tilde); `prefix` names
/// the data blocks (plot_data_blocks), `title` replaces the panel's own when not empty, and
/// `x_step` > 0 sets the abscissa's tick step (else gnuplot's own).
inline std::string panel_against_structure(const Dataset& d, const FitResult& r,
                                           const PlotLayout& L, const std::string& prefix = "",
                                           const std::string& title = "", double x_step = 0.0) {
  double top = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) top = std::max(top, normalised_G(d, L, i));
  std::string s =
      "unset logscale\nset size nosquare\nset autoscale\nset yrange [0:" + g(1.35 * top / 1e6, 3) +
      "]\nset xtics " + (x_step > 0.0 ? g(x_step, 3) : std::string("auto")) +
      "\nset ytics auto\nset mxtics default\nset mytics default\n";
  if (L.structure) {
    s += title.empty()
             ? "set title '(b) G against coarse fraction, normalised to e_m = " + g(L.e_ref, 3) +
                   "'\n"
             : "set title " + io::gnuplot_string(title) + " noenhanced\n";
    s += "set xlabel 'coarse volume fraction φ_a'\n";
    s += "set ylabel 'G (e_m/" + g(L.e_ref, 3) + ")^{α} (σ_{level}/σ_3)^{n}  (MPa)'\n";
    s += "set xrange [0:" + g(std::max(L.phi_end, 0.05), 3) + "]\n";
  } else {
    s += title.empty() ? std::string("set title '(b) G against matrix void ratio (pure fines)'\n")
                       : "set title " + io::gnuplot_string(title) + " noenhanced\n";
    s += "set xlabel 'matrix void ratio e_m'\n";
    s += "set ylabel 'G (σ_{level}/σ_3)^{n}  (MPa)'\n";
    s += "set xrange [" + g(L.e_lo, 3) + ":" + g(L.e_hi, 3) + "]\n";
    s += "set key bottom left\n";  // the curves fall with e_m: the lower left is free
  }
  std::string model_title = "model";
  if (L.structure) {
    model_title +=
        ", η = " + g(r.parameters[eta_index].value, 3) + ", φ̃_a = " + g(L.p.phi_tilde, 3);
  }
  s += "plot NaN w l lc rgb '#333333' lw 2 title '" + model_title + "'";
  if (L.uncertainty) {
    s += ", \\\n     NaN w filledcurves fc rgb '#333333' fs transparent solid 0.2 noborder "
         "title '95 % confidence'";
  }
  for (std::size_t l = 0; l < L.levels.size(); ++l) {
    const std::string c = level_color(l);
    const std::string li = std::to_string(l);
    if (L.uncertainty) {
      s += ", \\\n     $";
      s += prefix;
      s += "C" + li;
      s += " u 1:3:4 w filledcurves fc rgb '" + c + "' fs transparent solid 0.2 noborder notitle";
    }
    s += ", \\\n     $";
    s += prefix;
    s += "C" + li;
    s += " u 1:2 w l lw 2 lc rgb '" + c + "' notitle";
    s += ", \\\n     $";
    s += prefix;
    s += "L" + li;
    s += " u 3:4 w p pt 7 ps 1.5 lc rgb '" + c + "' title '";
    s += g(L.levels[l] / 1e3, 4) + " kPa'";
  }
  return s + outlier_clause(L, prefix, "3:4", true) + "\n";
}

}  // namespace detail

/// The gnuplot script that draws both panels into `output`, or to gnuplot's standard output when
/// `output` is empty (render_gnuplot); `format` is the picture's (plot_format of its name).
inline std::string gnuplot_script(const Dataset& d, const FitResult& r, PlotFormat format,
                                  const std::string& output, const std::string& title) {
  const PlotLayout L = plot_layout(d, r);
  std::string s = "# gapstiff-calibrate: " + title + "\n";
  s += "# Run: gnuplot THIS_FILE  (needs gnuplot >= 5 for datablocks)\n";
  s += format == PlotFormat::svg
           ? "set terminal svg size 1280,560 dynamic enhanced font 'Helvetica,15' background rgb "
             "'white'\n"
           : "set terminal pngcairo size 1920,840 enhanced font 'Helvetica,21' background rgb "
             "'white'\n";
  s += io::gnuplot_set_output(output);
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd' lw "
       "1\n";
  s += "set key top left reverse Left samplen 2 spacing 1.15 box lc rgb '#bbbbbb' opaque\n";
  s += detail::plot_data_blocks(d, r, L);
  s += "set multiplot layout 1,2 title " + io::gnuplot_string(title) + " noenhanced font ',16'\n";
  s += detail::panel_measured_against_predicted(L);
  s += detail::panel_against_structure(d, r, L);
  s += "unset multiplot\nunset output\n";
  return s;
}

/// The script gnuplot_script writes for `output` (format from its extension).
inline std::string gnuplot_script(const Dataset& d, const FitResult& r, const std::string& output,
                                  const std::string& title) {
  return gnuplot_script(d, r, plot_format(output), output, title);
}

/// The calibration picture for `output` (its bytes, drawn by gnuplot: io::render_gnuplot; the
/// caller writes them). Throws output_error naming `output` when gnuplot fails.
inline std::string render_plot(const Dataset& d, const FitResult& r, const std::string& output,
                               const std::string& title) {
  return io::render_gnuplot(gnuplot_script(d, r, plot_format(output), "", title), output);
}

}  // namespace gapstiff::calibration
