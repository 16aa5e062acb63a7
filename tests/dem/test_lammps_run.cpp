// Against the real LAMMPS (lmp): the contact law of the exported script (two spheres: Fn and kt of
// Eq. 6), the pressure after `run 0` on a packing made by gapstiff (Love stress, to 0.1 %) and
// the small-strain stiffness of the exported probe against gapstiff's static probe (2 %).
#include <catch2/catch.hpp>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/dem/static_probe.hpp"

using namespace gapstiff::dem;
namespace lmp = gapstiff::dem::lammps;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}
// runs lmp on <stem>.in in the current directory; returns its screen output
std::string run_lmp(const std::string& stem) {
  const std::string cmd = std::string("\"") + GAPSTIFF_LMP + "\" -in " + stem +
                          ".in -log none -screen " + stem + ".out > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string out = slurp(stem + ".out");
  INFO(out);
  REQUIRE(rc == 0);
  return out;
}
std::vector<double> tagged(const std::string& out, const std::string& tag) {
  const auto at = out.find(tag + " ");
  REQUIRE(at != std::string::npos);
  std::istringstream is(out.substr(at + tag.size(), out.find('\n', at) - at - tag.size()));
  std::vector<double> v;
  double x;
  while (is >> x) v.push_back(x);
  return v;
}
const FinesSpecimen& fines() {
  static const FinesSpecimen f = [] {
    ProtocolSettings ps;
    ps.max_equilibration_steps = 100000;
    return prepare_fines(160, 0.05, ps, 11);
  }();
  return f;
}
}  // namespace

TEST_CASE(
    "LAMMPS hertz/material + tangential mindlin/force with E = 2M(1+nu) is Eq. (6): Fn and kt") {
  Simulation s;
  s.cell.length = {0.1, 0.1, 0.1};
  const double r1 = 1e-3, r2 = 1.5e-3, delta = 1e-5, v = 1e-3, dt = 1e-9;
  add_sphere(s.bodies, s.spheres, Phase::fine, 0.05, 0.05, 0.05, r1, 2650);
  add_sphere(s.bodies, s.spheres, Phase::coarse, 0.05 + r1 + r2 - delta, 0.05, 0.05, r2, 2650);
  s.bodies.vy[1] = v;
  s.dt = dt;
  s.neighbors.skin = 1e-4;
  lmp::ExportOptions o;
  o.probe = false;
  o.relax_steps = 0;
  o.damping_gamma = 0.0;
  lmp::export_scene(s, "two_spheres", o);
  // append: one step, then the pair forces (p1..p3 normal? the granular single(): p2 = |Ft|)
  std::ofstream("two_spheres.in", std::ios::app)
      << "compute pf all pair/local fx fy fz p1 p2 p3 p4\n"
      << "compute sf all reduce max c_pf[1] c_pf[5]\n"
      << "thermo_style custom step c_sf[1] c_sf[2]\n"
      << "run 1\n"
      << "print \"GAPSTIFF_PAIR $(c_sf[1]) $(c_sf[2])\"\n";
  const auto vals = tagged(run_lmp("two_spheres"), "GAPSTIFF_PAIR");
  REQUIRE(vals.size() == 2);
  const HertzMindlin hm(s.material);
  const double Rs = HertzMindlin::effective_radius(r1, r2);
  // after one step the overlap is unchanged to ~1e-16 (motion along y only)
  CHECK(std::abs(vals[0]) == Approx(hm.normal_force(Rs, delta)).epsilon(1e-6));
  // tangential displacement v dt in one step: |Ft| = kt v dt
  CHECK(vals[1] == Approx(hm.tangential_stiffness(Rs, delta) * v * dt).epsilon(1e-6));
}

