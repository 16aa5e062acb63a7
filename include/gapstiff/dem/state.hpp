/// @file
/// Step 3 of the protocol (protocol.hpp): one stress state, measured and probed, as one
/// StateResult. The specimen is servoed with its preparation friction to sigma3 and equilibrated;
/// a copy gets the probe friction, settles, is measured (measure.hpp) and probed: the static probe
/// (static_probe.hpp: the contact network's tangent stiffness) and/or the dynamic probe
/// (dynamic_probe.hpp: Eq. 7), as ProbeKind says. Both G's are kept side by side; `G()` is the one
/// a series reports (the dynamic one when it ran, the paper's measurement; else the static one).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "gapstiff/dem/dynamic_probe.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/dem/static_probe.hpp"
#include "gapstiff/dem/tensor.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// Which probes a state gets.
enum class ProbeKind { static_only, dynamic_only, both };

/// "static", "dynamic", "both".
inline const char* to_string(ProbeKind k) {
  switch (k) {
    case ProbeKind::static_only:
      return "static";
    case ProbeKind::dynamic_only:
      return "dynamic";
    case ProbeKind::both:
      return "both";
  }
  return "?";
}

/// The ProbeKind named "static", "dynamic" or "both"; input_error naming `source` otherwise.
inline ProbeKind probe_kind_from(const std::string& name, const std::string& source = "probe") {
  if (name == "static") return ProbeKind::static_only;
  if (name == "dynamic") return ProbeKind::dynamic_only;
  if (name == "both") return ProbeKind::both;
  throw input_error(source, "'" + name + "' is not a probe (allowed: static, dynamic, both)");
}

/// The probe a series takes when none is named: the static one, but with a direct solver (ldlt,
/// cholmod) only up to 5,000 fines and the dynamic one above, where the factorisation of a 3-D
/// contact network (growing about as n^2) costs more than the dynamic probe (measured at 20,000
/// bodies: 184 s against 11 s for a 1,000-step dynamic probe; the default PCG grows as n, 0.9 s).
inline ProbeKind automatic_probe_kind(StaticSolver solver, std::size_t fines) {
  const bool direct = solver == StaticSolver::ldlt || solver == StaticSolver::cholmod;
  return !direct || fines <= 5000 ? ProbeKind::static_only : ProbeKind::dynamic_only;
}

/// The probes of a state: which, and the static probe's settings (the dynamic probe's strain,
/// steps and samples are ProtocolSettings').
struct ProbeSettings {
  ProbeKind kind = ProbeKind::dynamic_only;
  StaticProbeSettings static_settings;
};

/// The time steps each stage of the protocol (protocol.hpp) took on the way to one state, from
/// the simulation's step counter before and after each stage.
struct StageSteps {
  std::uint64_t matrix = 0;           ///< the fines matrix: compaction and equilibrium (step 1)
  std::uint64_t insertion = 0;        ///< the aggregates inserted (step 2; first state only)
  std::uint64_t reequilibration = 0;  ///< at the preparation stress after the insertion (idem)
  std::uint64_t servo = 0;            ///< to this state's stress with mu_prep (step 3)
  std::uint64_t settle = 0;           ///< at this stress with the probe friction
  std::uint64_t probe = 0;            ///< the dynamic probe (0 when only the static probe ran)

  /// The steps after the matrix that lead to this state (insertion to settling).
  [[nodiscard]] std::uint64_t to_state() const {
    return insertion + reequilibration + servo + settle;
  }
};

