/// @file
/// The stiffness of a packing made elsewhere (scene.hpp: a LAMMPS data file or a checkpoint), as
/// gapstiff-dem-probe measures it: the packing prepared (masses scaled, the probe friction, the
/// contacts and forces of the state as loaded), optionally re-equilibrated isotropically, measured
/// (state.hpp's measure_state and the rattlers), and probed: the static probe (static_probe.hpp)
/// or the dynamic one (dynamic_probe.hpp) on a copy. The protocol's settings are its defaults with
/// the packing's smallest diameter (protocol_settings_for).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/dynamic_probe.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/dem/static_probe.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::dem {

struct PackingProbeSettings {
  double friction = 0.30;      ///< contact friction of the settling and the probe
  double density_scale = 1.0;  ///< every mass multiplied by this (quasi-static scaling)
  /// the probe: static_only, dynamic_only; none: the state only
  std::optional<ProbeKind> probe = ProbeKind::static_only;
  double sigma3 = -1.0;  ///< stress of the settling and lateral stress of the dynamic probe, Pa;
                         ///< <= 0: the packing's mean stress as loaded
  bool settle = true;    ///< re-equilibrate isotropically before the probe
  std::uint64_t settle_max = 200000;   ///< at most this many settling steps
  double probe_strain = 1e-5;          ///< axial strain of the dynamic probe
  std::uint64_t probe_steps = 4000;    ///< steps of the dynamic probe
  std::string source = "the packing";  ///< the packing's file, named in refusals
  /// polled once per step of the settling and the dynamic probe and once per PCG iteration of
  /// the static probe (cancel.hpp)
  Cancel cancel;
};

/// What the probe of a packing found.
struct PackingProbe {
  double p_loaded = 0.0;  ///< mean stress of the packing as loaded, Pa
  double sigma3_target = 0.0;
  std::uint64_t settle_steps = 0;  ///< 0: not settled
  bool settled = true;             ///< the settling converged (or did not run)
  StateResult state;               ///< the state after the settling, with its probe's result
  Rattlers rattlers;               ///< of that state
  double probe_strain = 0.0;       ///< of the dynamic probe, when it ran
};

/// Prepares a loaded packing: masses scaled by settings.density_scale, the probe friction set,
/// the contact list built and the forces and net body forces of the positions as loaded (no
/// step). Returns its mean stress; a packing without compressive stress is refused
/// (gapstiff::input_error naming settings.source) when a probe is asked for.
inline double prepare_packing(Simulation& sim, const PackingProbeSettings& settings) {
  if (settings.density_scale != 1.0) scale_density(sim, settings.density_scale);
  sim.material.friction = settings.friction;
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  sim.compute_forces();
  sim.gather();  // net body forces: the unbalanced force ratio of the state as loaded
  const double p = mean_stress(sim);
  if (!(p > 0) && settings.probe)
    throw input_error(settings.source, "the packing carries no compressive stress (p = " +
                                           io::format_significant(p) + " Pa): nothing to probe");
  return p;
}

/// Gives a packing without a time step the stage rule's at its stress (at least 1 Pa), e.g. for
/// an export.
inline void ensure_time_step(Simulation& sim, double stress) {
  if (!(sim.dt > 0)) set_stage_time_step(sim, protocol_settings_for(sim), std::max(stress, 1.0));
}

/// Refuses a packing in which no body has the contacts to carry load (every body a rattler):
/// input_error naming `source`, rather than a stiffness of 0.
inline void refuse_without_network(const Rattlers& r, const std::string& source) {
  if (r.removed < r.kept.size()) return;
  throw input_error(source, "no load-bearing contact network: all " + std::to_string(r.removed) +
                                " bodies are rattlers (fewer than 2 contacts); a stiffness needs "
                                "a connected network, not G = 0");
}

/// Settles (unless told not to), measures and probes a packing prepared by prepare_packing
/// (its mean stress as loaded: p_loaded). The static probe leaves the packing as it is; the
/// dynamic one runs on a copy. settings.cancel stops it (gapstiff::cancelled) between two steps
/// or PCG iterations.
inline PackingProbe probe_packing(Simulation& sim, double p_loaded,
                                  const PackingProbeSettings& settings) {
  ProtocolSettings ps = protocol_settings_for(sim);
  ps.cancel = settings.cancel;
  PackingProbe out;
  out.p_loaded = p_loaded;
  out.sigma3_target = settings.sigma3 > 0 ? settings.sigma3 : p_loaded;
  set_stage_time_step(sim, ps, std::max({out.sigma3_target, p_loaded, 1.0}));
  // before any work: settling a scene without a network would compress a gas, not probe a packing
  if (settings.probe) refuse_without_network(find_rattlers(sim), settings.source);
  if (settings.settle && settings.probe) {
    const auto eq = equilibrate_isotropic(sim, out.sigma3_target, settings.friction, ps,
                                          ps.unbalanced_tolerance, settings.settle_max);
    out.settle_steps = eq.steps;
    out.settled = eq.converged;
  }
  out.state = measure_state(sim, out.sigma3_target);
  out.rattlers = find_rattlers(sim);
  if (settings.probe) refuse_without_network(out.rattlers, settings.source);
  if (settings.probe == ProbeKind::static_only) {
    out.state.probes = ProbeKind::static_only;
    StaticProbeSettings st;
    st.cancel = settings.cancel;
    out.state.static_result = static_probe(sim, st);
    if (out.state.static_result->bodies_active == 0) {
      throw input_error(settings.source,
                        "no load-bearing contact network: 0 of " +
                            std::to_string(out.state.static_result->bodies) +
                            " bodies remain once rattlers and floating clusters are removed "
                            "(a stiffness needs a connected network, not G = 0)");
    }
  } else if (settings.probe) {
    out.state.probes = ProbeKind::dynamic_only;
    out.probe_strain = settings.probe_strain;
    Simulation copy = sim;
    out.state.dynamic_result = dynamic_probe(copy, out.sigma3_target, settings.probe_strain,
                                             settings.probe_steps, ps.probe_samples, ps);
  }
  return out;
}

}  // namespace gapstiff::dem
