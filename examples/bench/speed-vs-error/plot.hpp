// The pictures of the report, drawn by gnuplot from the rows themselves (gapstiff/io/picture.hpp):
// - speed against error: one panel per section, each on its own error measure, every point
//   identified by the legend (and a short label where a method has several settings), the
//   Pareto front of each panel and the targets the README states;
// - the REV size: the spread std(G)/mean(G) across seeds and the time per state against the
//   number of fines.
// Each panel's datablock holds one line per row of its section, in the CSV's order and with the
// CSV's numbers (seconds, error) as written there.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gapstiff/io/format.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/picture.hpp>
#include <string>
#include <vector>

#include "report.hpp"

namespace speed_vs_error {

/// Errors below this (exactly 0 included) are drawn at it on a log axis: a log axis has no 0.
inline constexpr double plot_error_floor = 1e-17;

/// The spread std(G)/mean(G) the REV picture marks: the size a DEM user asks for.
inline constexpr double rev_target_spread = 0.02;

/// How one section is drawn: its title, axes and the targets its README states.
struct PanelStyle {
  std::string title;
  std::string xlabel;
  double x_scale = 1.0;  ///< seconds times this is the abscissa (1e9: ns)
  std::string ylabel;
  bool log_y = true;
  std::vector<std::pair<double, std::string>> x_targets;  ///< vertical lines (abscissa units)
  std::vector<std::pair<double, std::string>> y_targets;  ///< horizontal lines
};

inline PanelStyle panel_style(const std::string& section) {
  PanelStyle p;
  if (section == "model") {
    p.title = "Model evaluation (Eqs. 10-17), one core";
    p.xlabel = "median time per state (ns)";
    p.x_scale = 1e9;
    p.ylabel = "max error vs quad (ulps × (1+κ); ∇: × (2+κ))";
    p.log_y = false;
    p.x_targets = {{25.0, "target: scalar double < 25 ns"},
                   {5.0, "target: vectorised double < 5 ns"}};
  } else if (section == "calibration") {
    p.title = "Calibration against the dem-spherical truth (1 % noise)";
    p.xlabel = "median time per fit (s)";
    p.ylabel = "max |p/p_{true} - 1|, p = A, α, n, η";
    p.x_targets = {{100e-6, "target: 30-row fit < 100 µs"}};
  } else if (section == "dem") {
    p.title = "DEM stiffness probes, fines at 100 kPa, one core";
    p.xlabel = "median time per probe (s)";
    p.ylabel = "|G / G_{static, reg 1e-13} - 1|";
    p.y_targets = {{0.01, "target: 1 % of G"}};
  } else if (section == "dem-rev") {
    p.title = "DEM REV size: spread across seeds";
    p.xlabel = "median time per state (s)";
    p.ylabel = "std(G) / mean(G) across seeds";
    p.y_targets = {{rev_target_spread, "2 % spread"}};
  } else {
    p.title = section;
    p.xlabel = "median time per unit (s)";
    p.ylabel = "error (the section's own measure)";
  }
  return p;
}

/// A point's look: colour and point type, and its entry in the legend.
struct PointStyle {
  int color = 0;
  int shape = 0;
  std::string label;  ///< drawn beside the point; empty: the legend alone names it
};

struct LegendEntry {
  std::string text;
  int color;  ///< -1: grey (a shape's meaning, not a method's)
  int shape;
};

namespace detail {

inline const char* color_of(int k) {
  static const char* colors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
                                 "#000000", "#999999", "#8C564B", "#1F3A93", "#B8860B", "#7B2D8E"};
  return k < 0 ? "#666666" : colors[k % 12];
}
/// gnuplot point types: filled circle, square, triangle, diamond, pentagon, then open ones.
inline int point_type(int shape) {
  static const int filled[] = {7, 5, 9, 13, 15, 11};
  return filled[shape % 6];
}
inline int open_point_type(int shape) {
  static const int open[] = {6, 4, 8, 12, 14, 10};
  return open[shape % 6];
}

inline int index_of(std::vector<std::string>& keys, const std::string& key) {
  const auto it = std::find(keys.begin(), keys.end(), key);
  if (it != keys.end()) return static_cast<int>(it - keys.begin());
  keys.push_back(key);
  return static_cast<int>(keys.size() - 1);
}

/// "N rows" at the head of a calibration setting, or the whole setting.
inline std::string head_before(const std::string& s, const std::string& marker) {
  const auto k = s.find(marker);
  return k == std::string::npos ? s : s.substr(0, k + marker.size());
}

inline std::string replaced(std::string s, const std::string& from, const std::string& to) {
  for (auto k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size())) {
    s.replace(k, from.size(), to);
  }
  return s;
}

