/// @file
/// The paper's specimen protocol (§3.1-3.2) on the DEM kernel:
///  1. fines (d = 1.5 mm) as a random gas in a periodic cube, compressed isotropically with the
///     preparation friction mu_prep to 10 kPa (or: mu_prep chosen by secant search to reach a
///     target void ratio), equilibrated;
///  2. coarse aggregates placed by the two-step algorithm (oversized random centroids, overlaps
///     allowed; DEM relaxation among the aggregates alone; shrink to size), inserted; fines whose
///     centres fall inside an aggregate deleted. Fines that overlap an aggregate without their
///     centre inside it would start with huge Hertz forces, so each aggregate is inserted at the
///     largest radius free of overlaps and grown to its size under the 10 kPa servo (our deviation:
///     the paper lets the "excessive forces" relax in one go);
///  3. re-equilibrated at 10 kPa, then servoed in turn to each stress (50, 100, 200 kPa);
///  4. at each stress the dynamic probe with mu = 0.30: axial (z) strain-controlled compression to
///     eps_a = 1e-5 at constant lateral stress, G = q / (3 eps_s) (Eq. 7), the stiffness-strain
///     curve kept (paper Fig. 2). The probe runs on a copy: the next stress starts from the
///     unprobed specimen.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/integrator.hpp"
#include "gapstiff/dem/measure.hpp"

namespace gapstiff::dem {

inline constexpr double pi = 3.14159265358979323846;

struct ProtocolSettings {
  Material material{};            ///< M, nu, rho (unscaled), probe friction
  double density_scale = 1.0;     ///< rho used = material.density * density_scale (reported)
  double d_fine = 1.5e-3;         ///< m
  double d_coarse = 6.0e-3;       ///< m (spheres; clumps have the same solid volume)
  double time_step_safety = 0.3;  ///< dt = safety * critical step at the largest stress
  double skin = 0.15;             ///< Verlet skin / d_fine
  double gas_solid_fraction = 0.30;
  double preparation_stress = 10e3;          ///< Pa
  double stress_tolerance = 2e-3;            ///< relative, per axis, for equilibrium
  double unbalanced_tolerance = 1e-3;        ///< equilibrium criterion (mean |F_net| / mean |f_c|)
  double compaction_strain_per_step = 2e-5;  ///< |d ln L| per step while the gas has no stress
  double servo_gain = 0.05;
  std::uint64_t max_equilibration_steps = 400000;
  double probe_strain = 1e-5;        ///< final axial strain eps_a of the probe
  std::uint64_t probe_steps = 4000;  ///< steps to reach it
  std::uint64_t probe_samples = 40;  ///< points on the stiffness-strain curve
  double local_damping = 0.7;
  double aggregate_gap = 0.5;         ///< two-step placement: oversize = d_coarse + gap * d_fine
  std::uint64_t growth_steps = 4000;  ///< aggregate growth from the free radius to full size
  std::function<void(const std::string&)> log;  ///< optional progress sink
  /// Optional: called with each probed state (equilibrated, before the dynamic probe), e.g. for
  /// the static probe of static_probe.hpp.
  std::function<void(const Simulation&)> on_probe_state;
  bool run_dynamic_probe = true;  ///< false: skip the dynamic probe (state measured only)
};

/// The time step from the contact stiffness at the largest expected contact force
/// (20 p_max d_f^2, several times the largest force of a packing at p_max) and the smallest mass.
inline double protocol_time_step(const ProtocolSettings& ps, double m_min, double stress,
                                 double* kn_out = nullptr) {
  const HertzMindlin hm(ps.material);
  const double r = 0.5 * ps.d_fine;
  const double Rs = 0.5 * r;
  const double F = 20.0 * stress * ps.d_fine * ps.d_fine;
  const double delta = hm.overlap_for_force(Rs, F);
  const double kn = hm.normal_stiffness(Rs, delta), kt = hm.tangential_stiffness(Rs, delta);
  if (kn_out) *kn_out = kn;
  return ps.time_step_safety * critical_time_step(m_min, kn, kt);
}

/// A random gas of n fines (random sequential addition) in a periodic cube at the gas solid
/// fraction; no overlaps.
inline Simulation make_fines_gas(std::size_t n, const ProtocolSettings& ps, std::uint64_t seed) {
  Simulation sim;
  sim.material = ps.material;
  sim.material.validate();
  const double rho = ps.material.density * ps.density_scale;
  const double r = 0.5 * ps.d_fine;
  const double vp = 4.0 / 3.0 * pi * r * r * r;
  const double Lc = std::cbrt(static_cast<double>(n) * vp / ps.gas_solid_fraction);
  sim.cell.length = {Lc, Lc, Lc};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, Lc);
  const int ng = std::max(1, static_cast<int>(Lc / ps.d_fine));
  const double cs = Lc / ng;
  std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(ng) * ng * ng);
  auto ci = [&](double p) { return std::min(ng - 1, static_cast<int>(p / cs)); };
  std::size_t tries = 0;
  while (sim.bodies.size() < n) {
    if (++tries > 1000 * n) throw std::runtime_error("dem::make_fines_gas: cannot place the gas");
    const double x = U(rng), y = U(rng), z = U(rng);
    const int cx = ci(x), cy = ci(y), cz = ci(z);
    bool ok = true;
    for (int dz = -1; dz <= 1 && ok; ++dz)
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx) {
          const auto& cell =
              grid[((((cz + dz) % ng + ng) % ng) * ng + (((cy + dy) % ng + ng) % ng)) * ng +
                   (((cx + dx) % ng + ng) % ng)];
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
    grid[(static_cast<std::size_t>(cz) * ng + cy) * ng + cx].push_back(id);
  }
  sim.neighbors.skin = ps.skin * ps.d_fine;
  sim.local_damping = ps.local_damping;
  sim.dt = protocol_time_step(ps, sim.min_mass(), ps.preparation_stress);
  return sim;
}

