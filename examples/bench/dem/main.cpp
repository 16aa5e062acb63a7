// gapstiff-dem-benchmark: speed figures of the DEM kernel. Prints contact updates per second
// (1 thread and all threads), particle-steps per second, bytes per particle and peak memory for a
// quick packing and a paper-sized one (the quick packing tiled periodically: same state), and the
// time per stage of one Series-1 case at quick scale. The rate runs renumber the bodies along the
// neighbour list's curve at every build (--keep-numbering: as they are numbered).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/dynamic_probe.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/static_probe.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;
using clk = std::chrono::steady_clock;

namespace {
double secs(clk::time_point a) { return std::chrono::duration<double>(clk::now() - a).count(); }

template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

std::size_t memory_bytes(const Simulation& s) {
  const auto& B = s.bodies;
  std::size_t b = 0;
  for (auto* v : Bodies::double_arrays_of(B)) b += bytes(*v);
  b += bytes(B.phase) + bytes(B.sphere_begin) + bytes(B.sphere_count);
  const auto& S = s.spheres;
  b += bytes(S.radius) + bytes(S.body);
  for (auto* v : {&S.lx, &S.ly, &S.lz, &S.ox, &S.oy, &S.oz}) b += bytes(*v);
  b += s.neighbors.memory_bytes();  // the list, its CSR index, the build scratch and history
  b += s.streamed.memory_bytes();   // the force loop's records and per-thread force arrays
  return b;
}

long peak_rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string k;
  while (f >> k) {
    if (k == "VmHWM:") {
      long v;
      f >> v;
      return v;
    }
  }
  return -1;
}