/// The tics of a log axis from lo to hi: powers of ten over three decades or more, else the
/// 1-2-5 steps between them as plain numbers.
inline std::string log_axis(const char* axis, double lo, double hi) {
  const std::string a(axis);
  if (!(lo > 0.0) || !(hi > lo) || hi > 1000.0 * lo) {
    return "set " + a + "tics auto\nset format " + a + " '10^{%L}'\n";
  }
  std::string ticks;
  for (double dec = std::pow(10.0, std::floor(std::log10(lo))); dec <= hi; dec *= 10.0) {
    for (double f : {1.0, 2.0, 5.0}) {
      const double t = f * dec;
      if (t >= lo && t <= hi) {
        ticks += (ticks.empty() ? "" : ", ") + gapstiff::io::format_significant(t, 3);
      }
    }
  }
  return "set " + a + "tics (" + ticks + ")\nset format " + a + " '%g'\n";
}

/// A text as a gnuplot double-quoted string in a datablock (a double quote becomes a single).
inline std::string data_string(const std::string& s) {
  return "\"" + replaced(replaced(s, "\"", "'"), "\\", "/") + "\"";
}

}  // namespace detail

/// The looks of a section's rows and its legend. Model rows: one legend entry each. Calibration
/// rows: the colour is the method, the shape the data set size, open points the data with
/// outliers. DEM and REV rows: the colour is the method, a label names the setting where a
/// method has several (the tolerance, the step count, the size).
inline std::vector<PointStyle> point_styles(const std::vector<const Row*>& rows,
                                            std::vector<LegendEntry>& legend) {
  std::vector<PointStyle> out;
  std::vector<std::string> methods, shapes;
  if (rows.empty()) return out;
  const std::string section = rows.front()->section;
  for (const Row* r : rows) {
    PointStyle p;
    if (section == "model") {
      p.color = detail::index_of(methods, r->method + " — " + r->setting);
      p.shape = p.color;
    } else if (section == "calibration") {
      p.color = detail::index_of(methods, r->method);
      p.shape = detail::index_of(shapes, detail::head_before(r->setting, " rows"));
      if (r->setting.find("outliers") != std::string::npos) p.shape += 100;  // open
    } else {
      p.color = detail::index_of(methods, r->method);
      p.shape = p.color;
      std::string s = r->setting;
      const auto bodies = s.find(" bodies, ");
      if (bodies != std::string::npos) s = s.substr(bodies + 9);
      s = detail::replaced(s, "energy tol ", "tol ");
      s = detail::replaced(s, "eps_a 1e-5 in ", "");
      s = detail::replaced(s, " iterations", " it.");
      if (section == "dem-rev") s = detail::head_before(s, " fines");
      const auto same = std::count_if(rows.begin(), rows.end(),
                                      [&](const Row* o) { return o->method == r->method; });
      // a method with one setting: the legend names it (a REV size is always named)
      if (same > 1 || section == "dem-rev") p.label = s;
    }
    out.push_back(p);
  }
  for (std::size_t k = 0; k < methods.size(); ++k) {
    legend.push_back({methods[k], static_cast<int>(k), static_cast<int>(k)});
  }
  if (section == "calibration") {
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      legend.push_back({shapes[k], -1, static_cast<int>(k)});
    }
    legend.push_back({"open: with outliers (G × 0.6)", -1, 100});
  }
  return out;
}

