// gapstiff-umat-driver's outputs: the table of the four stress paths (stress_paths.hpp), their
// data file, the gnuplot script of the two panels and the picture, written all or none.
#pragma once

#include <gapstiff/io/format.hpp>
#include <gapstiff/io/gnuplot.hpp>
#include <gapstiff/io/output_set.hpp>
#include <iostream>
#include <sstream>
#include <string>

#include "stress_paths.hpp"

namespace umat_driver {

using gapstiff::io::format_exponent;
using gapstiff::io::format_fixed;
using gapstiff_umat::PathRow;
using gapstiff_umat::StressPaths;

/// What the table's heading names: where the constants come from ("preset dem-spherical",
/// "fit FILE"), the material and how it is integrated.
struct RunLabel {
  std::string source;
  double psi_a, e0, nu;
  std::string rule;
};

inline void print_row(std::ostream& os, const PathRow& r) {
  os << gapstiff::io::pad_right(r.path, 16) << format_exponent(r.strain, 3, 11)
     << format_fixed(r.p / 1e3, 2, 10) << format_fixed(r.sigma3 / 1e3, 2, 10)
     << format_fixed(r.e, 5, 9) << format_fixed(r.phi_a, 5, 9)
     << format_fixed(r.G_secant / 1e6, 4, 12) << format_fixed(r.G_closed / 1e6, 4, 12)
     << format_exponent((r.G_secant - r.G_closed) / r.G_closed, 2, 11)
     << format_fixed(r.G_closed_p / 1e6, 4, 13) << '\n';
}

/// The table of every state, K0 and the closed cycle's work and strain residue.
inline void print_table(std::ostream& os, const RunLabel& label, const StressPaths& paths) {
  os << "gapstiff-umat-driver: " << label.source << ", psi_a = " << label.psi_a
     << ", e0 = " << label.e0 << " at 10 kPa, nu = " << label.nu << ", rule = " << label.rule
     << "\n"
     << "sigma3 of the closed form: p' on isotropic and oedometric paths (the UMAT's "
        "convention), the cell pressure for triaxial probes\n"
     << "G_secant: isotropic/oedometric = d tau / d gamma of a 1e-6 shear probe; triaxial = "
        "q / (3 eps_s) of the probe so far, against G_cf at its start state (e0, cell "
        "pressure); last column: the closed form at the row's own (e, p')\n\n";
  os << "path              strain      p'[kPa] s3[kPa]   e        phi_a    "
        "G_sec[MPa]  G_cf[MPa]   rel.diff  G(e,p')[MPa]\n";
  for (const PathRow& r : paths.rows) print_row(os, r);
  os << "\noedometric K0 = d sigma_h / d sigma_v = " << paths.k0
     << " (isotropic elasticity: nu / (1 - nu) = " << label.nu / (1 - label.nu) << ")\n";
  os << "closed stress cycle (p' 100 -> 120 kPa, q 0 -> 20 kPa and back, 40 increments): "
        "work over the cycle = "
     << paths.cycle_work << " J/m^3 = " << 100.0 * paths.cycle_work / paths.cycle_first_leg_work
     << " % of the work of its first leg (" << paths.cycle_first_leg_work
     << " J/m^3; zero for a hyperelastic law); strain residue eps_v = " << paths.residue_eps_v
     << ", eps_s = " << paths.residue_eps_s << "\n";
}

/// The data file (12 significant digits): four gnuplot index blocks (isotropic, oedometric, the end of each triaxial
/// probe, the closed cycle's strain path).
inline std::string paths_data(const StressPaths& paths) {
  std::ostringstream dat;
  dat.precision(12);  // the states and moduli to compare with gapstiff-evaluate's
  dat << "# gapstiff-umat-driver: path strain p'[kPa] sigma3[kPa] e phi_a G_secant[MPa] "
         "G_closed[MPa]\n";
  auto line = [&](const PathRow& r) {
    dat << r.strain << ' ' << r.p / 1e3 << ' ' << r.sigma3 / 1e3 << ' ' << r.e << ' ' << r.phi_a
        << ' ' << r.G_secant / 1e6 << ' ' << r.G_closed / 1e6 << '\n';
  };
  for (const char* prefix : {"isotropic", "oedometric"}) {  // index 0, 1
    for (const PathRow& r : paths.rows)
      if (r.path.rfind(prefix, 0) == 0) line(r);
    dat << "\n\n";
  }
  for (const PathRow& r : paths.triaxial_ends) line(r);  // index 2
  dat << "\n\n";
  for (const auto& c : paths.cycle)  // index 3: eps_v eps_s p'[kPa] q[kPa]
    dat << c.eps_v << ' ' << c.eps_s << ' ' << c.p_kPa << ' ' << c.q_kPa << '\n';
  return dat.str();
}

/// The gnuplot script of the two panels: the data from `data` (a quoted file name or a
/// datablock), the picture into `output` (standard output when empty).
inline std::string paths_script(const std::string& data, const std::string& output,
                                const std::string& source, double psi_a) {
  std::ostringstream title;
  title << "G of libgapstiff_umat vs closed-form shear_modulus (" << source << ", psi_a = " << psi_a
        << ")";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,520 font ',10'\n"
     << gapstiff::io::gnuplot_set_output(output)
     << "set termoption noenhanced\nset multiplot layout 1,2\n"
     << "set title " << gapstiff::io::gnuplot_string(title.str()) << "\n"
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
inline bool write_outputs(const std::string& out, const std::string& dat, const std::string& source,
                          double psi_a, bool no_plot) {
  const std::string png = out + ".png";
  gapstiff::io::OutputSet outputs;
  outputs.add(out + ".dat", dat);
  outputs.add(out + ".gp",
              paths_script(gapstiff::io::gnuplot_string(out + ".dat"), png, source, psi_a));
  const bool draw = !no_plot && gapstiff::io::gnuplot_available();
  if (draw) {
    const std::string script =
        "$paths << EOD\n" + dat + "EOD\n" + paths_script("$paths", "", source, psi_a);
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

}  // namespace umat_driver