struct EquilibriumResult {
  std::uint64_t steps = 0;
  bool converged = false;
  double unbalanced = 1.0;
  double stress_error = 1.0;  ///< max relative axis error
};

/// Servo all axes to p (friction mu) until every axis is within stress_tolerance and the
/// unbalanced force ratio below tol (checked every 100 steps) or max_steps.
inline EquilibriumResult equilibrate_isotropic(Simulation& sim, double p, double mu,
                                               const ProtocolSettings& ps, double tol,
                                               std::uint64_t max_steps) {
  sim.material.friction = mu;
  sim.servo.isotropic(p);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = ps.compaction_strain_per_step;
  EquilibriumResult r;
  const std::uint64_t chunk = 100;
  int good = 0;
  while (r.steps < max_steps) {
    sim.run(chunk);
    r.steps += chunk;
    double err = 0.0;
    for (int k = 0; k < 3; ++k) err = std::max(err, std::abs(sim.stress[4 * k] - p) / p);
    r.stress_error = err;
    r.unbalanced = unbalanced_force_ratio(sim);
    // once stressed, slow the servo's clamp so it cannot overshoot the target by much
    if (err < 0.5)
      sim.servo.max_strain_per_step = std::max(1e-7, 0.1 * ps.compaction_strain_per_step);
    if (err < ps.stress_tolerance && r.unbalanced < tol) {
      if (++good >= 2) {
        r.converged = true;
        break;
      }
    } else {
      good = 0;
    }
  }
  return r;
}

