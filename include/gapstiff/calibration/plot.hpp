/// @file
/// The two pictures a geotechnical reader expects of a calibration (the paper's Figs 12 and 15):
/// (a) measured against predicted G with the 1:1 line and +-10 % bands (log-log), and
/// (b) G against the coarse volume fraction phi_a with the fitted curve of each stress level
/// (for pure fines only: G against the matrix void ratio, the paper's Fig. 8).
/// In (b) every measurement is normalised to a common matrix void ratio e_ref (the median e_m of
/// the pure fines) and to its stress level: G* = G (e_m / e_ref)^alpha (sigma_level / sigma3_m)^n,
/// so points and curves compare like with like; the curve is
/// G(phi_a) = A sigma_r e_ref^-alpha (sigma_level / sigma_r)^n (phi_tilde / (phi_tilde -
/// phi_a))^eta. Output is a self-contained gnuplot script (data in datablocks) rendered by gnuplot
/// to SVG or PNG (pngcairo). Where gnuplot is absent the script is still written so the user can
/// run it.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/io/atomic_file.hpp"

namespace gapstiff::calibration {

enum class PlotFormat { svg, png };

/// The format from a file name's extension, or throws input_error naming the file.
inline PlotFormat plot_format(const std::string& path) {
  auto ends = [&](const char* ext) {
    const std::string e(ext);
    if (path.size() < e.size()) return false;
    std::string tail = path.substr(path.size() - e.size());
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return tail == e;
  };
  if (ends(".svg")) return PlotFormat::svg;
  if (ends(".png")) return PlotFormat::png;
  throw input_error(path, "unknown picture format (use a .svg or .png file name)");
}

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
    if (clusters.empty() || std::log(x / clusters.back().front()) > 0.03) clusters.push_back({});
    clusters.back().push_back(x);
  }
  std::vector<double> levels;
  for (const auto& c : clusters) levels.push_back(c[c.size() / 2]);
  if (levels.size() > 8) {
    std::vector<double> q;
    for (int i = 0; i < 6; ++i)
      q.push_back(sorted[static_cast<std::size_t>(i * (sorted.size() - 1) / 5)]);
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

inline std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "''";
    else if (c == '\n' || c == '\r')
      q += ' ';
    else
      q += c;
  }
  return q + "'";
}

inline std::string g(double x, int sig = 6) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", sig, x);
  return buf;
}

}  // namespace detail

