// gapstiff-dem-lammps-bench: the same packing, the same fixed number of steps in gapstiff and in
// LAMMPS (1 core each, then 2: OpenMP threads for gapstiff, MPI ranks for LAMMPS), printing
// contact updates per second (touching contacts x steps / wall time of the stepping loop), their
// ratio, and the mean stress each code computes at the start and at the end.
// Both start from the data file (no tangential history in either); the cell is held fixed (all
// axes strain rate 0). Damping differs (gapstiff: local non-viscous; LAMMPS: fix viscous), so the
// end stresses agree only as far as the packing is in equilibrium.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/io/process.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;

namespace {
struct Row {
  std::string code;
  int cores = 1;
  double seconds = 0, contacts = 0, rate = 0, p0 = 0, p1 = 0;
  bool ok = false;
};

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

bool tagged(const std::string& out, const std::string& tag, std::vector<double>& v) {
  const auto at = out.rfind(tag + " ");
  if (at == std::string::npos) return false;
  std::istringstream is(out.substr(at + tag.size(), out.find('\n', at) - at - tag.size()));
  v.clear();
  double x;
  while (is >> x) v.push_back(x);
  return !v.empty();
}
/// gapstiff stepping `base` for `steps` on n OpenMP threads (none without OpenMP).
std::optional<Row> run_gapstiff(const Simulation& base, std::uint64_t steps, int n, std::size_t nc0,
                                double p_start) {
  Row r;
  r.code = "gapstiff";
  r.cores = n;
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  if (n > 1) {
    std::printf("gapstiff built without OpenMP: %d threads skipped\n", n);
    return std::nullopt;
  }
#endif
  Simulation sim = base;
  sim.step_count = 0;
  std::size_t nc_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& c : sim.neighbors.pairs) nc_sum += c.delta > 0;
  r.contacts = 0.5 * static_cast<double>(nc0 + nc_sum);
  r.rate = r.contacts * static_cast<double>(steps) / r.seconds;
  r.p0 = p_start;
  sim.compute_forces();
  r.p1 = mean_stress(sim);
  r.ok = true;
  return r;
}

/// Writes <work>/bench.data and bench.in: the scene, then `steps` steps with the contact counts.
void write_lammps_run(const Simulation& base, const std::string& work, std::uint64_t steps) {
  std::filesystem::create_directories(work);
  lammps::ExportOptions eo;
  eo.probe = false;
  lammps::export_scene(base, work + "/bench", eo);
  std::ofstream f(work + "/bench.in", std::ios::app);
  f << "compute cn all contact/atom\ncompute ncs all reduce sum c_cn\n"
    << "variable nc equal c_ncs/2\n"
    << "thermo_style custom step c_pvir v_nc\nthermo " << steps << "\n"
    << "run 0\nprint \"GAPSTIFF_NC0 ${nc}\"\n"
    << "run " << steps << "\n"
    << "print \"GAPSTIFF_END ${p} ${nc}\"\n";
}