/// Sets the time step for a stage whose largest stress is `stress`, refusing it (run_error, with
/// the numbers) if it exceeds the critical step of the stiffest contact expected at that stress.
inline void set_stage_time_step(Simulation& sim, const ProtocolSettings& ps, double stress) {
  double kn = 0.0;
  sim.dt = protocol_time_step(ps, sim.min_mass(), stress, &kn);
  const HertzMindlin hm(sim.material);
  const double kt = kn * hm.tangential_stiffness(1, 1) / hm.normal_stiffness(1, 1);
  sim.check_time_step(kn, kt, "stage at " + std::to_string(stress) + " Pa");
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
  f.equilibrium = equilibrate_isotropic(f.sim, ps.preparation_stress, mu_prep, ps,
                                        ps.unbalanced_tolerance, ps.max_equilibration_steps);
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

/// Step 2, part 1: the paper's two-step placement of n aggregate centres in the cell: random
/// centroids of oversized aggregates (diameter d_coarse + gap d_fine, overlaps allowed), then
/// overdamped contact relaxation among the aggregates alone (each overlapping pair pushed apart
/// by half its overlap per sweep) until no overlaps remain; the aggregates then shrink to size,
/// leaving gaps of at least gap * d_fine between them.
inline std::vector<std::array<double, 3>> place_aggregates(std::size_t n, const PeriodicCell& cell,
                                                           const ProtocolSettings& ps,
                                                           std::uint64_t seed) {
  // clumps are placed by their volume-equivalent sphere (d_coarse); their random orientations
  // may then touch, which the growth under the servo resolves gradually
  std::vector<std::array<double, 3>> c(n);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (auto& p : c)
    for (int k = 0; k < 3; ++k)
      p[k] = std::uniform_real_distribution<double>(0.0, cell.length[k])(rng);
  const double D = ps.d_coarse + ps.aggregate_gap * ps.d_fine;
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double worst = 0.0;
    std::vector<std::array<double, 3>> move(n, {0, 0, 0});
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        double d[3], d2 = 0;
        for (int k = 0; k < 3; ++k) {
          d[k] = c[j][k] - c[i][k];
          d[k] -= std::round(d[k] / cell.length[k]) * cell.length[k];
          d2 += d[k] * d[k];
        }
        if (d2 >= D * D) continue;
        double dist = std::sqrt(d2);
        if (dist < 1e-12 * D) {
          d[0] = 1;
          d[1] = d[2] = 0;
          dist = 1;
        }
        const double ov = D - std::sqrt(d2);
        worst = std::max(worst, ov);
        for (int k = 0; k < 3; ++k) {
          const double m = 0.5 * (1.02 * ov + 1e-6 * D) * d[k] / dist;
          move[i][k] -= m;
          move[j][k] += m;
        }
      }
    if (worst <= 1e-9 * D) return c;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        c[i][k] += move[i][k];
        c[i][k] -= std::floor(c[i][k] / cell.length[k]) * cell.length[k];
      }
  }
  throw std::runtime_error("dem::place_aggregates: cannot separate " + std::to_string(n) +
                           " aggregates of " + std::to_string(D) + " m in the cell");
}

