/// @file
/// Step 1 of the protocol (protocol.hpp): the fine matrix. A random gas of fines (random
/// sequential addition, no overlaps) in a periodic cube at the gas solid fraction, compressed
/// isotropically with the preparation friction mu_prep to the preparation stress and
/// equilibrated; or prepared to a target void ratio by a secant search over mu_prep.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "gapstiff/dem/constants.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// A random gas of n fines (random sequential addition) in a periodic cube at the gas solid
/// fraction; no overlaps.
inline Simulation make_fines_gas(std::size_t n, const ProtocolSettings& ps, std::uint64_t seed) {
  Simulation sim;
  sim.material = ps.material;
  sim.material.validate();
  const double rho = ps.material.density * ps.density_scale;
  const double r = 0.5 * ps.d_fine;
  const double vp = sphere_volume(r);
  const double Lc = std::cbrt(static_cast<double>(n) * vp / ps.gas_solid_fraction);
  sim.cell.length = {Lc, Lc, Lc};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, Lc);
  const int ng = std::max(1, static_cast<int>(Lc / ps.d_fine));
  const double cs = Lc / ng;
  // a grid of cells of at least d_fine: a new fine can only overlap those of its 27 cells
  const auto ngu = static_cast<std::size_t>(ng);
  std::vector<std::vector<std::uint32_t>> grid(ngu * ngu * ngu);
  auto ci = [&](double p) { return std::min(ng - 1, static_cast<int>(p / cs)); };
  auto wrap = [ng](int c) { return static_cast<std::size_t>((c % ng + ng) % ng); };
  auto cell_at = [&](std::size_t cx, std::size_t cy,
                     std::size_t cz) -> std::vector<std::uint32_t>& {
    return grid[(cz * ngu + cy) * ngu + cx];
  };
  std::size_t tries = 0;
  while (sim.bodies.size() < n) {
    if (++tries > 1000 * n)
      throw run_error("dem::make_fines_gas: cannot place " + std::to_string(n) +
                      " fines in the gas");
    const double x = U(rng), y = U(rng), z = U(rng);
    const int cx = ci(x), cy = ci(y), cz = ci(z);
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const auto& cell = cell_at(wrap(cx + dx), wrap(cy + dy), wrap(cz + dz));
          for (std::uint32_t j : cell) {
            double d[3] = {sim.bodies.x[j] - x, sim.bodies.y[j] - y, sim.bodies.z[j] - z};
            double d2 = 0;
            for (double& q : d) {
              q -= std::round(q / Lc) * Lc;
              d2 += q * q;
            }
            if (d2 < ps.d_fine * ps.d_fine) {
              ok = false;
              break;
            }
          }
        }
    if (!ok) continue;
    const auto id = add_sphere(sim.bodies, sim.spheres, Phase::fine, x, y, z, r, rho);
    cell_at(wrap(cx), wrap(cy), wrap(cz)).push_back(id);
  }
  sim.neighbors.skin = ps.skin * ps.d_fine;
  sim.local_damping = ps.local_damping;
  sim.dt = protocol_time_step(ps, sim.min_mass(), ps.preparation_stress);
  return sim;
}

/// Step 1: the fines at the preparation stress with friction mu_prep.
struct FinesSpecimen {
  Simulation sim;
  double mu_prep = 0.0;
  EquilibriumResult equilibrium;
  double void_ratio = 0.0;
};

inline FinesSpecimen prepare_fines(std::size_t n, double mu_prep, const ProtocolSettings& ps,
                                   std::uint64_t seed) {
  FinesSpecimen f;
  f.sim = make_fines_gas(n, ps, seed);
  f.mu_prep = mu_prep;
  set_stage_time_step(f.sim, ps, ps.preparation_stress);
  // the fines renumbered along the curve at every list build while they compact (nothing holds
  // their numbers meanwhile); the specimen keeps the last numbering
  f.sim.neighbors.renumber_bodies = true;
  f.equilibrium = equilibrate_isotropic(f.sim, ps.preparation_stress, mu_prep, ps,
                                        ps.unbalanced_tolerance, ps.max_equilibration_steps);
  f.sim.neighbors.renumber_bodies = false;
  f.void_ratio = phase_volumes(f.sim).void_ratio();
  if (ps.log)
    ps.log("fines: mu_prep = " + std::to_string(mu_prep) + " -> e = " +
           std::to_string(f.void_ratio) + " at " + std::to_string(ps.preparation_stress) +
           " Pa after " + std::to_string(f.equilibrium.steps) + " steps" +
           (f.equilibrium.converged ? "" : " (NOT converged)"));
  return f;
}

/// Preparation to a target void ratio at the preparation stress: a secant search over mu_prep
/// (bracketed in [0, 0.6], at most `max_runs` full preparations); returns the closest specimen.
inline FinesSpecimen prepare_fines_to_void_ratio(std::size_t n, double target_e,
                                                 const ProtocolSettings& ps, std::uint64_t seed,
                                                 double mu0 = 0.02, double mu1 = 0.15,
                                                 int max_runs = 4, double tol_e = 0.004) {
  FinesSpecimen best = prepare_fines(n, mu0, ps, seed);
  if (std::abs(best.void_ratio - target_e) < tol_e || max_runs < 2) return best;
  double ma = mu0, ea = best.void_ratio;
  double mb = mu1;
  FinesSpecimen cur = prepare_fines(n, mb, ps, seed);
  double eb = cur.void_ratio;
  if (std::abs(eb - target_e) < std::abs(best.void_ratio - target_e)) best = cur;
  for (int run = 2; run < max_runs && std::abs(best.void_ratio - target_e) >= tol_e; ++run) {
    double mn = (eb != ea) ? mb + (target_e - eb) * (mb - ma) / (eb - ea) : 0.5 * (ma + mb);
    mn = std::clamp(mn, 0.0, 0.6);
    ma = mb;
    ea = eb;
    mb = mn;
    cur = prepare_fines(n, mb, ps, seed);
    eb = cur.void_ratio;
    if (std::abs(eb - target_e) < std::abs(best.void_ratio - target_e)) best = cur;
  }
  return best;
}

}  // namespace gapstiff::dem
