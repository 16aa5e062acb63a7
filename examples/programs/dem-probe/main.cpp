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
#include <optional>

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
const char* const program = "gapstiff-dem-probe";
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
  return cli::exit_done;
}