/// Step 2, part 2: insert aggregates at the given centres: delete the fines whose centres are
/// inside (a clump: inside one of its spheres), add each aggregate scaled down to the largest size
/// free of overlaps with the remaining fines, and grow all to full size in growth_steps under the
/// isotropic servo at the preparation stress (friction mu_prep).
/// `shape` null: spheres of d_coarse; otherwise natural aggregates (clumps) in random orientations.
inline void insert_aggregates(Simulation& sim, const std::vector<std::array<double, 3>>& centres,
                              double mu_prep, const ProtocolSettings& ps,
                              const ClumpShape* shape = nullptr, std::uint64_t seed = 1) {
  const double rho = ps.material.density * ps.density_scale;
  const double Ra = 0.5 * ps.d_coarse;
  const auto& L = sim.cell.length;
  std::mt19937_64 rng(seed ^ 0x5bd1e995ULL);
  // world-frame geometry of each aggregate at full size: sphere centres (offsets) and radii
  struct Geo {
    std::vector<double> ox, oy, oz, r;
    double q[4];
  };
  std::vector<Geo> geo(centres.size());
  for (auto& g : geo) {
    if (!shape) {
      g.ox = {0};
      g.oy = {0};
      g.oz = {0};
      g.r = {Ra};
      g.q[0] = 1;
      g.q[1] = g.q[2] = g.q[3] = 0;
      continue;
    }
    std::normal_distribution<double> N(0, 1);
    double q[4] = {N(rng), N(rng), N(rng), N(rng)};
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= qn;
    for (int k = 0; k < 4; ++k) g.q[k] = q[k];
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    for (std::size_t k = 0; k < shape->r.size(); ++k) {
      g.ox.push_back(R[0] * shape->x[k] + R[1] * shape->y[k] + R[2] * shape->z[k]);
      g.oy.push_back(R[3] * shape->x[k] + R[4] * shape->y[k] + R[5] * shape->z[k]);
      g.oz.push_back(R[6] * shape->x[k] + R[7] * shape->y[k] + R[8] * shape->z[k]);
      g.r.push_back(shape->r[k]);
    }
  }
  auto mind = [&](double d, int k) { return d - std::round(d / L[k]) * L[k]; };
  // the largest scale s in [0, 1] of aggregate a free of overlaps with fine f (0 if centre inside)
  const Bodies& B0 = sim.bodies;
  const double rf = 0.5 * ps.d_fine;
  std::vector<char> keep(B0.size(), 1);
  std::vector<int> touching(B0.size(), 0);  // aggregates a kept fine overlaps at full size
  std::vector<double> scale(centres.size(), 1.0);
  for (std::size_t a = 0; a < centres.size(); ++a) {
    const Geo& g = geo[a];
    for (std::size_t i = 0; i < B0.size(); ++i) {
      if (B0.phase[i] != Phase::fine) continue;
      const double dx = mind(B0.x[i] - centres[a][0], 0), dy = mind(B0.y[i] - centres[a][1], 1),
                   dz = mind(B0.z[i] - centres[a][2], 2);
      if (dx * dx + dy * dy + dz * dz > (ps.d_coarse + ps.d_fine) * (ps.d_coarse + ps.d_fine))
        continue;
      auto overlaps = [&](double s, bool centre_only) {
        for (std::size_t k = 0; k < g.r.size(); ++k) {
          const double ex = dx - s * g.ox[k], ey = dy - s * g.oy[k], ez = dz - s * g.oz[k];
          const double lim = s * g.r[k] + (centre_only ? 0.0 : rf);
          if (ex * ex + ey * ey + ez * ez < lim * lim) return true;
        }
        return false;
      };
      if (overlaps(1.0, true)) {
        keep[i] = 0;
        continue;
      }
      if (!keep[i]) continue;
      if (overlaps(1.0, false)) ++touching[i];
    }
  }
  // a fine overlapping two aggregates at full size sits in a gap narrower than itself: it
  // cannot be pushed aside by the growth and would be crushed, so it is deleted too (our
  // deviation from the paper's centre-inside rule; it removes a few fines at high phi_a)
  for (std::size_t i = 0; i < B0.size(); ++i)
    if (touching[i] >= 2) keep[i] = 0;
  // the start scale only has to clear the fines that stay
  std::fill(scale.begin(), scale.end(), 1.0);
  for (std::size_t a = 0; a < centres.size(); ++a) {
    const Geo& g = geo[a];
    for (std::size_t i = 0; i < B0.size(); ++i) {
      if (!keep[i] || B0.phase[i] != Phase::fine) continue;
      const double dx = mind(B0.x[i] - centres[a][0], 0), dy = mind(B0.y[i] - centres[a][1], 1),
                   dz = mind(B0.z[i] - centres[a][2], 2);
      if (dx * dx + dy * dy + dz * dz > (ps.d_coarse + ps.d_fine) * (ps.d_coarse + ps.d_fine))
        continue;
      auto overlaps = [&](double s) {
        for (std::size_t k = 0; k < g.r.size(); ++k) {
          const double ex = dx - s * g.ox[k], ey = dy - s * g.oy[k], ez = dz - s * g.oz[k];
          const double lim = s * g.r[k] + rf;
          if (ex * ex + ey * ey + ez * ez < lim * lim) return true;
        }
        return false;
      };
      if (!overlaps(scale[a])) continue;
      double lo = 0.0, hi = scale[a];
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (lo + hi);
        (overlaps(m) ? hi : lo) = m;
      }
      scale[a] = lo;
    }
  }
  // rebuild the scene: kept fines (state kept) + aggregates at their start scale
  Simulation next;
  next.cell = sim.cell;
  next.material = sim.material;
  next.servo = sim.servo;
  next.dt = sim.dt;
  next.local_damping = sim.local_damping;
  next.neighbors.skin = sim.neighbors.skin;
  next.step_count = sim.step_count;
  next.time = sim.time;
  if (shape) enable_clumps(next.bodies, next.spheres);
  for (std::size_t i = 0; i < B0.size(); ++i) {
    if (!keep[i]) continue;
    const double r = sim.spheres.radius[B0.sphere_begin[i]];
    const auto id =
        add_sphere(next.bodies, next.spheres, B0.phase[i], B0.x[i], B0.y[i], B0.z[i], r, rho);
    next.bodies.vx[id] = B0.vx[i];
    next.bodies.vy[id] = B0.vy[i];
    next.bodies.vz[id] = B0.vz[i];
    next.bodies.wx[id] = B0.wx[i];
    next.bodies.wy[id] = B0.wy[i];
    next.bodies.wz[id] = B0.wz[i];
  }
  std::vector<std::uint32_t> ids;
  ClumpShape unit = shape ? *shape : ClumpShape{};
  for (std::size_t a = 0; a < centres.size(); ++a) {
    if (!shape) {
      ids.push_back(add_sphere(next.bodies, next.spheres, Phase::coarse, centres[a][0],
                               centres[a][1], centres[a][2], std::max(1e-3, scale[a]) * Ra, rho));
    } else {
      const auto id = add_clump(next.bodies, next.spheres, Phase::coarse, unit, centres[a][0],
                                centres[a][1], centres[a][2], rho);
      next.bodies.qw[id] = geo[a].q[0];
      next.bodies.qx[id] = geo[a].q[1];
      next.bodies.qy[id] = geo[a].q[2];
      next.bodies.qz[id] = geo[a].q[3];
      ids.push_back(id);
    }
  }
  sim = std::move(next);
  // apply scales (mass ~ s^3, inertia ~ s^5) and grow to 1
  auto apply = [&](std::size_t a, double s) {
    const std::uint32_t id = ids[a];
    Bodies& B = sim.bodies;
    Spheres& S = sim.spheres;
    if (!shape) {
      const double r = s * Ra, vol = 4.0 / 3.0 * pi * r * r * r, m = rho * vol;
      S.radius[B.sphere_begin[id]] = r;
      B.volume[id] = vol;
      B.inv_mass[id] = 1.0 / m;
      B.inv_inertia[id] = 1.0 / (0.4 * m * r * r);
      if (B.clumps)
        for (int k = 0; k < 3; ++k) B.inv_inertia_principal[3 * id + k] = B.inv_inertia[id];
    } else {
      for (std::uint32_t k = 0; k < B.sphere_count[id]; ++k) {
        const std::uint32_t q = B.sphere_begin[id] + k;
        S.radius[q] = s * unit.r[k];
        S.lx[q] = s * unit.x[k];
        S.ly[q] = s * unit.y[k];
        S.lz[q] = s * unit.z[k];
      }
      const double s3 = s * s * s;
      B.volume[id] = s3 * unit.volume;
      B.inv_mass[id] = 1.0 / (rho * B.volume[id]);
      for (int k = 0; k < 3; ++k)
        B.inv_inertia_principal[3 * id + k] =
            1.0 / (rho * s3 * s * s * unit.inertia_per_density[k]);
    }
  };
  for (std::size_t a = 0; a < ids.size(); ++a) {
    scale[a] = std::max(scale[a], 1e-3);
    apply(a, scale[a]);
  }
  if (shape) sim.update_offsets();
  sim.invalidate();
  sim.material.friction = mu_prep;
  sim.servo.isotropic(ps.preparation_stress);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = ps.compaction_strain_per_step;
  // grow a little every step; rebuild the list every 20 steps (growth between rebuilds is far
  // below the skin: (1 - s0) Ra / growth_steps * 20)
  const std::uint64_t n = std::max<std::uint64_t>(1, ps.growth_steps);
  for (std::uint64_t c = 1; c <= n; ++c) {
    const double t = static_cast<double>(c) / static_cast<double>(n);
    for (std::size_t a = 0; a < ids.size(); ++a) apply(a, scale[a] + (1.0 - scale[a]) * t);
    if (shape) sim.update_offsets();
    if (c % 20 == 0 || c == n) sim.geometry_changed();
    sim.step();
  }
}