/// The gnuplot script that draws both panels into `output` (format from its extension).
inline std::string gnuplot_script(const Dataset& d, const FitResult& r, const std::string& output,
                                  const std::string& title) {
  using detail::g;
  const PlotFormat fmt = plot_format(output);
  const Parameters<double> p = r.model();
  std::vector<int> level_of;
  const std::vector<double> levels = detail::stress_levels(d, level_of);
  // Reference matrix void ratio: median e_m of the pure fines (all rows if none).
  std::vector<double> em;
  for (const auto& m : d.rows) {
    if (m.is_matrix()) em.push_back(m.e_m());
  }
  if (em.empty()) {
    for (const auto& m : d.rows) em.push_back(m.e_m());
  }
  std::sort(em.begin(), em.end());
  const double e_ref = std::stod(g(em[em.size() / 2], 3));
  double max_phi = 0.0, lo = 1e300, hi = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    max_phi = std::max(max_phi, d.rows[i].phi_a());
    lo = std::min({lo, d.rows[i].G, r.rows[i].G_model});
    hi = std::max({hi, d.rows[i].G, r.rows[i].G_model});
  }
  lo /= 1e6 * 1.12;
  hi *= 1.12 / 1e6;
  const bool structure = std::isfinite(r.parameters[eta_index].value) && max_phi > 0.0;
  const double phi_end = structure ? std::min(1.12 * max_phi + 0.01, 0.97 * p.phi_tilde) : 0.0;
  double e_lo = 1e300, e_hi = 0.0;
  for (const auto& m : d.rows) {
    e_lo = std::min(e_lo, m.e_m());
    e_hi = std::max(e_hi, m.e_m());
  }
  e_lo = 0.97 * e_lo;
  e_hi = 1.03 * e_hi;
  // Panel (b)'s ordinate: G normalised to e_ref (mixtures) and to the row's stress level.
  auto normalised = [&](std::size_t i) {
    const Measurement& m = d.rows[i];
    const double lv = levels[static_cast<std::size_t>(level_of[i])];
    const double void_factor = structure ? std::pow(m.e_m() / e_ref, p.alpha) : 1.0;
    return m.G * void_factor * std::pow(lv / (m.mu_sigma * m.sigma3), p.n);
  };
  const char* colors[8] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                           "#E69F00", "#56B4E9", "#000000", "#999999"};

  std::string s;
  s += "# gapstiff-calibrate: " + title + "\n";
  s += "# Run: gnuplot THIS_FILE  (needs gnuplot >= 5 for datablocks)\n";
  if (fmt == PlotFormat::svg) {
    s += "set terminal svg size 1280,560 dynamic enhanced font 'Helvetica,15' background rgb "
         "'white'\n";
  } else {
    s +=
        "set terminal pngcairo size 1920,840 enhanced font 'Helvetica,21' background rgb 'white'\n";
  }
  s += "set output " + detail::gp_quote(output) + "\n";
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd' lw "
       "1\n";
  s += "set key top left reverse Left samplen 2 spacing 1.15 box lc rgb '#bbbbbb' opaque\n";
  // Data: one block per stress level: G_model G_measured phi_a G_normalised (MPa).
  for (std::size_t l = 0; l < levels.size(); ++l) {
    s += "$L" + std::to_string(l) + " << EOD\n";
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      if (level_of[i] != static_cast<int>(l)) continue;
      const Measurement& m = d.rows[i];
      s += g(r.rows[i].G_model / 1e6, 8) + " " + g(m.G / 1e6, 8) + " " +
           g(structure ? m.phi_a() : m.e_m(), 8) + " " + g(normalised(i) / 1e6, 8) + "\n";
    }
    s += "EOD\n";
    // The fitted curve of this level.
    s += "$C" + std::to_string(l) + " << EOD\n";
    const int steps = 200;
    for (int k = 0; k <= steps; ++k) {
      if (structure) {
        const double phi = phi_end * k / steps;
        const double gm =
            p.A * p.sigma_r * std::pow(e_ref, -p.alpha) * std::pow(levels[l] / p.sigma_r, p.n);
        const double xi = std::pow(p.phi_tilde / (p.phi_tilde - phi), p.eta);
        s += g(phi, 8) + " " + g(gm * xi / 1e6, 8) + "\n";
      } else {  // pure fines only: G against e_m (the paper's Fig. 8)
        const double e = e_lo + (e_hi - e_lo) * k / steps;
        const double gm =
            p.A * p.sigma_r * std::pow(e, -p.alpha) * std::pow(levels[l] / p.sigma_r, p.n);
        s += g(e, 8) + " " + g(gm / 1e6, 8) + "\n";
      }
    }
    s += "EOD\n";
  }
  s += "set multiplot layout 1,2 title " + detail::gp_quote(title) + " noenhanced font ',16'\n";
  // Panel (a).
  s += "set title '(a) Measured against predicted'\n";
  s += "set logscale xy\nset size square\n";
  s += "set xrange [" + g(lo, 4) + ":" + g(hi, 4) + "]\nset yrange [" + g(lo, 4) + ":" + g(hi, 4) +
       "]\n";
  s += "set xlabel 'G predicted (MPa)'\nset ylabel 'G measured (MPa)'\n";
  // 1-2-5 tick labels on the log axes.
  std::string ticks;
  for (double dec = std::pow(10.0, std::floor(std::log10(lo))); dec <= hi; dec *= 10.0) {
    const std::vector<double> steps = hi / lo < 4.0 ? std::vector<double>{1, 1.5, 2, 3, 4, 5, 6, 8}
                                      : hi / lo < 20.0 ? std::vector<double>{1, 2, 3, 5}
                                                       : std::vector<double>{1, 2, 5};
    for (double f : steps) {
      const double t = f * dec;
      if (t >= lo && t <= hi) ticks += std::string(ticks.empty() ? "" : ", ") + g(t, 3);
    }
  }
  s += "set xtics (" + ticks + ")\nset ytics (" + ticks + ")\nset mxtics 10\nset mytics 10\n";
  s += "plot x w l lc rgb '#333333' lw 1.5 title '1:1', \\\n";
  s += "     1.1*x w l lc rgb '#888888' dt 2 lw 1.2 title '±10 %', 0.9*x w l lc rgb '#888888' dt 2 "
       "lw 1.2 notitle";
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::string c = colors[l % 8];
    s += ", \\\n     $L" + std::to_string(l) + " u 1:2 w p pt 7 ps 1.5 lc rgb '" + c + "' title '" +
         g(levels[l] / 1e3, 4) + " kPa'";
  }
  s += "\n";
  // Panel (b).
  // Keep the data readable: the curves rise to the pole at phi_tilde; clip them above the data.
  double top = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) top = std::max(top, normalised(i));
  s += "unset logscale\nset size nosquare\nset autoscale\nset yrange [0:" + g(1.35 * top / 1e6, 3) +
       "]\nset xtics auto\nset ytics auto\nset mxtics default\nset mytics default\n";
  if (structure) {
    s += "set title '(b) G against coarse fraction, normalised to e_m = " + g(e_ref, 3) + "'\n";
    s += "set xlabel 'coarse volume fraction φ_a'\n";
    s += "set ylabel 'G (e_m/" + g(e_ref, 3) + ")^{α} (σ_{level}/σ_3)^{n}  (MPa)'\n";
    s += "set xrange [0:" + g(std::max(phi_end, 0.05), 3) + "]\n";
  } else {
    s += "set title '(b) G against matrix void ratio (pure fines)'\n";
    s += "set xlabel 'matrix void ratio e_m'\n";
    s += "set ylabel 'G (σ_{level}/σ_3)^{n}  (MPa)'\n";
    s += "set xrange [" + g(e_lo, 3) + ":" + g(e_hi, 3) + "]\n";
    s += "set key bottom left\n";  // the curves fall with e_m: the lower left is free
  }
  std::string model_title = "model";
  if (structure) {
    model_title += ", η = " + g(r.parameters[eta_index].value, 3) + ", φ̃_a = " + g(p.phi_tilde, 3);
  }
  s += "plot NaN w l lc rgb '#333333' lw 2 title '" + model_title + "'";
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::string c = colors[l % 8];
    const std::string li = std::to_string(l);
    s += ", \\\n     $C" + li + " u 1:2 w l lw 2 lc rgb '" + c + "' notitle";
    s += ", \\\n     $L" + li + " u 3:4 w p pt 7 ps 1.5 lc rgb '" + c + "' title '" +
         g(levels[l] / 1e3, 4) + " kPa'";
  }
  s += "\nunset multiplot\nunset output\n";
  return s;
}