void rate(const char* label, Simulation sim, std::uint64_t steps, int threads, bool renumber) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  if (threads > 1) return;
#endif
  sim.servo.isotropic(100e3);
  sim.neighbors.renumber_bodies = renumber;  // from the warm-up's first step on
  sim.neighbors.dirty = true;
  sim.run(10);
  const auto u0 = sim.contact_updates;
  const auto b0 = sim.neighbors.builds;
  const auto t = clk::now();
  sim.run(steps);
  const double s = secs(t);
  std::size_t touching = 0;
  for (const auto& c : sim.neighbors.pairs) touching += c.delta > 0;
  const std::size_t bytes_now = memory_bytes(sim) / sim.bodies.size();
  sim.neighbors.dirty = true;  // one more step with a rebuild: the memory a run settles at
  sim.step();
  std::printf("| %s | %d | %zu | %zu | %.3g | %.3g | %.3g | %llu | %zu | %zu |\n", label, threads,
              sim.bodies.size(), touching, (sim.contact_updates - u0) / s,
              static_cast<double>(sim.bodies.size()) * steps / s, s / steps * 1e3,
              static_cast<unsigned long long>(sim.neighbors.builds - b0 - 1), bytes_now,
              memory_bytes(sim) / sim.bodies.size());
}
/// Static probe (default PCG; with `direct` also CHOLMOD) against dynamic probes of 1,000
/// and 4,000 steps (eps_a = 1e-5), one thread, on each packing at 100 kPa with the probe friction:
/// time and G difference.
void probe_table(const std::vector<std::pair<const char*, const Simulation*>>& packings,
                 const ProtocolSettings& ps, bool direct) {
#ifdef _OPENMP
  omp_set_num_threads(1);
#endif
  std::printf(
      "\n| packing | bodies | static solver | iterations | static G (MPa) | "
      "static s (first call) | dynamic steps | dynamic G - static | dynamic s | "
      "dynamic / static time |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [label, base] : packings) {
    Simulation s = *base;
    equilibrate_isotropic(s, 100e3, ps.material.friction, ps, 1e-4, ps.max_equilibration_steps);
    std::vector<StaticProbeResult> st;
    std::vector<double> ts, t_first;
    std::vector<StaticSolver> solvers{StaticSolver::automatic};
    if (direct) solvers.push_back(StaticSolver::cholmod);
    for (StaticSolver sv : solvers) {
      StaticProbeSettings set;
      set.solver = sv;
      // the first call in a process pays for the first touch of its ~3 KB per body of work
      // space (on a VM that can be a quarter of the PCG time); a series probes again and again,
      // so the figure is the median of three further calls, the first shown beside it
      auto t0 = clk::now();
      st.push_back(static_probe(s, set));
      t_first.push_back(secs(t0));
      std::vector<double> again;
      for (int k = 0; k < (sv == StaticSolver::cholmod ? 0 : 3); ++k) {
        t0 = clk::now();
        static_probe(s, set);
        again.push_back(secs(t0));
      }
      std::sort(again.begin(), again.end());
      ts.push_back(again.empty() ? t_first.back() : again[again.size() / 2]);
    }
    for (std::uint64_t steps : {1000, 4000}) {
      Simulation d = s;
      const auto t1 = clk::now();
      const double G = dynamic_probe(d, 100e3, 1e-5, steps, ps.probe_samples, ps).G;
      const double td = secs(t1);
      for (std::size_t k = 0; k < st.size(); ++k)
        std::printf("| %s | %zu | %s | %d | %.4f | %.3g (%.3g) | %llu | %+.3f %% | %.3g | %.3g |\n",
                    label, s.bodies.size(), st[k].solver.c_str(), st[k].solver_iterations,
                    st[k].G_triaxial / 1e6, ts[k], t_first[k],
                    static_cast<unsigned long long>(steps), 100.0 * (G / st[k].G_triaxial - 1.0),
                    td, td / ts[k]);
      std::fflush(stdout);
    }
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Speed figures of the gapstiff DEM kernel"};
  std::size_t fines = 2000;
  int tiles = 2, max_threads = 2;
  std::uint64_t steps = 2000;
  bool no_case = false, probes = false, renumber = true;
  std::string packing;
  app.add_option("--fines", fines, "fines of the quick packing")
      ->check(CLI::Range(std::size_t{100}, std::size_t{1000000}));
  app.add_option("--tile", tiles, "paper-size packing = quick packing tiled n x n x n")
      ->check(CLI::Range(1, 8));
  app.add_option("--steps", steps, "timed steps per measurement")
      ->check(CLI::Range(std::uint64_t{10}, std::uint64_t{10000000}));
  app.add_option("--threads", max_threads, "largest thread count measured")
      ->check(CLI::Range(1, 256));
  app.add_flag("--no-case", no_case, "skip the per-stage timing of one case");
  app.add_flag("--renumber,!--keep-numbering", renumber,
               "the rate runs renumber a sphere scene's bodies along the neighbour list's Morton "
               "curve at every list build (the default; --keep-numbering: as numbered)");
  app.add_flag("--probes", probes,
               "also time the static probe against 1,000- and 4,000-step dynamic probes on both "
               "packings (re-equilibrated at 100 kPa with the probe friction)");
  bool direct = false;
  app.add_flag("--direct", direct,
               "with --probes, also time the static probe with a direct (CHOLMOD) solve");
  app.add_option("--packing", packing,
                 "start from a matrix checkpoint (e.g. from gapstiff-dem-series' parts folder) "
                 "instead of preparing one")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    ProtocolSettings ps;
    auto t = clk::now();
    FinesSpecimen f;
    if (packing.empty()) {
      f = prepare_fines(fines, 0.035, ps, 1);
    } else {
      f.sim = load_checkpoint(packing);
      f.void_ratio = phase_volumes(f.sim).void_ratio();
      fines = f.sim.bodies.size();
    }
    const double t_prep = secs(t);
    std::printf("%s %zu fines at 10 kPa: %.1f s, %llu steps, e = %.4f\n\n",
                packing.empty() ? "preparation of" : "loaded", fines, t_prep,
                static_cast<unsigned long long>(f.equilibrium.steps), f.void_ratio);
    Simulation quick = f.sim;
    set_stage_time_step(quick, ps, 100e3);
    equilibrate_isotropic(quick, 100e3, 0.035, ps, 1e-3, 100000);
    const Simulation big = tile_periodically(quick, tiles);
    std::printf(
        "| packing | threads | bodies | contacts | contact updates/s | particle-steps/s | ms/step "
        "| list builds | bytes/particle | after a rebuild |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
    for (int th = 1; th <= max_threads; th *= 2) rate("quick", quick, steps, th, renumber);
    for (int th = 1; th <= max_threads; th *= 2)
      rate("tiled", big, std::max<std::uint64_t>(10, steps / (tiles * tiles * tiles)), th,
           renumber);
    std::printf("\npeak resident memory: %.1f MiB\n", peak_rss_kib() / 1024.0);
    if (probes) {
      std::vector<std::pair<const char*, const Simulation*>> packings{
          {packing.empty() ? "quick" : "loaded", &quick}};
      if (tiles > 1) packings.emplace_back("tiled", &big);
      probe_table(packings, ps, direct);
    }
    if (!no_case) {
#ifdef _OPENMP
      omp_set_num_threads(max_threads);
#endif
      // time per stage of Series 1, psi_a = 28.9 %, quick scale
      const auto cases = table1_cases();
      const CaseSpec& c = cases[3];
      Simulation sim = f.sim;
      t = clk::now();
      const auto centres =
          place_aggregates(static_cast<std::size_t>(scaled_aggregates(c, fines)), sim.cell, ps, 1);
      set_stage_time_step(sim, ps, 5.0 * ps.preparation_stress);
      insert_aggregates(sim, centres, 0.035, ps);
      equilibrate_isotropic(sim, ps.preparation_stress, 0.035, ps, ps.unbalanced_tolerance,
                            ps.max_equilibration_steps);
      const double t_ins = secs(t);
      double t_cons = 0, t_probe = 0;
      for (double s3 : {50e3, 100e3, 200e3}) {
        t = clk::now();
        set_stage_time_step(sim, ps, s3);
        equilibrate_isotropic(sim, s3, 0.035, ps, ps.unbalanced_tolerance,
                              ps.max_equilibration_steps);
        Simulation p = sim;
        equilibrate_isotropic(p, s3, 0.3, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
        t_cons += secs(t);
        t = clk::now();
        dynamic_probe(p, s3, ps.probe_strain, ps.probe_steps, ps.probe_samples, ps);
        t_probe += secs(t);
      }
      std::printf(
          "\ntime per stage (%s, %d threads): preparation %.1f s | insertion + 10 kPa %.1f s | "
          "consolidation 50/100/200 kPa %.1f s | probes %.1f s\n",
          c.name.c_str(), max_threads, t_prep, t_ins, t_cons, t_probe);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gapstiff-dem-benchmark: error: %s\n", e.what());
    return 1;
  }
}