/// One point of the stiffness-strain curve (paper Fig. 2).
struct ProbePoint {
  double eps_a = 0, eps_s = 0, q = 0, G = 0;  ///< strains (compression +), q and G in Pa
  double sliding_percent = 0;
};

struct ProbeResult {
  double G = 0.0;  ///< Eq. (7) at the final strain (secant from the start), Pa
  std::vector<ProbePoint> curve;
  ContactStatistics end;  ///< contacts at the end of the probe (sliding %, beta)
  std::uint64_t steps = 0;
};

/// The dynamic probe (Eq. 7): axial (z) strain-controlled compression to eps_a = strain in `steps`
/// steps, lateral stresses servoed at sigma3; G = dq / (3 deps_s) from the start of the probe,
/// principal strains logarithmic. Runs on `sim` (pass a copy to keep the specimen).
inline ProbeResult dynamic_probe(Simulation& sim, double sigma3, double strain, std::uint64_t steps,
                                 std::uint64_t samples, const ProtocolSettings& ps) {
  ProbeResult r;
  const auto s0 = sim.stress;
  const auto l0 = sim.cell.log_strain;
  const double q0 = s0[8] - 0.5 * (s0[0] + s0[4]);
  sim.servo.triaxial(2, -strain / (static_cast<double>(steps) * sim.dt), sigma3);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = 10.0 * strain / static_cast<double>(steps);
  const std::uint64_t every =
      std::max<std::uint64_t>(1, steps / std::max<std::uint64_t>(1, samples));
  for (std::uint64_t k = 1; k <= steps; ++k) {
    sim.step();
    if (k % every == 0 || k == steps) {
      ProbePoint p;
      const auto& l = sim.cell.log_strain;
      p.eps_a = -(l[2] - l0[2]);
      const double er = -0.5 * ((l[0] - l0[0]) + (l[1] - l0[1]));
      p.eps_s = 2.0 / 3.0 * (p.eps_a - er);
      const auto& sg = sim.stress;
      p.q = sg[8] - 0.5 * (sg[0] + sg[4]) - q0;
      p.G = p.eps_s != 0.0 ? p.q / (3.0 * p.eps_s) : 0.0;
      std::size_t ns = 0, nc = 0;
      for (const auto& c : sim.neighbors.pairs)
        if (c.delta > 0) {
          ++nc;
          ns += c.sliding;
        }
      p.sliding_percent = nc ? 100.0 * ns / nc : 0.0;
      r.curve.push_back(p);
    }
  }
  r.steps = steps;
  r.G = r.curve.back().G;
  r.end = contact_statistics(sim);
  return r;
}