/// The gnuplot command: $GAPSTIFF_GNUPLOT if set, else "gnuplot".
inline std::string gnuplot_command() {
  const char* env = std::getenv("GAPSTIFF_GNUPLOT");
  return env && *env ? std::string(env) : std::string("gnuplot");
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// True if the gnuplot command runs.
inline bool gnuplot_available() {
  const std::string cmd = shell_quote(gnuplot_command()) + " --version >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

/// Renders the script that make_script(output_name) returns to a temporary file next to
/// `output` and returns its name (the caller renames it into place once every other output is
/// ready). Throws output_error on failure.
template <class MakeScript>
std::string render_script_to_temporary(const std::string& output, MakeScript&& make_script) {
  const std::string ext = plot_format(output) == PlotFormat::svg ? ".svg" : ".png";
  const std::string tmp_out = output + ".tmp-" + std::to_string(::getpid()) + ext;
  const std::string tmp_script = output + ".tmp-" + std::to_string(::getpid()) + ".gp";
  io::write_file_atomically(tmp_script, make_script(tmp_out));
  const std::string cmd = shell_quote(gnuplot_command()) + " " + shell_quote(tmp_script) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  std::remove(tmp_script.c_str());
  if (rc != 0 || ::access(tmp_out.c_str(), R_OK) != 0) {
    std::remove(tmp_out.c_str());
    throw output_error("gnuplot failed to draw '" + output + "' (exit status " +
                       std::to_string(rc) + ")");
  }
  return tmp_out;
}

/// The calibration picture rendered to a temporary file (see render_script_to_temporary).
inline std::string render_plot_to_temporary(const Dataset& d, const FitResult& r,
                                            const std::string& output, const std::string& title) {
  return render_script_to_temporary(
      output, [&](const std::string& out) { return gnuplot_script(d, r, out, title); });
}

}  // namespace gapstiff::calibration