/// Everything measured at one stress state (one row of the series CSV).
struct StateResult {
  double sigma3_target = 0;
  PhaseVolumes volumes;
  double e = 0, e_m = 0, phi_a = 0, psi_a = 0;
  double sigma3 = 0, p = 0;  ///< measured lateral and mean stress, Pa
  double sigma3_m = 0, sigma3_a = 0, mu_sigma = 0;
  double phase_identity_error = 0;  ///< max |sigma - (1-phi_a) sigma_m - phi_a sigma_a| / p
  ContactStatistics contacts;       ///< at the state (before the probes)
  double unbalanced = 0;
  ProbeKind probes = ProbeKind::dynamic_only;        ///< the probes that ran
  std::optional<StaticProbeResult> static_result;    ///< the static probe, when it ran
  std::optional<DynamicProbeResult> dynamic_result;  ///< the dynamic probe, when it ran
  StageSteps steps;                                  ///< time steps, stage by stage
  double wall_seconds = 0;

  /// The static probe's triaxial G, Pa (0 when it did not run).
  [[nodiscard]] double G_static() const { return static_result ? static_result->G_triaxial : 0.0; }
  /// The dynamic probe's G (Eq. 7), Pa (0 when it did not run).
  [[nodiscard]] double G_dynamic() const { return dynamic_result ? dynamic_result->G : 0.0; }
  /// The G a series reports: the dynamic probe's when it ran (the paper's measurement), else the
  /// static probe's, Pa.
  [[nodiscard]] double G() const { return dynamic_result ? G_dynamic() : G_static(); }
};

/// Measures the state quantities of an equilibrated specimen (no probe).
inline StateResult measure_state(const Simulation& sim, double sigma3_target) {
  StateResult s;
  s.sigma3_target = sigma3_target;
  s.volumes = phase_volumes(sim);
  s.e = s.volumes.void_ratio();
  s.e_m = s.volumes.matrix_void_ratio();
  s.phi_a = s.volumes.coarse_volume_fraction();
  s.psi_a = s.volumes.coarse_mass_fraction();
  const PhaseStress ph = phase_stress(sim);
  s.sigma3 = lateral_mean(ph.total);
  s.p = normal_mean(ph.total);
  s.sigma3_m = lateral_mean(ph.matrix);
  s.sigma3_a = lateral_mean(ph.aggregates);
  s.mu_sigma = ph.mu_sigma();
  double err = 0;
  for (std::size_t k = 0; k < 9; ++k)
    err = std::max(
        err, std::abs(ph.total[k] - (1 - ph.phi_a) * ph.matrix[k] - ph.phi_a * ph.aggregates[k]));
  s.phase_identity_error = err / std::max(1e-300, std::abs(s.p));
  s.contacts = contact_statistics(sim);
  s.unbalanced = unbalanced_force_ratio(sim);
  return s;
}

/// One stress state: servo the specimen (friction mu_prep) to sigma3 and equilibrate; then, on a
/// copy with the probe friction, settle, measure and probe (the static probe first: it leaves the
/// copy as it is). `spec` is left at sigma3, unprobed.
inline StateResult probe_state(Simulation& spec, double sigma3, double mu_prep,
                               const ProtocolSettings& ps, const ProbeSettings& probes) {
  set_stage_time_step(spec, ps, sigma3);
  const std::uint64_t start = spec.step_count;
  equilibrate_isotropic(spec, sigma3, mu_prep, ps, ps.unbalanced_tolerance,
                        ps.max_equilibration_steps);
  Simulation sim = spec;
  equilibrate_isotropic(sim, sigma3, ps.material.friction, ps, ps.unbalanced_tolerance,
                        ps.max_equilibration_steps);
  StateResult out = measure_state(sim, sigma3);
  out.steps.servo = spec.step_count - start;
  out.steps.settle = sim.step_count - spec.step_count;
  out.probes = probes.kind;
  if (probes.kind != ProbeKind::dynamic_only)
    out.static_result = static_probe(sim, probes.static_settings);
  if (probes.kind != ProbeKind::static_only) {
    const std::uint64_t before = sim.step_count;
    out.dynamic_result =
        dynamic_probe(sim, sigma3, ps.probe_strain, ps.probe_steps, ps.probe_samples, ps);
    out.steps.probe = sim.step_count - before;
  }
  return out;
}

}  // namespace gapstiff::dem
