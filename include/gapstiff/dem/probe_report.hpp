/// @file
/// What gapstiff-dem-probe reports of a probed packing (packing_probe.hpp): the state (N, e,
/// phi_a, p, sigma3, contacts, Z, rattlers, the unbalanced force ratio, the settling) and the
/// probe's result (the static probe's G, K, isotropic projection and 6x6 tensor; the dynamic
/// probe's G), as the program's table and as its JSON document.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gapstiff/dem/packing_probe.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/dem/static_probe.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::dem {

/// A probed packing and what to say about it.
struct ProbeReport {
  std::string input;               ///< the packing's file, as given
  std::size_t n = 0;               ///< bodies
  PackingProbe probe;              ///< the state and the probe's result
  double seconds = 0;              ///< wall time of the whole run (load, probe)
  std::vector<std::string> notes;  ///< what the reader and the run noted
};

namespace detail {
/// "  <label, 28 wide> <text>\n", a line of the table.
inline std::string probe_line(const std::string& label, const std::string& text) {
  return "  " + io::pad_right(label, 28) + " " + text + "\n";
}
}  // namespace detail

/// The table gapstiff-dem-probe prints.
inline std::string probe_table(const ProbeReport& r) {
  using detail::probe_line;
  using io::format_fixed;
  using io::format_significant;
  const StateResult& st = r.probe.state;
  std::string out = "gapstiff-dem-probe: " + r.input + "\n";
  out += probe_line("N bodies", std::to_string(r.n) + " (" + std::to_string(st.volumes.n_fines) +
                                    " fines, " + std::to_string(st.volumes.n_coarse) + " coarse)");
  out += probe_line("void ratio e", format_fixed(st.e, 6));
  out += probe_line("coarse volume fraction", format_fixed(st.phi_a, 6));
  out += probe_line("mean stress p", format_significant(st.p, 6) + " Pa");
  out += probe_line("lateral stress sigma3", format_significant(st.sigma3, 6) + " Pa");
  out += probe_line("contacts", std::to_string(st.contacts.n_contacts));
  out += probe_line("Z (all bodies)", format_fixed(st.contacts.cn_total, 4));
  out += probe_line("rattlers (<2 contacts)",
                    std::to_string(r.probe.rattlers.removed) + " (Z without them " +
                        format_fixed(r.probe.rattlers.coordination_kept(), 4) + ")");
  out += probe_line("unbalanced force ratio", format_significant(st.unbalanced, 3));
  if (r.probe.settle_steps) {
    out +=
        probe_line("re-equilibration", std::to_string(r.probe.settle_steps) + " steps (" +
                                           (r.probe.settled ? "converged" : "NOT converged") + ")");
  }
  if (st.dynamic_result) {
    out += probe_line("probe", std::string(to_string(st.probes)) +
                                   ", eps_a = " + format_significant(r.probe.probe_strain, 3));
    out += probe_line("G (triaxial)", format_significant(st.G_dynamic(), 6) + " Pa");
    out += probe_line("K, 6x6 tensor", "from --probe static only");
  }
  if (st.static_result) {
    const StaticProbeResult& s = *st.static_result;
    out += probe_line("probe", "static (contact network, " + s.solver + "), " +
                                   std::to_string(s.bodies_active) + " of " +
                                   std::to_string(s.bodies) + " bodies active");
    if (s.solver_iterations > 0) {
      out += probe_line("solver", std::to_string(s.solver_iterations) +
                                      " iterations, estimated energy-norm error " +
                                      format_significant(s.solver_error_estimate, 2));
    }
    out += probe_line("removed", std::to_string(s.rattlers_removed) + " rattlers, " +
                                     std::to_string(s.clusters_removed) + " floating clusters (" +
                                     std::to_string(s.cluster_bodies_removed) + " bodies)");
    out += probe_line("G (triaxial)", format_significant(s.G_triaxial, 6) + " Pa (z axial; x " +
                                          format_significant(s.G_triaxial_axis[0], 6) + ", y " +
                                          format_significant(s.G_triaxial_axis[1], 6) + ")");
    out += probe_line("isotropic projection", "G " + format_significant(s.G_iso, 6) + " Pa, K " +
                                                  format_significant(s.K_iso, 6) + " Pa");
    out += probe_line("anisotropy", format_fixed(s.anisotropy, 4) + " (|C - C_iso| / |C|)");
    out += probe_line("symmetry error", io::format_exponent(s.symmetry_error, 2) +
                                            " (regularisation effect " +
                                            io::format_exponent(s.regularisation_effect, 1) + ")");
    out += "  6x6 tensor C, Pa (Voigt 11 22 33 23 13 12, engineering shear strains):\n";
    for (int i = 0; i < 6; ++i) {
      out += "   ";
      for (int j = 0; j < 6; ++j) out += " " + format_significant(s.C(i, j), 5, 12);
      out += "\n";
    }
    out += probe_line("probe time", format_significant(s.seconds_total, 3) + " s (assemble " +
                                        format_significant(s.seconds_assemble, 3) + " s, solve " +
                                        format_significant(s.seconds_solve, 3) + " s)");
  }
  for (const auto& note : r.notes) out += "  note: " + note + "\n";
  return out;
}