/// The indices (into `x`, `y`) of the Pareto front: no other point is both faster and more
/// accurate; in increasing time.
inline std::vector<std::size_t> pareto_front(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  std::vector<std::size_t> order(x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x[a] < x[b] || (x[a] == x[b] && y[a] < y[b]);
  });
  std::vector<std::size_t> front;
  double best = INFINITY;
  for (std::size_t k : order) {
    if (y[k] < best) {
      front.push_back(k);
      best = y[k];
    }
  }
  return front;
}

/// The sections of `rows` in their first order.
inline std::vector<std::string> sections_of(const std::vector<Row>& rows) {
  std::vector<std::string> out;
  for (const Row& r : rows) {
    if (std::find(out.begin(), out.end(), r.section) == out.end()) out.push_back(r.section);
  }
  return out;
}

/// One panel: its datablocks ($P<k>: seconds, error (as in the CSV), colour, shape, label, one
/// line per row; $F<k>: the Pareto front in the panel's units) and its plot command.
inline std::string speed_vs_error_panel(const std::vector<Row>& all, const std::string& section,
                                        std::size_t k) {
  using gapstiff::io::format_significant;
  using gapstiff::io::gnuplot_string;
  std::vector<const Row*> rows;
  for (const Row& r : all) {
    if (r.section == section) rows.push_back(&r);
  }
  const PanelStyle st = panel_style(section);
  std::vector<LegendEntry> legend;
  const std::vector<PointStyle> looks = point_styles(rows, legend);
  const std::string K = std::to_string(k);
  std::string points;
  std::vector<double> x, y;
  std::vector<std::size_t> drawable;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = *rows[i];
    points += format_significant(r.seconds) + " " + format_significant(r.error) + " " +
              std::to_string(looks[i].color) + " " + std::to_string(looks[i].shape) + " " +
              detail::data_string(looks[i].label) + "\n";
    // the baseline (error "(none)") is drawn but is no method: not on the front
    if (r.seconds > 0.0 && std::isfinite(r.seconds) && std::isfinite(r.error) &&
        r.error_kind != "(none)") {
      x.push_back(r.seconds * st.x_scale);
      y.push_back(st.log_y ? std::max(std::abs(r.error), plot_error_floor) : std::abs(r.error));
      drawable.push_back(i);
    }
  }
  std::string front;
  for (std::size_t j : pareto_front(x, y)) {
    front += format_significant(x[j]) + " " + format_significant(y[j]) + "\n";
  }
  std::string s = gapstiff::io::gnuplot_datablock("P" + K, points);
  s += gapstiff::io::gnuplot_datablock("F" + K, front);
  s += "set title " + gnuplot_string(st.title) + "\n";
  s += "set xlabel " + gnuplot_string(st.xlabel) + "\nset ylabel " + gnuplot_string(st.ylabel) +
       "\n";
  double xlo = INFINITY, xhi = 0, ylo = INFINITY, yhi = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    xlo = std::min(xlo, x[j]);
    xhi = std::max(xhi, x[j]);
    ylo = std::min(ylo, y[j]);
    yhi = std::max(yhi, y[j]);
  }
  for (const auto& t : st.x_targets) {
    xlo = std::min(xlo, t.first);
    xhi = std::max(xhi, t.first);
  }
  for (const auto& t : st.y_targets) {
    ylo = std::min(ylo, t.first);
    yhi = std::max(yhi, t.first);
  }
  if (x.empty()) {
    xlo = 1e-9 * st.x_scale;
    xhi = st.x_scale;
    ylo = st.log_y ? 1e-6 : 0.0;
    yhi = 1.0;
  }
  for (const Row* r : rows) {  // the baseline, off the front, is still in the range
    if (r->seconds > 0.0 && std::isfinite(r->seconds)) {
      xlo = std::min(xlo, r->seconds * st.x_scale);
      xhi = std::max(xhi, r->seconds * st.x_scale);
    }
  }
  const double xpad = std::pow(10.0, 0.25);
  s += "set logscale x\n" + detail::log_axis("x", xlo / xpad, xhi * xpad);
  s += st.log_y ? "set logscale y\n" + detail::log_axis("y", ylo / 4.0, yhi * 4.0)
                : "unset logscale y\nset ytics auto\nset format y '%g'\n";
  s += "set xrange [" + format_significant(xlo / xpad, 3) + ":" +
       format_significant(xhi * xpad, 3) + "]\n";
  if (st.log_y) {
    s += "set yrange [" + format_significant(ylo / 4.0, 3) + ":" +
         format_significant(yhi * 4.0, 3) + "]\n";
  } else {
    s += "set yrange [0:" + format_significant(std::max(yhi, 1e-300) * 1.25, 3) + "]\n";
  }
  s += "unset arrow\nunset label\n";
  int tag = 1;
  for (const auto& t : st.x_targets) {
    s += "set arrow " + std::to_string(tag) + " from " + format_significant(t.first) +
         ", graph 0 to " + format_significant(t.first) +
         ", graph 1 nohead dt 2 lw 1.5 lc rgb '#B22222'\n";
    s += "set label " + std::to_string(tag) + " " + gnuplot_string(t.second) + " at " +
         format_significant(t.first) + ", graph " + (tag % 2 == 1 ? "0.95" : "0.85") +
         " right offset -0.5,0 tc rgb '#B22222' font ',11'\n";
    ++tag;
  }
  for (const auto& t : st.y_targets) {
    s += "set arrow " + std::to_string(tag) + " from graph 0, first " +
         format_significant(t.first) + " to graph 1, first " + format_significant(t.first) +
         " nohead dt 2 lw 1.5 lc rgb '#B22222'\n";
    s += "set label " + std::to_string(tag) + " " + gnuplot_string(t.second) +
         " at graph 0.02, first " + format_significant(t.first) +
         " offset 0,0.6 tc rgb '#B22222' font ',11'\n";
    ++tag;
  }
  const std::string xs = format_significant(st.x_scale);
  const std::string yv = st.log_y ? "($2 < " + format_significant(plot_error_floor) + " ? " +
                                        format_significant(plot_error_floor) + " : abs($2))"
                                  : "(abs($2))";
  s += "plot $F" + K + " u 1:2 w steps lw 2 lc rgb '#444444' dt 1 title 'Pareto front'";
  // one plot clause per legend entry: the points of that colour (or shape), filled or open
  for (const LegendEntry& e : legend) {
    const bool is_shape = e.color < 0;
    const bool open = e.shape >= 100;
    const int pt =
        open ? detail::open_point_type(is_shape ? 0 : e.shape) : detail::point_type(e.shape);
    if (is_shape) {
      s += ", \\\n     NaN w p pt " + std::to_string(pt) + " ps 1.4 lc rgb '#666666' title " +
           gnuplot_string(e.text);
      continue;
    }
    // points of this colour: filled shapes, then (calibration) open ones
    const std::string sel =
        "($3 == " + std::to_string(e.color) + " && $4 < 100 ? " + yv + " : NaN)";
    const std::string sel_open =
        "($3 == " + std::to_string(e.color) + " && $4 >= 100 ? " + yv + " : NaN)";
    const std::string c = detail::color_of(e.color);
    if (section == "calibration") {
      for (int shape = 0; shape < 6; ++shape) {
        const std::string sh = std::to_string(shape);
        s += ", \\\n     $P" + K + " u ($1*" + xs + "):($4 == " + sh + " ? " + sel +
             " : NaN) w p pt " + std::to_string(detail::point_type(shape)) + " ps 1.4 lc rgb '" +
             c + "' " + (shape == 0 ? "title " + gnuplot_string(e.text) : std::string("notitle"));
        s += ", \\\n     $P" + K + " u ($1*" + xs + "):($4 == " + std::to_string(100 + shape) +
             " ? " + sel_open + " : NaN) w p pt " + std::to_string(detail::open_point_type(shape)) +
             " ps 1.4 lw 1.5 lc rgb '" + c + "' notitle";
      }
    } else {
      s += ", \\\n     $P" + K + " u ($1*" + xs + "):" + sel + " w p pt " + std::to_string(pt) +
           " ps 1.5 lc rgb '" + c + "' title " + gnuplot_string(e.text);
    }
  }
  s += ", \\\n     $P" + K + " u ($1*" + xs + "):" + yv +
       ":5 w labels left offset 0.8,0.35 font ',10' tc rgb '#333333' notitle\n";
  return s;
}

