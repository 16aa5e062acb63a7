// One translation unit that includes every header of the DEM kernel (include/gapstiff/dem/ and its
// linalg/), so that clang-tidy (see .clang-tidy) and the strict warnings (-Wconversion
// -Wsign-conversion -Wshadow -Werror) see all of its code, templates instantiated. Built and run
// as part of the test suite: a small packing measured, probed both ways, written as a series row
// and read back.
#include <cmath>
#include <gapstiff/dem/aggregates.hpp>
#include <gapstiff/dem/cell.hpp>
#include <gapstiff/dem/checkpoint.hpp>
#include <gapstiff/dem/clump.hpp>
#include <gapstiff/dem/constants.hpp>
#include <gapstiff/dem/contact_law.hpp>
#include <gapstiff/dem/dynamic_probe.hpp>
#include <gapstiff/dem/fire.hpp>
#include <gapstiff/dem/lammps_io.hpp>
#include <gapstiff/dem/large_pages.hpp>
#include <gapstiff/dem/linalg/block_sparse.hpp>
#include <gapstiff/dem/linalg/reverse_cuthill_mckee.hpp>
#include <gapstiff/dem/linalg/schur_pcg.hpp>
#include <gapstiff/dem/measure.hpp>
#include <gapstiff/dem/neighbors.hpp>
#include <gapstiff/dem/packing_probe.hpp>
#include <gapstiff/dem/particles.hpp>
#include <gapstiff/dem/probe_report.hpp>
#include <gapstiff/dem/protocol.hpp>
#include <gapstiff/dem/rotation.hpp>
#include <gapstiff/dem/scene.hpp>
#include <gapstiff/dem/scene_bounds.hpp>
#include <gapstiff/dem/series.hpp>
#include <gapstiff/dem/series_files.hpp>
#include <gapstiff/dem/series_table.hpp>
#include <gapstiff/dem/servo.hpp>
#include <gapstiff/dem/simulation.hpp>
#include <gapstiff/dem/specimen.hpp>
#include <gapstiff/dem/state.hpp>
#include <gapstiff/dem/static_network.hpp>
#include <gapstiff/dem/static_probe.hpp>
#include <gapstiff/dem/tensor.hpp>
#include <gapstiff/dem/threads.hpp>
#include <string>

int main(int argc, char** argv) try {
  using namespace gapstiff::dem;
  // run: a small packing measured and probed both ways, written as a series row and read back
  ProtocolSettings ps;
  ps.max_equilibration_steps = 2000;
  ps.probe_steps = 200;
  FinesSpecimen f = prepare_fines(150, 0.05, ps, 3);
  ProbeSettings probes;
  probes.kind = ProbeKind::both;
  const StateResult s = probe_state(f.sim, 20e3, 0.05, ps, probes);
  const auto cases = table1_cases();
  const std::string row = series_row({cases[0], 150, 3, 0.05, 1.0, ps.probe_strain, s, 0});
  const SeriesTable back = read_series_csv(series_header() + "\n" + row + "\n", "row");
  const Simulation tiled =
      tile_periodically(lammps::parse_data(lammps::data_text(f.sim), "scene", Material{}), 2);
  const Rattlers r = find_rattlers(tiled);
  double sum = s.G() + static_cast<double>(back.rows.size() + r.removed);
  sum += abaqus_order(s.static_result->C)(3, 3) + rotation_matrix({1, 0, 0, 0})[0];
  if (argc > 1) {  // compiled, not run: the stages and the series files
    const auto centres = place_aggregates(1, f.sim.cell, ps, 3);
    const ClumpShape shape = natural_aggregate(3, ps.d_coarse);
    insert_aggregates(f.sim, centres, 0.05, ps, &shape, 3);
    SeriesSettings settings;
    MatrixCache matrices(argv[1], settings);
    const auto todo = pending_cases(cases, argv[1], false, [](const CaseSpec&, const auto&) {});
    sum += static_cast<double>(run_series_cases(
        todo, settings, argv[1], matrices, [](std::size_t, const CaseSpec&, const StateResult&) {},
        [](const CaseSpec&, const std::string&) {}));
    sum += static_cast<double>(merge_series_parts(cases, argv[1], argv[1], settings).rows);
    const PackingProbeSettings pps;
    Simulation loaded = load_scene(argv[1], Material{}).sim;
    ProbeReport report{argv[1],
                       loaded.bodies.size(),
                       probe_packing(loaded, prepare_packing(loaded, pps), pps),
                       0.0,
                       {}};
    sum += report.probe.state.G() +
           static_cast<double>(probe_table(report).size() + probe_json(report).size());
    save_checkpoint(loaded, argv[1]);
    lammps::export_scene(loaded, argv[1]);
  }
  return std::isfinite(sum) ? 0 : 1;
} catch (const std::exception&) {
  return 2;
}
