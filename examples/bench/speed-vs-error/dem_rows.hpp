// DEM rows of the speed-against-error report: the dynamic probe at several step counts
// and the static (contact-network) probe with each solver, timed on one packing and compared with a
// direct static solve at a tight regularisation; and the REV size: the spread of the static G
// across seeds against the time per state.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <gapstiff/dem/dynamic_probe.hpp>
#include <gapstiff/dem/protocol.hpp>
#include <gapstiff/dem/specimen.hpp>
#include <gapstiff/dem/static_probe.hpp>
#include <string>
#include <vector>

#include "report.hpp"
#include "vectorised_rows.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace speed_vs_error {

/// A fines packing at sigma3 with the probe friction, equilibrated tightly (unbalanced < 1e-4).
inline gapstiff::dem::Simulation dem_packing(std::size_t n, std::uint64_t seed, double sigma3) {
  using namespace gapstiff::dem;
  ProtocolSettings ps;
  ps.max_equilibration_steps = 200000;
  FinesSpecimen f = prepare_fines(n, 0.05, ps, seed);
  Simulation sim = f.sim;
  set_stage_time_step(sim, ps, sigma3);
  equilibrate_isotropic(sim, sigma3, 0.05, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
  equilibrate_isotropic(sim, sigma3, ps.material.friction, ps, 1e-4, ps.max_equilibration_steps);
  return sim;
}

inline void dem_rows(std::vector<Row>& rows, const DemRowSettings& ds, int repeats) {
  using namespace gapstiff::dem;
#ifdef _OPENMP
  omp_set_num_threads(1);  // the DEM rows are one-core figures (a busy second core would stall
                           // a two-thread step loop, and the probes compare per core)
#endif
  const char* kind = "|G / G_static(reg 1e-13) - 1|";
  // probe rows on one packing
  {
    const Simulation sim = dem_packing(ds.fines, 7, ds.sigma3);
    StaticProbeSettings tight;
    tight.regularisation = 1e-13;
    tight.check_regularisation = false;
    tight.solver = StaticSolver::ldlt;  // the reference is a direct solve
    const double G_ref = static_probe(sim, tight).G_triaxial;
    const std::string n = std::to_string(sim.bodies.size()) + " bodies";
    // one row per static solver: median time, and G against the tight direct reference
    auto static_row = [&](StaticSolver solver, double tol, const char* method, std::string setting,
                          linalg::Preconditioner pc = linalg::Preconditioner::ssor) {
      StaticProbeSettings st;
      st.check_regularisation = false;
      st.solver = solver;
      st.pcg_tolerance = tol;
      st.pcg_preconditioner = pc;
      StaticProbeResult r;
      const double t = median_seconds(repeats, [&] { r = static_probe(sim, st); });
      if (r.solver_iterations > 0)
        setting += ", " + std::to_string(r.solver_iterations) + " iterations";
      rows.push_back(
          Row{"dem", method, n + setting, t, "probe", std::abs(r.G_triaxial / G_ref - 1.0), kind});
    };
    const double tol0 = StaticProbeSettings{}.pcg_tolerance;
    static_row(StaticSolver::ldlt, tol0, "static probe (SimplicialLDLT)", ", reg 1e-10");
#ifdef GAPSTIFF_STATIC_PROBE_CHOLMOD
    static_row(StaticSolver::cholmod, tol0, "static probe (CHOLMOD supernodal)", ", reg 1e-10");
#endif
    for (double tol : {1e-3, 1e-4, 1e-6}) {
      char set[64];
      std::snprintf(set, sizeof set, ", energy tol %.0e", tol);
      static_row(StaticSolver::pcg, tol,
                 tol == tol0 ? "static probe (SSOR PCG, the default)" : "static probe (SSOR PCG)",
                 set);
    }
    {
      char set[64];
      std::snprintf(set, sizeof set, ", energy tol %.0e", tol0);
      static_row(StaticSolver::pcg, tol0, "static probe (block-Jacobi PCG)", set,
                 linalg::Preconditioner::block_jacobi);
    }
    ProtocolSettings ps;
    for (std::uint64_t steps : ds.probe_steps) {
      const int rep = std::max(1, std::min(repeats, 3));
      double G = 0;
      const double t = median_seconds(rep, [&] {
        Simulation s = sim;
        G = dynamic_probe(s, ds.sigma3, 1e-5, steps, 20, ps).G;
      });
      rows.push_back(Row{"dem", "dynamic probe (Eq. 7)",
                         n + ", eps_a 1e-5 in " + std::to_string(steps) + " steps", t, "probe",
                         std::abs(G / G_ref - 1.0), kind});
    }
  }
  // REV rows: spread of the static G over seeds against the time per state
  for (std::size_t nf : ds.rev_fines) {
    std::vector<double> G, T;
    for (int k = 0; k < ds.rev_seeds; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const Simulation sim = dem_packing(nf, 101 + static_cast<std::uint64_t>(k), ds.sigma3);
      StaticProbeSettings st;
      st.check_regularisation = false;
      G.push_back(static_probe(sim, st).G_triaxial);
      T.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    double mean = 0, var = 0;
    for (double g : G) mean += g;
    mean /= static_cast<double>(G.size());
    for (double g : G) var += (g - mean) * (g - mean);
    const double cv =
        G.size() > 1 ? std::sqrt(var / static_cast<double>(G.size() - 1)) / mean : 0.0;
    std::sort(T.begin(), T.end());
    char set[128];
    std::snprintf(set, sizeof set, "%zu fines, %d seeds, mean G %.1f MPa", nf, ds.rev_seeds,
                  mean / 1e6);
    rows.push_back(Row{"dem-rev", "REV: prepare + equilibrate + static probe", set, T[T.size() / 2],
                       "state", cv, "std(G) / mean(G) across seeds"});
  }
}

}  // namespace speed_vs_error