/// The JSON document of gapstiff-dem-probe --json. K_Pa and C_6x6_Pa are null after the dynamic
/// probe (the static probe's only); the tensor is in the probe's Voigt order 11 22 33 23 13 12
/// with engineering shear strains; solver_iterations and solver_error_estimate are 0 for a
/// direct solve.
inline nlohmann::json probe_json(const ProbeReport& r) {
  const StateResult& st = r.probe.state;
  nlohmann::json j;
  j["input"] = r.input;
  j["N"] = r.n;
  j["n_fines"] = st.volumes.n_fines;
  j["n_coarse"] = st.volumes.n_coarse;
  j["e"] = st.e;
  j["phi_a"] = st.phi_a;
  j["p_Pa"] = st.p;
  j["sigma3_Pa"] = st.sigma3;
  j["contacts"] = st.contacts.n_contacts;
  j["Z"] = st.contacts.cn_total;
  j["rattlers"] = r.probe.rattlers.removed;
  j["Z_without_rattlers"] = r.probe.rattlers.coordination_kept();
  j["unbalanced"] = st.unbalanced;
  j["settle_steps"] = r.probe.settle_steps;
  j["settled"] = r.probe.settled;
  if (st.static_result) {
    const StaticProbeResult& s = *st.static_result;
    j["probe"] = to_string(st.probes);
    j["G_triaxial_Pa"] = s.G_triaxial;
    j["G_triaxial_axes_Pa"] = {s.G_triaxial_axis[0], s.G_triaxial_axis[1], s.G_triaxial_axis[2]};
    j["G_iso_Pa"] = s.G_iso;
    j["K_Pa"] = s.K_iso;
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int k = 0; k < 6; ++k) row.push_back(s.C(i, k));
      rows.push_back(row);
    }
    j["C_6x6_Pa"] = rows;
    j["anisotropy"] = s.anisotropy;
    j["symmetry_error"] = s.symmetry_error;
    j["regularisation_effect"] = s.regularisation_effect;
    j["bodies_active"] = s.bodies_active;
    j["rattlers_removed"] = s.rattlers_removed;
    j["clusters_removed"] = s.clusters_removed;
    j["solver"] = s.solver;
    j["solver_iterations"] = s.solver_iterations;
    j["solver_error_estimate"] = s.solver_error_estimate;
    j["probe_seconds"] = s.seconds_total;
  } else if (st.dynamic_result) {
    j["probe"] = to_string(st.probes);
    j["G_triaxial_Pa"] = st.G_dynamic();
    j["probe_strain"] = r.probe.probe_strain;
    j["K_Pa"] = nullptr;
    j["C_6x6_Pa"] = nullptr;
  }
  j["notes"] = r.notes;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace gapstiff::dem
