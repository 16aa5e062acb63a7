// gapstiff-dem-series: regenerates the paper's DEM reference data (Table 1 case list) with the
// bundled kernel: one CSV row per state (gapstiff/dem/series_table.hpp). Cases are written
// atomically one by one to <parts>/<case>.csv (a rerun skips finished cases) and merged into
// <out> at the end or by --merge (gapstiff/dem/series_files.hpp).
// Exit codes (common/cli_options.hpp): 0 done, 1 the run failed, 2 bad input (nothing done),
// 3 incomplete (a case failed, or --merge with cases missing: the rest is written), 4 an output
// could not be written.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "../common/cli_options.hpp"
#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/series_files.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/dem/static_probe.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/output_set.hpp"
#include "gapstiff/io/picture.hpp"
#include "gapstiff/io/same_file.hpp"
#include "plot.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;
namespace cli = gapstiff::cli;
using gapstiff::io::RealRange;

namespace {

std::string format_seconds(double s) {
  char b[32];
  if (s < 120)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200)
    std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

/// Writes the picture of the series CSV `csv` to `plot` (and its script to `plot`.gp); tells
/// on stderr what was written.
void draw_series(const std::string& csv, const std::string& plot) {
  const auto states = dem_series_plot::read_states(csv);
  const auto format = gapstiff::io::picture_format(plot, "--plot");
  gapstiff::io::OutputSet outputs;
  const auto outcome = gapstiff::io::stage_picture(outputs, plot, [&](const std::string& to) {
    return dem_series_plot::series_script(states, csv, format, to);
  });
  outputs.commit();
  std::cerr << outcome.message << "\n";
}

void report_merge(const MergeResult& m, const std::string& out) {
  std::cerr << "merged " << m.rows << " rows into " << out;
  if (m.missing) std::cerr << " (" << m.missing << " case(s) not finished yet)";
  std::cerr << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Regenerate the paper's DEM reference data (Table 1) with gapstiff's DEM kernel"};
  std::string scale = "quick", cases_opt, out, shard_opt, mu_opt, parts_opt;
  std::string probe = "auto", static_solver = "auto", plot, from_csv;
  std::string insertion = "grow", relaxation = "fire";
  bool merge_only = false, list = false, force = false;
  int threads = 0;
  SeriesSettings s;
  s.fines = 0;
  ProtocolSettings& ps = s.protocol;
  app.add_option("--scale", scale, "quick (2,000 fines) or paper (20,000 fines)")
      ->check(CLI::IsMember({"quick", "paper"}));
  app.add_option("--fines", s.fines, "number of initial fines (overrides --scale)")
      ->check(cli::count({50, 10000000}));
  app.add_option(
      "--cases", cases_opt,
      "comma-separated case names or prefixes (S1, S2, S3, A, S1-psi8.1, ...); default all");
  app.add_option("--seed", s.seed, "random seed (gas, aggregate placement, clump shape)")
      ->check(cli::count({}));
  app.add_option("--out", out, "output CSV (default dem-<scale>.csv)");
  app.add_option("--parts", parts_opt,
                 "folder of per-case results and matrix checkpoints (default <out>.parts)");
  app.add_option("--shard", shard_opt, "k/N: run only the cases i with i % N == k - 1");
  app.add_flag("--merge", merge_only, "merge the finished case files into --out and exit");
  app.add_flag("--list", list, "list the cases and exit");
  app.add_flag("--target-e", s.target_e,
               "prepare each matrix to the paper's void ratio (secant search over mu_prep)");
  app.add_option("--mu-prep", mu_opt,
                 "mu_prep per matrix, e.g. dense=0.035,medium=0.09,loose=0.20");
  app.add_option("--plot", plot,
                 "draw G against phi_a (the paper's Fig. 3) and e, phi_a against Table 1 into "
                 "FILE.svg or FILE.png from the merged CSV (gnuplot; data and script: FILE.gp)");
  app.add_option("--from-csv", from_csv, "draw --plot from this series CSV and exit (no run)");
  app.add_flag("--force", force, "rerun cases whose results already exist");
  app.add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
      ->check(cli::count({1, 1024}));
  app.add_option("--insertion", insertion,
                 "how the aggregates enter the matrix: grow (default: grown from the largest size "
                 "free of overlaps, which disturbs the matrix less) or paper (at full size, the "
                 "overlaps push the matrix apart at a capped speed, as in the paper's section 3.1)")
      ->check(CLI::IsMember({"grow", "paper"}));
  app.add_option("--relaxation", relaxation,
                 "how the equilibration stages relax: fire (default: FIRE, an inertial descent "
                 "whose step follows the power of the forces) or damping (local damping); the "
                 "dynamic probe always uses local damping")
      ->check(CLI::IsMember({"fire", "damping"}));
  app.add_option("--insertion-speed", ps.insertion_speed,
                 "--insertion paper: the speed cap while the overlaps relax, as a fraction of the "
                 "smallest radius per time step (the energy the insertion may inject)")
      ->check(cli::real(RealRange::above_up_to(0.0, 0.04)));
  app.add_option("--probe-steps", ps.probe_steps, "steps of the dynamic probe")
      ->check(cli::count({100, 100000000}));
  app.add_option("--probe-strain", ps.probe_strain, "final axial strain of the probe")
      ->check(cli::real(RealRange::closed(1e-8, 1e-3)));
  app.add_option("--dt-safety", ps.time_step_safety,
                 "time step as a fraction of the critical step (> 1 is refused before the run)")
      ->check(cli::real(RealRange::positive()));
  app.add_option("--density-scale", ps.density_scale, "density scaling factor (reported)")
      ->check(cli::real(RealRange::closed(1e-6, 1e12)));
  app.add_option("--probe", probe,
                 "stiffness probe: static (contact network), dynamic (Eq. 7 strain probe), both, "
                 "or auto (default: static; with --static-solver ldlt/cholmod only up to 5,000 "
                 "fines, dynamic above, where a sparse factorisation costs more than the probe "
                 "run); G_MPa is the dynamic G when the dynamic probe runs (dynamic, both), else "
                 "the static G")
      ->check(CLI::IsMember({"auto", "static", "dynamic", "both"}));
  app.add_option(
         "--static-solver", static_solver,
         "static probe solver: auto (= pcg: SSOR-preconditioned conjugate gradients stopped "
         "on the energy-norm error, a direct solve if it does not converge), pcg, ldlt, "
         "cholmod (direct), cg (incomplete-Cholesky CG, residual test)")
      ->check(CLI::IsMember({"auto", "pcg", "ldlt", "cholmod", "cg"}));
  if (const int rc = cli::parse(app, argc, argv, "gapstiff-dem-series"); rc >= 0) return rc;

  try {
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    const int nthreads = omp_get_max_threads();
#else
    const int nthreads = 1;
#endif
    if (s.fines == 0) s.fines = (scale == "paper") ? 20000 : 2000;
    ps.insertion = insertion == "paper" ? Insertion::paper : Insertion::grow;
    ps.relaxation = relaxation == "damping" ? Relaxation::damping : Relaxation::fire;
    s.probes.static_settings.check_regularisation = false;
    s.probes.static_settings.solver = static_solver_from(static_solver, "--static-solver");
    s.probes.kind = probe == "auto" ? automatic_probe_kind(s.probes.static_settings.solver, s.fines)
                                    : probe_kind_from(probe, "--probe");
    if (!plot.empty()) {
      gapstiff::io::picture_format(plot, "--plot");
      gapstiff::io::check_output_paths(
          {{"--from-csv", from_csv}, {"--out", from_csv.empty() ? out : ""}},
          {{"--plot", plot}, {"--plot (its script)", gapstiff::io::picture_script_path(plot)}});
    }
    if (!from_csv.empty()) {
      if (plot.empty()) throw gapstiff::input_error("--from-csv", "needs --plot FILE.svg");
      draw_series(from_csv, plot);
      return cli::exit_done;
    }
    if (out.empty()) out = "dem-" + scale + ".csv";
    const std::filesystem::path parts = parts_opt.empty() ? out + ".parts" : parts_opt;
    const auto all = table1_cases();
    const auto selected = select_cases(all, cases_opt, "--cases");
    if (list) {
      for (const auto& c : all)
        std::cout << c.name << "  series " << c.series << "  matrix " << c.matrix << "  aggregates "
                  << to_string(c.shape) << " x " << scaled_aggregates(c, s.fines) << " (paper "
                  << c.paper_N_a << ")\n";
      return cli::exit_done;
    }
    override_mu_prep(s.matrices, mu_opt, "--mu-prep");
    const Shard shard = shard_opt.empty() ? Shard{} : Shard::parse(shard_opt, "--shard");
    check_protocol_time_step(ps, 200e3);  // an unstable time step is refused before any work
    gapstiff::io::check_output_paths({}, {{"--out", out}});
    for (int i = 0; i < argc; ++i) s.command += (i ? " " : "") + std::string(argv[i]);
    if (merge_only) {
      const MergeResult m = merge_series_parts(selected, parts, out, s);
      report_merge(m, out);
      if (!plot.empty() && m.rows > 0) draw_series(out, plot);
      return m.missing ? cli::exit_incomplete : cli::exit_done;
    }

    std::size_t states_total = 0, states_done = 0;
    const auto todo = pending_cases(shard_cases(selected, shard), parts, force,
                                    [](const CaseSpec& c, const std::filesystem::path& f) {
                                      std::cerr << "skip " << c.name << " (done: " << f.string()
                                                << ")\n";
                                    });
    for (const auto& c : todo) states_total += c.stresses_kPa.size();
    std::cerr << "gapstiff-dem-series: " << todo.size() << " case(s), " << states_total
              << " state(s), " << s.fines << " initial fines, " << nthreads << " thread(s), shard "
              << shard.k << "/" << shard.n << "\n";
    ps.log = [](const std::string& line) { std::cerr << "  " << line << "\n"; };
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    MatrixCache matrices(parts, s, ps.log);
    const std::size_t failed = run_series_cases(
        todo, s, parts, matrices,
        [&](std::size_t ci, const CaseSpec& c, const StateResult& st) {
          ++states_done;
          const double el = elapsed(), rate = static_cast<double>(states_done) / el;
          const double eta = static_cast<double>(states_total - states_done) / rate;
          const double sliding = st.dynamic_result ? st.dynamic_result->end.sliding_percent : 0.0;
          std::fprintf(
              stderr,
              "[%zu/%zu] %-11s sigma3 = %3.0f kPa: e = %.4f phi_a = %.3f N_f = %zu N_a = %zu "
              "G = %.1f MPa sliding %.2f%% steps servo %llu settle %llu probe %llu | %zu/%zu "
              "states, %.2f states/min, elapsed %s, ETA %s\n",
              ci + 1, todo.size(), c.name.c_str(), st.sigma3_target / 1e3, st.e, st.phi_a,
              st.volumes.n_fines, st.volumes.n_coarse, st.G() / 1e6, sliding,
              static_cast<unsigned long long>(st.steps.servo),
              static_cast<unsigned long long>(st.steps.settle),
              static_cast<unsigned long long>(st.steps.probe), states_done, states_total,
              60.0 * rate, format_seconds(el).c_str(), format_seconds(eta).c_str());
        },
        [](const CaseSpec& c, const std::string& why) {
          // a numerical failure loses this case only; the others still run
          std::cerr << "gapstiff-dem-series: case " << c.name << " FAILED: " << why << "\n";
        });
    std::cerr << "done in " << format_seconds(elapsed()) << "\n";
    if (shard.n == 1) {
      report_merge(merge_series_parts(selected, parts, out, s), out);
      if (!plot.empty()) draw_series(out, plot);
    } else
      std::cerr
          << "shard finished; run with --merge (same --out/--cases) once all shards are done\n";
    if (failed) {
      std::cerr << "gapstiff-dem-series: " << failed << " case(s) failed (see above)\n";
      return cli::exit_incomplete;
    }
    return cli::exit_done;
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-series: " << gapstiff::one_line(e.what()) << "\n";
    return cli::exit_code_of(e);
  }
}