/// The gnuplot script drawing `rows` into `output` (standard output when empty): one panel per
/// section, stacked, each with its legend on its right.
inline std::string speed_vs_error_script(const std::vector<Row>& rows,
                                         gapstiff::io::PictureFormat format,
                                         const std::string& output) {
  const std::vector<std::string> sections = sections_of(rows);
  const std::size_t n = std::max<std::size_t>(sections.size(), 1);
  std::string s = "# gapstiff-speed-vs-error: time against error, one panel per section\n";
  s += "# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablocks $P<k>: seconds, error (as in the "
       "CSV), colour, shape, label; $F<k>: the Pareto front\n";
  s += gapstiff::io::gnuplot_terminal(format, 1400, static_cast<int>(420 * n), 13);
  s += gapstiff::io::gnuplot_set_output(output);
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd'\n";
  s += "set key at screen 0.63, graph 1 left top Left reverse samplen 1.5 spacing 1.1 box lc "
       "rgb '#bbbbbb' font ',11' noenhanced\n";
  s += "set lmargin 12\nset rmargin at screen 0.61\n";
  s += "set multiplot layout " + std::to_string(n) + ",1\n";
  if (sections.empty()) s += "set title 'no rows'\nplot NaN notitle\n";
  for (std::size_t k = 0; k < sections.size(); ++k) {
    s += speed_vs_error_panel(rows, sections[k], k);
  }
  s += "unset multiplot\nunset output\n";
  return s;
}