/// LAMMPS running bench.in on n MPI ranks (nothing when it fails; the reason is printed).
std::optional<Row> run_lammps(const std::string& work, const std::string& lmp,
                              const std::string& mpirun, std::uint64_t steps, int n) {
  Row r;
  r.code = "lammps";
  r.cores = n;
  const std::string out = "bench_" + std::to_string(n) + ".out";
  // started with an argument vector in the work folder (no shell: paths may hold anything)
  std::vector<std::string> argv;
  if (n > 1) argv = {mpirun, "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(n)};
  argv.insert(argv.end(), {lmp, "-in", "bench.in", "-log", "none", "-screen", out});
  gapstiff::io::ProgramOptions po;
  po.working_directory = work;
  const gapstiff::io::ProgramRun run = gapstiff::io::run_program(argv, po);
  const int rc = run.ok() ? 0 : (run.exit_code != 0 ? run.exit_code : -1);
  const std::string text = slurp(work + "/" + out);
  std::vector<double> p0, nc0v, end;
  const auto lt = text.rfind("Loop time of ");
  if (rc != 0 || lt == std::string::npos || !tagged(text, "GAPSTIFF_P0", p0) ||
      !tagged(text, "GAPSTIFF_NC0", nc0v) || !tagged(text, "GAPSTIFF_END", end) || end.size() < 2) {
    std::printf("LAMMPS on %d core(s) failed (rc %d); see %s/%s\n", n, rc, work.c_str(),
                out.c_str());
    return std::nullopt;
  }
  r.seconds = std::atof(text.c_str() + lt + 13);
  r.contacts = 0.5 * (nc0v[0] + end[1]);
  r.rate = r.contacts * static_cast<double>(steps) / r.seconds;
  r.p0 = p0[0];
  r.p1 = end[0];
  r.ok = true;
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapstiff-dem-lammps-bench: gapstiff and LAMMPS side by side on one packing"};
  std::string input, lmp = "lmp", mpirun = "mpirun", work = "lammps-bench";
  std::uint64_t steps = 2000;
  int tile = 1;
  std::vector<int> cores{1, 2};
  double M = 10e9, nu = 0.15, mu = 0.30;
  app.add_option("input", input,
                 "packing (LAMMPS data file, plain or gzip, or gapstiff checkpoint)")
      ->required();
  app.add_option("--steps", steps, "time steps in each run");
  app.add_option("--tile", tile,
                 "tile the periodic packing n x n x n times first (same state, n^3 bodies)")
      ->check(CLI::Range(1, 10));
  app.add_option("--cores", cores, "core counts to run (OpenMP threads / MPI ranks)");
  app.add_option("--lmp", lmp, "LAMMPS executable");
  app.add_option("--mpirun", mpirun, "MPI launcher for more than one LAMMPS rank");
  app.add_option("--workdir", work, "folder for the LAMMPS files");
  app.add_option("--shear-modulus", M, "particle shear modulus M, Pa");
  app.add_option("--poisson", nu, "Poisson ratio");
  app.add_option("--friction", mu, "contact friction");
  CLI11_PARSE(app, argc, argv);

  Simulation base;
  try {
    Material mat;
    mat.shear_modulus = M;
    mat.poisson = nu;
    mat.friction = mu;
    LoadedScene scene = load_scene(input, mat);
    base = std::move(scene.sim);
    base.material.friction = mu;
    // no tangential history in either code: start both from the positions only
    if (scene.checkpoint) base = lammps::parse_data(lammps::data_text(base), input, base.material);
    if (tile > 1) base = tile_periodically(base, tile);
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-lammps-bench: " << e.what() << "\n";
    return 2;
  }
  base.neighbors.build(base.cell, base.bodies, base.spheres);
  base.compute_forces();
  const double p_start = mean_stress(base);
  const ProtocolSettings ps = protocol_settings_for(base);
  set_stage_time_step(base, ps, std::max(p_start, 1.0));
  base.servo = Servo{};  // all axes strain rate 0: fixed cell
  std::size_t nc0 = 0;
  for (const auto& c : base.neighbors.pairs) nc0 += c.delta > 0;
  std::printf("packing %s: %zu bodies, %zu contacts, p = %.9g Pa, dt = %.3g s, %llu steps\n",
              input.c_str(), base.bodies.size(), nc0, p_start, base.dt,
              static_cast<unsigned long long>(steps));

  std::vector<Row> rows;
  for (int n : cores)
    if (auto r = run_gapstiff(base, steps, n, nc0, p_start)) rows.push_back(*r);
  write_lammps_run(base, work, steps);
  for (int n : cores)
    if (auto r = run_lammps(work, lmp, mpirun, steps, n)) rows.push_back(*r);
  std::printf("\n%-9s %5s %10s %10s %16s %16s %16s\n", "code", "cores", "loop s", "contacts",
              "contact upd/s", "p start (Pa)", "p end (Pa)");
  for (const auto& r : rows)
    std::printf("%-9s %5d %10.3f %10.0f %16.4g %16.9g %16.9g\n", r.code.c_str(), r.cores, r.seconds,
                r.contacts, r.rate, r.p0, r.p1);
  std::printf("\n");
  for (int n : cores) {
    const Row *g = nullptr, *l = nullptr;
    for (const auto& r : rows) {
      if (r.cores != n) continue;
      (r.code == "gapstiff" ? g : l) = &r;
    }
    if (g && l)
      std::printf(
          "%d core(s): gapstiff/LAMMPS speed ratio %.3f; p start differs by %.2e, p end by %.2e "
          "(relative)\n",
          n, g->rate / l->rate, (g->p0 - l->p0) / l->p0, (g->p1 - l->p1) / l->p1);
  }
  return 0;
}
