/// @file
/// The paper's specimen protocol (§3.1-3.2) on the DEM kernel, in stages that share the settings
/// and the equilibration of this header:
///  1. specimen.hpp: fines (d = 1.5 mm) as a random gas in a periodic cube, compressed
///     isotropically with the preparation friction mu_prep to 10 kPa (or: mu_prep chosen by secant
///     search to reach a target void ratio), equilibrated;
///  2. aggregates.hpp: coarse aggregates placed by the two-step algorithm and inserted, fines whose
///     centres fall inside an aggregate deleted; then either each aggregate grown from the largest
///     radius free of overlaps under the 10 kPa servo (Insertion::grow), or all placed at full
///     size and their overlaps left to push the matrix apart (Insertion::paper, §3.1);
///  3. state.hpp: re-equilibrated at 10 kPa, then servoed in turn to each stress (50, 100,
///     200 kPa), measured and probed there with mu = 0.30: the static probe (static_probe.hpp) and
///     the dynamic probe (dynamic_probe.hpp, Eq. 7), one StateResult per stress.
/// Time steps: each stage takes dt = safety x the critical step of the stiffest contact expected
/// at its largest stress, and refuses one above the critical step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/contact_law.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// How the aggregates enter the fine matrix (aggregates.hpp).
enum class Insertion : std::uint8_t {
  grow,   ///< from the largest size free of overlaps, grown to full size under the servo
  paper,  ///< at full size; the overlaps relax under the servo at a capped speed (§3.1)
};

/// How the equilibration stages relax the fluctuating motion (the dynamic probe always uses
/// local damping).
enum class Relaxation : std::uint8_t {
  damping,  ///< Cundall's local damping (local_damping)
  fire,     ///< FIRE (fire.hpp)
};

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
  Relaxation relaxation = Relaxation::fire;  ///< of equilibrate_isotropic
  double aggregate_gap = 0.5;  ///< two-step placement: oversize = d_coarse + gap * d_fine
  Insertion insertion = Insertion::grow;
  std::uint64_t growth_steps = 4000;  ///< Insertion::grow: steps from the free radius to full size
  /// Insertion::paper: the speed cap while the overlaps relax, as a fraction of the smallest
  /// radius per time step of the stage (the energy the overlaps may inject)
  double insertion_speed = 0.01;
  std::uint64_t max_insertion_steps = 200000;   ///< Insertion::paper: the relief must end by then
  std::function<void(const std::string&)> log;  ///< optional progress sink
  Cancel cancel;  ///< polled once per step of the equilibration and the dynamic probe (cancel.hpp)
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

struct EquilibriumResult {
  std::uint64_t steps = 0;
  bool converged = false;
  double unbalanced = 1.0;
  double stress_error = 1.0;  ///< max relative axis error
};

/// Servo all axes to p (friction mu) until every axis is within stress_tolerance and the
/// unbalanced force ratio below tol (checked every 100 steps) or max_steps; ps.cancel is polled
/// after every step. Relaxes by ps.relaxation; with FIRE the stage's step is restored at the end.
inline EquilibriumResult equilibrate_isotropic(Simulation& sim, double p, double mu,
                                               const ProtocolSettings& ps, double tol,
                                               std::uint64_t max_steps) {
  struct FireStage {
    Simulation& sim;
    FireStage(Simulation& s, bool on) : sim(s) {
      if (on) sim.begin_fire();
    }
    ~FireStage() { sim.end_fire(); }
    FireStage(const FireStage&) = delete;
    FireStage& operator=(const FireStage&) = delete;
  } fire_stage(sim, ps.relaxation == Relaxation::fire);
  sim.material.friction = mu;
  sim.servo.isotropic(p);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = ps.compaction_strain_per_step;
  EquilibriumResult r;
  const std::uint64_t chunk = 100;
  int good = 0;
  while (r.steps < max_steps) {
    for (std::uint64_t k = 0; k < chunk; ++k) {
      sim.step();
      poll_cancel(ps.cancel, "dem::equilibrate_isotropic");
    }
    r.steps += chunk;
    double err = 0.0;
    for (std::size_t k = 0; k < 3; ++k) err = std::max(err, std::abs(sim.stress[4 * k] - p) / p);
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

/// Refuses settings whose time step would be unstable at `max_stress` on a fine of the settings'
/// size and density, before any work: throws gapstiff::input_error naming time_step_safety.
inline void check_protocol_time_step(const ProtocolSettings& ps, double max_stress) {
  Simulation one;
  add_sphere(one.bodies, one.spheres, Phase::fine, 0, 0, 0, 0.5 * ps.d_fine,
             ps.material.density * ps.density_scale);
  one.material = ps.material;
  try {
    set_stage_time_step(one, ps, max_stress);
  } catch (const run_error& e) {
    throw input_error(
        "dem::ProtocolSettings",
        "time_step_safety = " + std::to_string(ps.time_step_safety) + ": " + e.what());
  }
}

/// The protocol's settings for a scene made elsewhere (a LAMMPS data file, a checkpoint): the
/// kernel's defaults with the scene's material and its smallest diameter as d_fine.
inline ProtocolSettings protocol_settings_for(const Simulation& sim) {
  ProtocolSettings ps;
  ps.material = sim.material;
  ps.d_fine = 2.0 * sim.min_radius();
  return ps;
}

}  // namespace gapstiff::dem