/// The number of fines of a REV row (its setting starts "N fines"); 0 when it does not.
inline double rev_fines(const Row& r) { return std::strtod(r.setting.c_str(), nullptr); }

/// The REV picture: (a) std(G)/mean(G) across seeds against the fines, with the 2 % line and
/// the fit c / sqrt(N) (the spread of a mean over N independent grains) and the size it gives
/// for 2 %; (b) the time per state against the fines, with its power-law fit. Datablock $R:
/// fines, spread, seconds (as in the CSV), one line per REV row.
inline std::string rev_script(const std::vector<Row>& rows, gapstiff::io::PictureFormat format,
                              const std::string& output) {
  using gapstiff::io::format_significant;
  using gapstiff::io::gnuplot_string;
  std::string data;
  std::vector<double> N, cv, T;
  std::string seeds;
  for (const Row& r : rows) {
    if (r.section != "dem-rev") continue;
    data += format_significant(rev_fines(r)) + " " + format_significant(r.error) + " " +
            format_significant(r.seconds) + "\n";
    if (rev_fines(r) > 0 && r.error > 0 && r.seconds > 0) {
      N.push_back(rev_fines(r));
      cv.push_back(r.error);
      T.push_back(r.seconds);
    }
    const auto comma = r.setting.find(", ");
    if (comma != std::string::npos) {
      const std::string k = std::to_string(std::atoi(r.setting.c_str() + comma + 2));
      if (seeds.find(k) == std::string::npos) seeds += (seeds.empty() ? "" : " or ") + k;
    }
  }
  // spread = c / sqrt(N): ln c = mean(ln cv + ln N / 2); time = a N^b by least squares in logs
  double lnc = 0, mx = 0, my = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < N.size(); ++k) {
    lnc += std::log(cv[k]) + 0.5 * std::log(N[k]);
    mx += std::log(N[k]);
    my += std::log(T[k]);
  }
  const double m = static_cast<double>(N.size());
  std::string s = "# gapstiff-speed-vs-error: the DEM REV size (static probe, fines at 100 kPa)\n";
  s += "# Run: gnuplot THIS_FILE (gnuplot >= 5). Datablock $R: fines, std(G)/mean(G), seconds "
       "per state (as in the CSV)\n";
  s += gapstiff::io::gnuplot_terminal(format, 1400, 560, 14);
  s += gapstiff::io::gnuplot_set_output(output);
  s += "set encoding utf8\nset border lw 1.2\nset tics out nomirror\nset grid lc rgb '#dddddd'\n";
  s += "set key top right Left reverse box lc rgb '#bbbbbb' opaque font ',12'\n";
  s += gapstiff::io::gnuplot_datablock("R", data);
  s += "set multiplot layout 1,2 title " +
       gnuplot_string("DEM REV size: static probe of fines at 100 kPa" +
                      (seeds.empty() ? std::string() : ", " + seeds + " seeds per size") +
                      ", one core") +
       "\n";
  s += "set logscale xy\nset xlabel 'fines in the specimen (count)'\n";
  std::string ticks;  // the sizes run, as plain numbers
  for (double n : N) {
    const std::string t = format_significant(n);
    if (ticks.find(" " + t + ",") == std::string::npos) ticks += " " + t + ",";
  }
  if (!ticks.empty()) {
    ticks.pop_back();
    s += "set xtics (" + ticks + ") format '%g'\nset mxtics 10\n";
  }
  double nlo = 100, nhi = 1e4;
  if (!N.empty()) {
    nlo = *std::min_element(N.begin(), N.end()) / 1.5;
    nhi = *std::max_element(N.begin(), N.end()) * 1.5;
  }
  std::string fit_cv = "NaN", fit_t = "NaN", cv_title = "c / √N", t_title = "a N^b";
  if (m >= 1) {
    const double c = std::exp(lnc / m);
    const double n2 = c * c / (rev_target_spread * rev_target_spread);
    fit_cv = format_significant(c) + "/sqrt(x)";
    const double magnitude = std::pow(10.0, std::floor(std::log10(n2)) - 1);  // 2 digits
    cv_title = "fit " + format_significant(c, 3) + " / √N: 2 % at N ≈ " +
               format_significant(std::round(n2 / magnitude) * magnitude, 8);
    nhi = std::max(nhi, std::min(n2 * 1.5, 1e7));
  }
  if (m >= 2) {
    mx /= m;
    my /= m;
    for (std::size_t k = 0; k < N.size(); ++k) {
      sxx += (std::log(N[k]) - mx) * (std::log(N[k]) - mx);
      sxy += (std::log(N[k]) - mx) * (std::log(T[k]) - my);
    }
    const double b = sxx > 0 ? sxy / sxx : 0.0;
    const double a = std::exp(my - b * mx);
    fit_t = format_significant(a) + "*x**" + format_significant(b);
    t_title = "fit " + format_significant(a, 3) + " s × N^{" + format_significant(b, 3) + "}";
  }
  s += "set xrange [" + format_significant(nlo, 3) + ":" + format_significant(nhi, 3) + "]\n";
  s += "set title '(a) Spread of G across seeds'\nset ylabel 'std(G) / mean(G) (relative)'\n";
  s += "set format y '%g'\n";
  s += "plot $R u 1:2 w p pt 7 ps 1.6 lc rgb '#0072B2' title 'DEM, static probe', \\\n";
  s += "     " + fit_cv + " w l lw 2 lc rgb '#0072B2' dt 2 title " + gnuplot_string(cv_title) +
       ", \\\n";
  s += "     " + format_significant(rev_target_spread) +
       " w l lw 1.5 lc rgb '#B22222' dt 3 title '2 % spread'\n";
  s += "set title '(b) Cost of one state (prepare, equilibrate, static probe)'\n";
  s += "set ylabel 'median time per state (s)'\n";
  s += "plot $R u 1:3 w p pt 5 ps 1.6 lc rgb '#D55E00' title 'DEM, one core', \\\n";
  s += "     " + fit_t + " w l lw 2 lc rgb '#D55E00' dt 2 title " + gnuplot_string(t_title) + "\n";
  s += "unset multiplot\nunset output\n";
  return s;
}

/// Throws input_error (`option`) unless `path` names an .svg or .png picture.
inline void check_picture_name(const std::string& path, const std::string& option) {
  gapstiff::io::picture_format(path, option);
}

}  // namespace speed_vs_error
