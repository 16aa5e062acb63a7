// gapstiff-dem-probe: probe a packing (a LAMMPS atom_style sphere data file, plain or gzip, or a
// gapstiff checkpoint): the state (N, e, p, Z, rattlers) and the small-strain triaxial G, in a
// table or as JSON: with --probe static (default) also K and the 6x6 tensor of the contact
// network (gapstiff/dem/static_probe.hpp), with --probe dynamic G of a strain-driven run;
// optionally export the scene for LAMMPS (data file + input script with the stiffness probe).
// Exit codes: 0 done, 1 the run failed, 2 bad input (malformed data file, bad option).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "gapstiff/dem/static_probe.hpp"
#include "probe_common.hpp"

using namespace gapstiff::dem;
using probe_tool::count_rattlers;

namespace {
constexpr int exit_bad_input = 2;

struct Outcome {
  std::size_t n = 0, n_fines = 0, n_coarse = 0, contacts = 0, rattlers = 0;
  double e = 0, phi_a = 0, p = 0, sigma3 = 0, z = 0, z_net = 0, unbalanced = 0;
  double G = 0, probe_strain = 0;
  bool probed = false;
  bool have_tensor = false;  // the static probe
  StaticProbeResult st;
  std::uint64_t settle_steps = 0;
  bool settled = true;
  double seconds = 0;
  std::vector<std::string> notes;
};

void print_table(const Outcome& o, const std::string& input, const std::string& probe) {
  std::printf("gapstiff-dem-probe: %s\n", input.c_str());
  std::printf("  %-28s %zu (%zu fines, %zu coarse)\n", "N bodies", o.n, o.n_fines, o.n_coarse);
  std::printf("  %-28s %.6f\n", "void ratio e", o.e);
  std::printf("  %-28s %.6f\n", "coarse volume fraction", o.phi_a);
  std::printf("  %-28s %.6g Pa\n", "mean stress p", o.p);
  std::printf("  %-28s %.6g Pa\n", "lateral stress sigma3", o.sigma3);
  std::printf("  %-28s %zu\n", "contacts", o.contacts);
  std::printf("  %-28s %.4f\n", "Z (all bodies)", o.z);
  std::printf("  %-28s %zu (Z without them %.4f)\n", "rattlers (<2 contacts)", o.rattlers, o.z_net);
  std::printf("  %-28s %.3g\n", "unbalanced force ratio", o.unbalanced);
  if (o.settle_steps)
    std::printf("  %-28s %llu steps (%s)\n", "re-equilibration",
                static_cast<unsigned long long>(o.settle_steps),
                o.settled ? "converged" : "NOT converged");
  if (o.probed && !o.have_tensor) {
    std::printf("  %-28s %s, eps_a = %.3g\n", "probe", probe.c_str(), o.probe_strain);
    std::printf("  %-28s %.6g Pa\n", "G (triaxial)", o.G);
    std::printf("  %-28s %s\n", "K, 6x6 tensor", "from --probe static only");
  }
  if (o.have_tensor) {
    const StaticProbeResult& s = o.st;
    std::printf("  %-28s static (contact network, %s), %zu of %zu bodies active\n", "probe",
                s.solver.c_str(), s.bodies_active, s.bodies);
    if (s.solver_iterations > 0)
      std::printf("  %-28s %d iterations, estimated energy-norm error %.2g\n", "solver",
                  s.solver_iterations, s.solver_error_estimate);
    std::printf("  %-28s %zu rattlers, %zu floating clusters (%zu bodies)\n", "removed",
                s.rattlers_removed, s.clusters_removed, s.cluster_bodies_removed);
    std::printf("  %-28s %.6g Pa (z axial; x %.6g, y %.6g)\n", "G (triaxial)", s.G_triaxial,
                s.G_triaxial_axis[0], s.G_triaxial_axis[1]);
    std::printf("  %-28s G %.6g Pa, K %.6g Pa\n", "isotropic projection", s.G_iso, s.K_iso);
    std::printf("  %-28s %.4f (|C - C_iso| / |C|)\n", "anisotropy", s.anisotropy);
    std::printf("  %-28s %.2e (regularisation effect %.1e)\n", "symmetry error", s.symmetry_error,
                s.regularisation_effect);
    std::printf("  6x6 tensor C, Pa (Voigt 11 22 33 23 13 12, engineering shear strains):\n");
    for (int i = 0; i < 6; ++i) {
      std::printf("   ");
      for (int j = 0; j < 6; ++j) std::printf(" %12.5g", s.C(i, j));
      std::printf("\n");
    }
    std::printf("  %-28s %.3g s (assemble %.3g s, solve %.3g s)\n", "probe time", s.seconds_total,
                s.seconds_assemble, s.seconds_solve);
  }
  for (const auto& n : o.notes) std::printf("  note: %s\n", n.c_str());
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gapstiff-dem-probe: state and small-strain stiffness of a packing (LAMMPS data or "
      "checkpoint)"};
  std::string input, probe = "static", type_map, units = "si", export_stem, boundary_script;
  double M = 10e9, nu = 0.15, mu = 0.30, density_scale = 1.0, sigma3 = -1.0, strain = 1e-5;
  std::uint64_t probe_steps = 4000, settle_max = 200000;
  bool json = false, no_settle = false, no_probe = false;
  app.add_option("input", input,
                 "packing: LAMMPS data file (.data, .data.gz) or gapstiff checkpoint")
      ->required();
  app.add_option("--probe", probe,
                 "static: K, G and the 6x6 tensor of the contact network (default); dynamic: G "
                 "of a strain-driven run")
      ->check(CLI::IsMember({"dynamic", "static"}));
  app.add_option("--shear-modulus", M, "particle shear modulus M, Pa (data files)");
  app.add_option("--poisson", nu, "particle Poisson ratio (data files)");
  app.add_option("--friction", mu, "contact friction of the probe");
  app.add_option("--density-scale", density_scale,
                 "multiply every mass by this (quasi-static scaling)");
  app.add_option("--type-map", type_map,
                 "LAMMPS types to phases, e.g. 1:fine,2:coarse (default: by size)");
  app.add_option("--units", units, "units of the data file: si | cgs");
  app.add_option("--boundary-from", boundary_script,
                 "LAMMPS input script whose boundary command is checked (p p p)");
  app.add_option("--sigma3", sigma3,
                 "stress of the re-equilibration and lateral stress of the dynamic probe, Pa "
                 "(default: the measured mean stress)");
  app.add_option("--probe-strain", strain,
                 "axial strain of the dynamic probe and of the exported LAMMPS probe");
  app.add_option("--probe-steps", probe_steps,
                 "steps of the dynamic probe and of each exported LAMMPS strain ramp");
  app.add_option("--settle-max", settle_max, "max steps of the re-equilibration before the probe");
  app.add_flag("--no-settle", no_settle, "probe as loaded (no re-equilibration)");
  app.add_flag("--no-probe", no_probe, "state only");
  app.add_option("--export", export_stem,
                 "write <stem>.data and <stem>.in for LAMMPS (the loaded scene)");
  app.add_flag("--json", json, "print JSON instead of the table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : exit_bad_input;
  }
  const auto t0 = std::chrono::steady_clock::now();
  Outcome o;
  Simulation sim;
  try {
    Material mat;
    mat.shear_modulus = M;
    mat.poisson = nu;
    mat.friction = mu;
    mat.validate();
    if (!boundary_script.empty()) lammps::check_input_script_boundary(boundary_script);
    if (probe_tool::is_checkpoint(input)) {
      sim = load_checkpoint(input);
      o.notes.push_back("checkpoint: material and contact history as saved");
    } else {
      lammps::ImportOptions io;
      io.units = units;
      if (!type_map.empty()) io.type_map = probe_tool::parse_type_map(type_map);
      lammps::ImportReport rep;
      sim = lammps::read_data(input, mat, io, &rep);
      for (const auto& n : rep.notes) o.notes.push_back(n);
    }
    if (sim.bodies.clumps && !export_stem.empty())
      throw lammps::data_error(
          lammps::DataErrorKind::unsupported,
          "clump scenes are refused: the LAMMPS export writes atom_style sphere "
          "scenes only (no fix rigid/small molecules)");
  } catch (const lammps::data_error& e) {
    std::cerr << "gapstiff-dem-probe: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-probe: " << e.what() << "\n";
    return exit_bad_input;
  }
  try {
    if (density_scale != 1.0) {
      for (auto& v : sim.bodies.inv_mass) v /= density_scale;
      for (auto& v : sim.bodies.inv_inertia) v /= density_scale;
      for (auto& v : sim.bodies.inv_inertia_principal) v /= density_scale;
      sim.invalidate();
    }
    sim.material.friction = mu;
    sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
    sim.compute_forces();
    sim.gather();  // net body forces: the unbalanced force ratio of the state as loaded
    const double p_loaded = mean_stress(sim);
    if (!(p_loaded > 0) && !no_probe)
      throw run_error("the packing carries no compressive stress (p = " + std::to_string(p_loaded) +
                      " Pa): nothing to probe");
    const ProtocolSettings ps = probe_tool::settings_for(sim);
    if (!export_stem.empty()) {
      if (!(sim.dt > 0)) set_stage_time_step(sim, ps, std::max(p_loaded, 1.0));
      lammps::ExportOptions eo;
      eo.probe_strain = strain;
      eo.probe_steps = probe_steps;
      lammps::export_scene(sim, export_stem, eo);
      o.notes.push_back("exported " + export_stem + ".data and " + export_stem +
                        ".in (run: lmp -in " + export_stem + ".in)");
    }
    const double target = sigma3 > 0 ? sigma3 : p_loaded;
    set_stage_time_step(sim, ps, std::max({target, p_loaded, 1.0}));
    if (!no_settle && !no_probe) {
      const auto eq =
          equilibrate_isotropic(sim, target, mu, ps, ps.unbalanced_tolerance, settle_max);
      o.settle_steps = eq.steps;
      o.settled = eq.converged;
    }
    const auto st = measure_state(sim, target);
    o.n = sim.bodies.size();
    o.n_fines = st.volumes.n_fines;
    o.n_coarse = st.volumes.n_coarse;
    o.e = st.e;
    o.phi_a = st.phi_a;
    o.p = st.p;
    o.sigma3 = st.sigma3;
    o.contacts = st.contacts.n_contacts;
    o.z = st.contacts.cn_total;
    o.unbalanced = st.unbalanced;
    o.rattlers = count_rattlers(sim, &o.z_net);
    if (!no_probe && probe == "static") {
      o.st = static_probe(sim);
      o.G = o.st.G_triaxial;
      o.have_tensor = true;
      o.probed = true;
    } else if (!no_probe) {
      Simulation copy = sim;
      const auto pr = dynamic_probe(copy, target, strain, probe_steps, ps.probe_samples, ps);
      o.G = pr.G;
      o.probe_strain = strain;
      o.probed = true;
    }
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-probe: run failed: " << e.what() << "\n";
    return 1;
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (json) {
    nlohmann::json j;
    j["input"] = input;
    j["N"] = o.n;
    j["n_fines"] = o.n_fines;
    j["n_coarse"] = o.n_coarse;
    j["e"] = o.e;
    j["phi_a"] = o.phi_a;
    j["p_Pa"] = o.p;
    j["sigma3_Pa"] = o.sigma3;
    j["contacts"] = o.contacts;
    j["Z"] = o.z;
    j["rattlers"] = o.rattlers;
    j["Z_without_rattlers"] = o.z_net;
    j["unbalanced"] = o.unbalanced;
    j["settle_steps"] = o.settle_steps;
    j["settled"] = o.settled;
    if (o.probed) {
      j["probe"] = probe;
      j["G_triaxial_Pa"] = o.G;
      if (o.have_tensor) {
        const StaticProbeResult& s = o.st;
        j["G_triaxial_axes_Pa"] = {s.G_triaxial_axis[0], s.G_triaxial_axis[1],
                                   s.G_triaxial_axis[2]};
        j["G_iso_Pa"] = s.G_iso;
        j["K_Pa"] = s.K_iso;
        nlohmann::json rows = nlohmann::json::array();
        for (int i = 0; i < 6; ++i) {
          nlohmann::json row = nlohmann::json::array();
          for (int k = 0; k < 6; ++k) row.push_back(s.C(i, k));
          rows.push_back(row);
        }
        j["C_6x6_Pa"] = rows;  // Voigt 11 22 33 23 13 12, engineering shear strains
        j["anisotropy"] = s.anisotropy;
        j["symmetry_error"] = s.symmetry_error;
        j["regularisation_effect"] = s.regularisation_effect;
        j["bodies_active"] = s.bodies_active;
        j["rattlers_removed"] = s.rattlers_removed;
        j["clusters_removed"] = s.clusters_removed;
        j["solver"] = s.solver;
        j["solver_iterations"] = s.solver_iterations;          // 0: a direct solve
        j["solver_error_estimate"] = s.solver_error_estimate;  // pcg; 0: a direct solve
        j["probe_seconds"] = s.seconds_total;
      } else {
        j["probe_strain"] = o.probe_strain;
        j["K_Pa"] = nullptr;  // static probe only
        j["C_6x6_Pa"] = nullptr;
      }
    }
    j["notes"] = o.notes;
    j["seconds"] = o.seconds;
    std::cout << j.dump(2) << "\n";
  } else {
    print_table(o, input, probe);
  }
  return 0;
}