TEST_CASE("LAMMPS pressure after run 0 equals gapstiff's Love-stress p (0.1 %)") {
  for (int variant = 0; variant < 2; ++variant) {
    Simulation sim = fines().sim;
    if (variant == 1) {
      // two sizes, two densities: every 8th sphere 1.05x larger and denser (overlaps grow)
      for (std::size_t i = 0; i < sim.bodies.size(); i += 8) {
        sim.spheres.radius[i] *= 1.05;
        sim.bodies.phase[i] = Phase::coarse;
        sim.bodies.volume[i] *= 1.05 * 1.05 * 1.05;
        sim.bodies.inv_mass[i] /= 1.05 * 1.05 * 1.05 * 2.0;
      }
      sim.invalidate();
    }
    sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
    sim.compute_forces();
    const double p_gap = measure_state(sim, 0).p;
    REQUIRE(p_gap > 0);
    lmp::ExportOptions o;
    o.probe = false;
    o.relax_steps = 0;
    const std::string stem = "pressure_" + std::to_string(variant);
    lmp::export_scene(sim, stem, o);
    const auto v = tagged(run_lmp(stem), "GAPSTIFF_P0");
    REQUIRE(v.size() == 4);
    INFO("variant " << variant << ": gapstiff p = " << p_gap << " Pa, LAMMPS p = " << v[0]
                    << " Pa");
    CHECK(v[0] == Approx(p_gap).epsilon(1e-3));
    WARN("pressure variant " << variant << ": gapstiff " << p_gap << " Pa, LAMMPS " << v[0]
                             << " Pa, relative difference " << (v[0] - p_gap) / p_gap);
    // the three normal stresses: the tangential forces add to each of them (not to their sum) and
    // LAMMPS starts without tangential history, so compare with gapstiff on the imported scene
    Simulation imp = lmp::read_data(stem + ".data", sim.material);
    imp.neighbors.build(imp.cell, imp.bodies, imp.spheres);
    imp.compute_forces();
    CHECK(v[1] == Approx(imp.stress[0]).epsilon(1e-3));
    CHECK(v[2] == Approx(imp.stress[4]).epsilon(1e-3));
    CHECK(v[3] == Approx(imp.stress[8]).epsilon(1e-3));
    CHECK(mean_stress(imp) == Approx(p_gap).epsilon(1e-12));
  }
}

TEST_CASE(
    "LAMMPS small-strain stiffness of the exported script equals gapstiff's static probe (2 %)") {
  // The settled packing at 10 kPa with the probe friction, exported. LAMMPS starts without the
  // tangential forces (a data file carries no contact history), relaxes on the fixed box and
  // writes that state; gapstiff's static probe is run on exactly it (its stiffness needs the
  // overlaps, not the history). LAMMPS measures the normal 3x3 block column by column (strain
  // 1e-5, undamped ramp, damped hold) and the triaxial G from it.
  Simulation sim = fines().sim;
  ProtocolSettings ps;
  ps.max_equilibration_steps = 20000;
  const double p = 10e3;
  equilibrate_isotropic(sim, p, 0.30, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
  lmp::ExportOptions o;
  o.probe_strain = 1e-5;
  o.relaxed_data_file = "probe_g.relaxed.data";
  lmp::export_scene(sim, "probe_g", o);
  const std::string out = run_lmp("probe_g");
  const auto v = tagged(out, "GAPSTIFF_PROBE");
  REQUIRE(v.size() == 1);
  Simulation relaxed = lmp::read_data(o.relaxed_data_file, sim.material);
  relaxed.neighbors.skin = sim.neighbors.skin;
  relaxed.neighbors.build(relaxed.cell, relaxed.bodies, relaxed.spheres);
  relaxed.compute_forces();
  CHECK(mean_stress(relaxed) == Approx(p).epsilon(0.01));
  const StaticProbeResult st = static_probe(relaxed);
  WARN("triaxial G: LAMMPS " << v[0] << " Pa, gapstiff static probe " << st.G_triaxial
                             << " Pa, LAMMPS/static " << v[0] / st.G_triaxial);
  CHECK(v[0] == Approx(st.G_triaxial).epsilon(0.02));
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const auto c = tagged(out, std::string("GAPSTIFF_COLUMN ") + axes[k]);
    REQUIRE(c.size() == 4);
    CHECK(c[0] == Approx(o.probe_strain).epsilon(1e-6));
    INFO("column " << axes[k] << ": LAMMPS " << c[1] << " " << c[2] << " " << c[3] << ", static "
                   << st.C(0, k) << " " << st.C(1, k) << " " << st.C(2, k));
    CHECK(c[1 + k] == Approx(st.C(k, k)).epsilon(0.02));  // the diagonal term
    for (int i = 0; i < 3; ++i)  // off-diagonal terms are ~1/6 of it (measured: 3-8 % higher)
      CHECK(c[1 + i] == Approx(st.C(i, k)).epsilon(0.12));
  }
}
