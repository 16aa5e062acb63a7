// gapstiff-dem-probe: probe a packing (a LAMMPS atom_style sphere data file, plain or gzip, or a
// gapstiff checkpoint): the state (N, e, p, Z, rattlers) and the small-strain triaxial G, in a
// table or as JSON: with --probe static (default) also K and the 6x6 tensor of the contact
// network (gapstiff/dem/static_probe.hpp), with --probe dynamic G of a strain-driven run;
// optionally export the scene for LAMMPS (data file + input script with the stiffness probe).
// Exit codes (common/cli_options.hpp): 0 done, 1 the run failed, 2 bad input (a malformed data
// file or checkpoint, a bad option, a scene without fines or without a load-bearing network, an
// --export that would replace the input), 4 an output could not be written.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
<<<<<<< HEAD
#include <nlohmann/json.hpp>
#include <optional>
=======
>>>>>>> python

#include "../common/cli_options.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/packing_probe.hpp"
#include "gapstiff/dem/probe_report.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/same_file.hpp"

using namespace gapstiff::dem;
namespace cli = gapstiff::cli;
using gapstiff::io::CountRange;
using gapstiff::io::RealRange;

namespace {
<<<<<<< HEAD
const char* const program = "gapstiff-dem-probe";

/// What the report prints: the packing and its probe.
struct Outcome {
  std::size_t n = 0;
  PackingProbe probe;
  double seconds = 0;
  std::vector<std::string> notes;
};

void print_table(const Outcome& o, const std::string& input, const std::string& probe) {
  const StateResult& st = o.probe.state;
  std::printf("gapstiff-dem-probe: %s\n", input.c_str());
  std::printf("  %-28s %zu (%zu fines, %zu coarse)\n", "N bodies", o.n, st.volumes.n_fines,
              st.volumes.n_coarse);
  std::printf("  %-28s %.6f\n", "void ratio e", st.e);
  std::printf("  %-28s %.6f\n", "coarse volume fraction", st.phi_a);
  std::printf("  %-28s %.6g Pa\n", "mean stress p", st.p);
  std::printf("  %-28s %.6g Pa\n", "lateral stress sigma3", st.sigma3);
  std::printf("  %-28s %zu\n", "contacts", st.contacts.n_contacts);
  std::printf("  %-28s %.4f\n", "Z (all bodies)", st.contacts.cn_total);
  std::printf("  %-28s %zu (Z without them %.4f)\n", "rattlers (<2 contacts)",
              o.probe.rattlers.removed, o.probe.rattlers.coordination_kept());
  std::printf("  %-28s %.3g\n", "unbalanced force ratio", st.unbalanced);
  if (o.probe.settle_steps)
    std::printf("  %-28s %llu steps (%s)\n", "re-equilibration",
                static_cast<unsigned long long>(o.probe.settle_steps),
                o.probe.settled ? "converged" : "NOT converged");
  if (st.dynamic_result) {
    std::printf("  %-28s %s, eps_a = %.3g\n", "probe", probe.c_str(), o.probe.probe_strain);
    std::printf("  %-28s %.6g Pa\n", "G (triaxial)", st.G_dynamic());
    std::printf("  %-28s %s\n", "K, 6x6 tensor", "from --probe static only");
  }
  if (st.static_result) {
    const StaticProbeResult& s = *st.static_result;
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

nlohmann::json report_json(const Outcome& o, const std::string& input, const std::string& probe) {
  const StateResult& st = o.probe.state;
  nlohmann::json j;
  j["input"] = input;
  j["N"] = o.n;
  j["n_fines"] = st.volumes.n_fines;
  j["n_coarse"] = st.volumes.n_coarse;
  j["e"] = st.e;
  j["phi_a"] = st.phi_a;
  j["p_Pa"] = st.p;
  j["sigma3_Pa"] = st.sigma3;
  j["contacts"] = st.contacts.n_contacts;
  j["Z"] = st.contacts.cn_total;
  j["rattlers"] = o.probe.rattlers.removed;
  j["Z_without_rattlers"] = o.probe.rattlers.coordination_kept();
  j["unbalanced"] = st.unbalanced;
  j["settle_steps"] = o.probe.settle_steps;
  j["settled"] = o.probe.settled;
  if (st.static_result) {
    const StaticProbeResult& s = *st.static_result;
    j["probe"] = probe;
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
  } else if (st.dynamic_result) {
    j["probe"] = probe;
    j["G_triaxial_Pa"] = st.G_dynamic();
    j["probe_strain"] = o.probe.probe_strain;
    j["K_Pa"] = nullptr;  // static probe only
    j["C_6x6_Pa"] = nullptr;
  }
  j["notes"] = o.notes;
  j["seconds"] = o.seconds;
  return j;
}
=======
constexpr int exit_bad_input = 2;
>>>>>>> python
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
  app.add_option("--shear-modulus", M, "particle shear modulus M, Pa (data files)")
      ->check(cli::real(RealRange::positive()));
  app.add_option("--poisson", nu, "particle Poisson ratio (data files)")
      ->check(cli::real(RealRange{-1.0, 0.5, true, true}));
  app.add_option("--friction", mu, "contact friction of the probe")
      ->check(cli::real(RealRange::closed(0.0, 10.0)));
  app.add_option("--density-scale", density_scale,
                 "multiply every mass by this (quasi-static scaling)")
      ->check(cli::real(RealRange::closed(1e-6, 1e12)));
  app.add_option("--type-map", type_map,
                 "LAMMPS types to phases, e.g. 1:fine,2:coarse (default: by size)");
  app.add_option("--units", units, "units of the data file: si | cgs")
      ->check(CLI::IsMember({"si", "cgs"}));
  app.add_option("--boundary-from", boundary_script,
                 "LAMMPS input script whose boundary command is checked (p p p)");
  app.add_option("--sigma3", sigma3,
                 "stress of the re-equilibration and lateral stress of the dynamic probe, Pa "
                 "(default: the measured mean stress)")
      ->check(cli::real(RealRange::above_up_to(0.0, 1e10)));
  app.add_option("--probe-strain", strain,
                 "axial strain of the dynamic probe and of the exported LAMMPS probe")
      ->check(cli::real(RealRange::above_up_to(0.0, 1e-2)));
  app.add_option("--probe-steps", probe_steps,
                 "steps of the dynamic probe and of each exported LAMMPS strain ramp")
      ->check(cli::count({1, 100000000}));
  app.add_option("--settle-max", settle_max, "max steps of the re-equilibration before the probe")
      ->check(cli::count({0, 1000000000}));
  app.add_flag("--no-settle", no_settle, "probe as loaded (no re-equilibration)");
  app.add_flag("--no-probe", no_probe, "state only");
  app.add_option("--export", export_stem,
                 "write <stem>.data and <stem>.in for LAMMPS (the loaded scene)");
  app.add_flag("--json", json, "print JSON instead of the table");
  if (const int rc = cli::parse(app, argc, argv, program); rc >= 0) return rc;
  const auto t0 = std::chrono::steady_clock::now();
  ProbeReport o;
  o.input = input;
  Simulation sim;
  PackingProbeSettings settings;
  settings.friction = mu;
  settings.density_scale = density_scale;
  settings.sigma3 = sigma3;
  settings.settle = !no_settle;
  settings.settle_max = settle_max;
  settings.probe_strain = strain;
  settings.probe_steps = probe_steps;
  settings.source = input;
  if (no_probe)
    settings.probe.reset();
  else
    settings.probe = probe_kind_from(probe, "--probe");
  try {
    Material mat;
    mat.shear_modulus = M;
    mat.poisson = nu;
    mat.friction = mu;
    mat.validate();
    if (!export_stem.empty()) {
      gapstiff::io::check_output_paths({{"the input", input}, {"--boundary-from", boundary_script}},
                                       {{"--export (its data file)", export_stem + ".data"},
                                        {"--export (its input script)", export_stem + ".in"}});
    }
    if (!boundary_script.empty()) lammps::check_input_script_boundary(boundary_script);
    lammps::ImportOptions io;
    io.units = units;
    if (!type_map.empty()) io.type_map = lammps::parse_type_map(type_map, "--type-map");
    LoadedScene scene = load_scene(input, mat, io);
    sim = std::move(scene.sim);
    o.notes = std::move(scene.notes);
    if (sim.bodies.clumps && !export_stem.empty())
      throw gapstiff::input_error(
          input,
          "clump scenes are refused by --export: the LAMMPS export writes atom_style "
          "sphere scenes only (no fix rigid/small molecules)");
  } catch (const std::exception& e) {
    std::cerr << program << ": " << gapstiff::one_line(e.what()) << "\n";
    return cli::exit_bad_input;
  }
  try {
    const double p_loaded = prepare_packing(sim, settings);
    // The export is the scene as loaded (before any re-equilibration), written once the probe
    // has succeeded: a run that fails writes nothing.
    std::optional<Simulation> to_export;
    if (!export_stem.empty()) {
      ensure_time_step(sim, p_loaded);
      to_export = sim;
    }
    o.n = sim.bodies.size();
    o.probe = probe_packing(sim, p_loaded, settings);
    if (to_export) {
      lammps::ExportOptions eo;
      eo.probe_strain = strain;
      eo.probe_steps = probe_steps;
      lammps::export_scene(*to_export, export_stem, eo);
      o.notes.push_back("exported " + export_stem + ".data and " + export_stem +
                        ".in (run: lmp -in " + export_stem + ".in)");
    }
  } catch (const gapstiff::input_error& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return cli::exit_bad_input;
  } catch (const std::exception& e) {
    const int rc = cli::exit_code_of(e);
    std::cerr << program << ": " << (rc == cli::exit_write_failed ? "" : "run failed: ")
              << gapstiff::one_line(e.what()) << "\n";
    return rc;
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << (json ? probe_json(o).dump(2) + "\n" : probe_table(o));
  return 0;
}