/// Everything measured at one stress state (one CSV row).
struct StateResult {
  double sigma3_target = 0;
  PhaseVolumes volumes;
  double e = 0, e_m = 0, phi_a = 0, psi_a = 0;
  double sigma3 = 0, p = 0;  ///< measured lateral and mean stress, Pa
  double sigma3_m = 0, sigma3_a = 0, mu_sigma = 0;
  double phase_identity_error = 0;  ///< max |sigma - (1-phi_a) sigma_m - phi_a sigma_a| / p
  ContactStatistics contacts;       ///< at the state (before the probe)
  double unbalanced = 0;
  ProbeResult probe;
  std::uint64_t steps = 0;  ///< steps to reach and settle this state
  double wall_seconds = 0;
};

/// Measures the state quantities of an equilibrated specimen.
inline StateResult measure_state(const Simulation& sim, double sigma3_target) {
  StateResult s;
  s.sigma3_target = sigma3_target;
  s.volumes = phase_volumes(sim);
  s.e = s.volumes.void_ratio();
  s.e_m = s.volumes.matrix_void_ratio();
  s.phi_a = s.volumes.coarse_volume_fraction();
  s.psi_a = s.volumes.coarse_mass_fraction();
  const PhaseStress ph = phase_stress(sim);
  s.sigma3 = PhaseStress::lateral(ph.total);
  s.p = (ph.total[0] + ph.total[4] + ph.total[8]) / 3.0;
  s.sigma3_m = PhaseStress::lateral(ph.matrix);
  s.sigma3_a = PhaseStress::lateral(ph.aggregates);
  s.mu_sigma = ph.mu_sigma();
  double err = 0;
  for (int k = 0; k < 9; ++k)
    err = std::max(
        err, std::abs(ph.total[k] - (1 - ph.phi_a) * ph.matrix[k] - ph.phi_a * ph.aggregates[k]));
  s.phase_identity_error = err / std::max(1e-300, std::abs(s.p));
  s.contacts = contact_statistics(sim);
  s.unbalanced = unbalanced_force_ratio(sim);
  return s;
}

/// Steps 3-4 at one stress: servo the specimen (friction mu_prep) to sigma3 and equilibrate; then,
/// on a copy with the probe friction, settle, measure and probe. `spec` is left at sigma3,
/// unprobed.
inline StateResult consolidate_and_probe(Simulation& spec, double sigma3, double mu_prep,
                                         const ProtocolSettings& ps, double probe_strain,
                                         std::uint64_t probe_steps) {
  StateResult out;
  set_stage_time_step(spec, ps, sigma3);
  const auto eq = equilibrate_isotropic(spec, sigma3, mu_prep, ps, ps.unbalanced_tolerance,
                                        ps.max_equilibration_steps);
  Simulation sim = spec;
  const auto eq2 = equilibrate_isotropic(sim, sigma3, ps.material.friction, ps,
                                         ps.unbalanced_tolerance, ps.max_equilibration_steps);
  out = measure_state(sim, sigma3);
  out.steps = eq.steps + eq2.steps;
  if (ps.on_probe_state) ps.on_probe_state(sim);
  if (ps.run_dynamic_probe)
    out.probe = dynamic_probe(sim, sigma3, probe_strain, probe_steps, ps.probe_samples, ps);
  return out;
}

}  // namespace gapstiff::dem
