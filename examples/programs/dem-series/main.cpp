// gapstiff-dem-series: regenerates the paper's DEM reference data (Table 1 case list) with the
// bundled kernel: one CSV row per state. Cases are written atomically one by one to
// <out>.parts/<case>.csv (a rerun skips finished cases), merged into <out> at the end or by
// --merge.
#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/series.hpp"
#include "gapstiff/dem/static_probe.hpp"
#include "gapstiff/io/atomic_file.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fs = std::filesystem;
using namespace gapstiff::dem;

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

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The series CSV header plus the probe columns of issue 5 (appended: older readers keep working).
std::string full_header() {
  return csv_header() +
         ",probe,G_static_MPa,G_static_iso_MPa,K_static_iso_MPa,static_anisotropy,G_dynamic_MPa,"
         "static_s,static_rattlers";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Regenerate the paper's DEM reference data (Table 1) with gapstiff's DEM kernel"};
  std::string scale = "quick", cases_opt, out, shard_opt, mu_opt, parts_opt;
  std::uint64_t seed = 1;
  std::size_t fines = 0;
  bool merge_only = false, list = false, target_e = false, force = false;
  int threads = 0;
  ProtocolSettings ps;
  std::string probe = "auto";
  app.add_option("--scale", scale, "quick (2,000 fines) or paper (20,000 fines)")
      ->check(CLI::IsMember({"quick", "paper"}));
  app.add_option("--fines", fines, "number of initial fines (overrides --scale)")
      ->check(CLI::Range(std::size_t{50}, std::size_t{10000000}));
  app.add_option(
      "--cases", cases_opt,
      "comma-separated case names or prefixes (S1, S2, S3, A, S1-psi8.1, ...); default all");
  app.add_option("--seed", seed, "random seed (gas, aggregate placement, clump shape)");
  app.add_option("--out", out, "output CSV (default dem-<scale>.csv)");
  app.add_option("--parts", parts_opt,
                 "folder of per-case results and matrix checkpoints (default <out>.parts)");
  app.add_option("--shard", shard_opt, "k/N: run only the cases i with i % N == k - 1");
  app.add_flag("--merge", merge_only, "merge the finished case files into --out and exit");
  app.add_flag("--list", list, "list the cases and exit");
  app.add_flag("--target-e", target_e,
               "prepare each matrix to the paper's void ratio (secant search over mu_prep)");
  app.add_option("--mu-prep", mu_opt,
                 "mu_prep per matrix, e.g. dense=0.035,medium=0.09,loose=0.20");
  app.add_flag("--force", force, "rerun cases whose results already exist");
  app.add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--probe-steps", ps.probe_steps, "steps of the dynamic probe")
      ->check(CLI::Range(std::uint64_t{100}, std::uint64_t{100000000}));
  app.add_option("--probe-strain", ps.probe_strain, "final axial strain of the probe")
      ->check(CLI::Range(1e-8, 1e-3));
  app.add_option("--dt-safety", ps.time_step_safety,
                 "time step as a fraction of the critical step (> 1 is refused before the run)")
      ->check(CLI::PositiveNumber);
  app.add_option("--density-scale", ps.density_scale, "density scaling factor (reported)")
      ->check(CLI::PositiveNumber);
  app.add_option("--probe", probe,
                 "stiffness probe: static (contact network), dynamic (Eq. 7 strain probe), both, "
                 "or auto (default: static; with --static-solver ldlt/cholmod only up to 5,000 "
                 "fines, dynamic above, where a sparse factorisation costs more than the probe "
                 "run); G_MPa is the static G with static, the dynamic G with dynamic or "
                 "both")
      ->check(CLI::IsMember({"auto", "static", "dynamic", "both"}));
  std::string static_solver = "auto";
  app.add_option(
         "--static-solver", static_solver,
         "static probe solver: auto (= pcg: SSOR-preconditioned conjugate gradients stopped "
         "on the energy-norm error, a direct solve if it does not converge), pcg, ldlt, "
         "cholmod (direct), cg (incomplete-Cholesky CG, residual test)")
      ->check(CLI::IsMember({"auto", "pcg", "ldlt", "cholmod", "cg"}));
  CLI11_PARSE(app, argc, argv);

  try {
#ifdef _OPENMP
    if (threads > 0) omp_set_num_threads(threads);
    const int nthreads = omp_get_max_threads();
#else
    const int nthreads = 1;
#endif
    if (fines == 0) fines = (scale == "paper") ? 20000 : 2000;
    // measured (examples/programs/dem-series/README.md): with a direct solve the static probe takes
    // 184 s against 11 s for a 1,000-step dynamic probe at 20,000 bodies (the factorisation of a
    // 3-D contact network grows about as n^2); the default PCG grows as n (0.9 s there)
    const bool direct = static_solver == "ldlt" || static_solver == "cholmod";
    if (probe == "auto") probe = !direct || fines <= 5000 ? "static" : "dynamic";
    if (out.empty()) out = "dem-" + scale + ".csv";
    const fs::path parts = parts_opt.empty() ? fs::path(out + ".parts") : fs::path(parts_opt);

    // case selection
    const auto all = table1_cases();
    std::vector<CaseSpec> selected;
    const auto wanted = split(cases_opt, ',');
    for (const auto& w : wanted) {
      bool hit = false;
      for (const auto& c : all) hit |= c.name.rfind(w, 0) == 0;
      if (!hit) throw CLI::ValidationError("--cases", "no case matches '" + w + "' (see --list)");
    }
    for (const auto& c : all) {
      bool take = wanted.empty();
      for (const auto& w : wanted) take |= c.name.rfind(w, 0) == 0;
      if (take) selected.push_back(c);
    }
    if (list) {
      for (const auto& c : all)
        std::cout << c.name << "  series " << c.series << "  matrix " << c.matrix << "  aggregates "
                  << to_string(c.shape) << " x " << scaled_aggregates(c, fines) << " (paper "
                  << c.paper_N_a << ")\n";
      return 0;
    }
    // matrices
    auto matrices = default_matrices();
    for (const auto& kv : split(mu_opt, ',')) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || !matrices.count(kv.substr(0, eq)))
        throw CLI::ValidationError("--mu-prep",
                                   "expected dense=<mu>,medium=<mu>,loose=<mu>, got '" + kv + "'");
      const double mu = std::stod(kv.substr(eq + 1));
      if (!(mu >= 0.0 && mu <= 1.0))
        throw CLI::ValidationError("--mu-prep", "mu_prep must be in [0, 1]");
      matrices[kv.substr(0, eq)].mu_prep = mu;
    }
    // shard
    int shard_k = 1, shard_n = 1;
    if (!shard_opt.empty()) {
      const auto sl = shard_opt.find('/');
      try {
        if (sl == std::string::npos) throw std::invalid_argument("");
        shard_k = std::stoi(shard_opt.substr(0, sl));
        shard_n = std::stoi(shard_opt.substr(sl + 1));
      } catch (const std::exception&) {
        throw CLI::ValidationError("--shard", "expected k/N, got '" + shard_opt + "'");
      }
      if (shard_n < 1 || shard_k < 1 || shard_k > shard_n)
        throw CLI::ValidationError("--shard", "need 1 <= k <= N, got " + shard_opt);
    }
    {  // refuse an unstable time step before any work, with the numbers
      Simulation probe_sim;
      add_sphere(probe_sim.bodies, probe_sim.spheres, Phase::fine, 0, 0, 0, 0.5 * ps.d_fine,
                 ps.material.density * ps.density_scale);
      probe_sim.material = ps.material;
      set_stage_time_step(probe_sim, ps, 200e3);
    }
    std::ostringstream cmd;
    for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];

    auto merge = [&]() {
      std::ostringstream o;
      const std::time_t now = std::time(nullptr);
      char date[64];
      std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
      o << "# gapstiff-dem-series: the paper's Table 1 regenerated with the gapstiff DEM kernel\n"
        << "# merged by: " << cmd.str() << "\n# seed: " << seed << "  initial fines: " << fines
        << "  merged: " << date << "\n"
        << "# material: M = " << ps.material.shear_modulus << " Pa, nu = " << ps.material.poisson
        << ", rho = " << ps.material.density << " kg/m3 x density_scale " << ps.density_scale
        << "; probe friction " << ps.material.friction << "\n";
      // the commands that made the parts
      std::set<std::string> made_by;
      for (const auto& c : selected) {
        const fs::path f = parts / (c.name + ".csv");
        if (!fs::exists(f)) continue;
        std::stringstream ss(read_file(f));
        std::string line;
        while (std::getline(ss, line))
          if (line.rfind("# command: ", 0) == 0) made_by.insert(line.substr(11));
      }
      for (const auto& m : made_by) o << "# made by: " << m << "\n";
      o << full_header() << "\n";
      std::size_t missing = 0, rows = 0;
      for (const auto& c : selected) {
        const fs::path f = parts / (c.name + ".csv");
        if (!fs::exists(f)) {
          ++missing;
          continue;
        }
        std::stringstream ss(read_file(f));
        std::string line;
        while (std::getline(ss, line))
          if (!line.empty() && line[0] != '#' && line.rfind("case,", 0) != 0) {
            o << line << "\n";
            ++rows;
          }
      }
      gapstiff::io::write_file_atomically(out, o.str());
      std::cerr << "merged " << rows << " rows into " << out;
      if (missing) std::cerr << " (" << missing << " case(s) not finished yet)";
      std::cerr << "\n";
      return missing;
    };
    if (merge_only) return merge() ? 3 : 0;

    fs::create_directories(parts);
    std::vector<CaseSpec> mine;
    for (std::size_t i = 0; i < selected.size(); ++i)
      if (static_cast<int>(i % static_cast<std::size_t>(shard_n)) == shard_k - 1)
        mine.push_back(selected[i]);
    std::size_t states_total = 0, states_done = 0;
    std::vector<CaseSpec> todo;
    for (const auto& c : mine) {
      if (!force && fs::exists(parts / (c.name + ".csv"))) {
        std::cerr << "skip " << c.name << " (done: " << (parts / (c.name + ".csv")).string()
                  << ")\n";
        continue;
      }
      todo.push_back(c);
      states_total += c.stresses_kPa.size();
    }
    // shards start on different matrices (rotated order) so they prepare them in parallel
    {
      const std::vector<std::string> order{"dense", "medium", "loose"};
      auto rank = [&](const CaseSpec& c) {
        const auto pos = std::find(order.begin(), order.end(), c.matrix) - order.begin();
        return (pos - (shard_k - 1) % 3 + 3) % 3;
      };
      std::stable_sort(todo.begin(), todo.end(),
                       [&](const CaseSpec& a, const CaseSpec& b) { return rank(a) < rank(b); });
    }
    std::cerr << "gapstiff-dem-series: " << todo.size() << " case(s), " << states_total
              << " state(s), " << fines << " initial fines, " << nthreads << " thread(s), shard "
              << shard_k << "/" << shard_n << "\n";
    ps.log = [](const std::string& s) { std::cerr << "  " << s << "\n"; };
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    std::map<std::string, FinesSpecimen> cache;
    std::size_t failed = 0;
    for (std::size_t ci = 0; ci < todo.size(); ++ci) {
      const CaseSpec& c = todo[ci];
      const MatrixSpec& ms = matrices.at(c.matrix);
      if (!cache.count(c.matrix)) {
        // matrix checkpoint shared by cases and shards
        std::ostringstream key;
        key << "matrix-" << c.matrix << "-n" << fines << "-seed" << seed << "-"
            << (target_e ? "e" + std::to_string(ms.paper_e50) : "mu" + std::to_string(ms.mu_prep))
            << ".ckpt";
        const fs::path ck = parts / key.str();
        FinesSpecimen f;
        // another shard preparing the same matrix holds <checkpoint>.lock: wait for its result
        const fs::path lock = ck.string() + ".lock";
        bool own_lock = false;
        for (;;) {
          if (fs::exists(ck)) break;
          const int fd = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
          if (fd >= 0) {
            ::close(fd);
            own_lock = true;
            break;
          }
          std::cerr << "  matrix " << c.matrix << ": waiting for another shard (" << lock.string()
                    << ")\n";
          std::this_thread::sleep_for(std::chrono::seconds(5));
        }
        if (fs::exists(ck)) {
          f.sim = load_checkpoint(ck.string());
          f.mu_prep = f.sim.material.friction;
          f.void_ratio = phase_volumes(f.sim).void_ratio();
          f.equilibrium.converged = true;
          std::cerr << "  matrix " << c.matrix << ": loaded " << ck.string() << " (mu_prep "
                    << f.mu_prep << ", e " << f.void_ratio << ")\n";
        } else {
          std::cerr << "  matrix " << c.matrix << ": preparing " << fines << " fines ("
                    << (target_e ? "target e = " + std::to_string(ms.paper_e50)
                                 : "mu_prep = " + std::to_string(ms.mu_prep))
                    << ")\n";
          f = target_e ? prepare_fines_to_void_ratio(fines, ms.paper_e50, ps, seed)
                       : prepare_fines(fines, ms.mu_prep, ps, seed);
          if (!f.equilibrium.converged)
            std::cerr << "  warning: matrix " << c.matrix
                      << " did not reach the equilibrium tolerance (" << f.equilibrium.unbalanced
                      << ")\n";
          save_checkpoint(f.sim, ck.string());
          if (own_lock) fs::remove(lock);
        }
        cache[c.matrix] = std::move(f);
      }
      const FinesSpecimen& m = cache.at(c.matrix);
      try {
        std::ostringstream part;
        part << "# case " << c.name << " seed " << seed << "\n# command: " << cmd.str() << "\n"
             << full_header() << "\n";
        std::size_t idx = 0;
        // the static probe of each state, taken by the protocol's hook before the dynamic probe
        std::vector<StaticProbeResult> statics;
        ps.run_dynamic_probe = probe != "static";
        ps.on_probe_state = [&](const Simulation& sim) {
          if (probe != "dynamic") {
            StaticProbeSettings st;
            st.check_regularisation = false;
            st.solver = static_solver == "ldlt"      ? StaticSolver::ldlt
                        : static_solver == "cholmod" ? StaticSolver::cholmod
                        : static_solver == "cg"      ? StaticSolver::cg
                        : static_solver == "pcg"     ? StaticSolver::pcg
                                                     : StaticSolver::automatic;
            statics.push_back(static_probe(sim, st));
          }
        };
        run_case(c, m, ps, seed, [&](const StateResult& s0) {
          StateResult s = s0;
          const double g_dyn = s.probe.G;
          StaticProbeResult st;
          if (probe != "dynamic" && idx < statics.size()) st = statics[idx];
          if (probe == "static") s.probe.G = st.G_triaxial;
          std::ostringstream extra;
          extra << std::setprecision(8) << ',' << probe << ',' << st.G_triaxial / 1e6 << ','
                << st.G_iso / 1e6 << ',' << st.K_iso / 1e6 << ',' << st.anisotropy << ','
                << (probe == "static" ? std::string() : std::to_string(g_dyn / 1e6)) << ','
                << st.seconds_total << ',' << st.rattlers_removed + st.cluster_bodies_removed;
          part << csv_row(c, fines, seed, m.mu_prep, ps.density_scale, ps.probe_strain, s, idx)
               << extra.str() << "\n";
          ++idx;
          ++states_done;
          const double el = elapsed();
          const double rate = states_done / el;
          const double eta = (states_total - states_done) / rate;
          std::fprintf(
              stderr,
              "[%zu/%zu] %-11s sigma3 = %3.0f kPa: e = %.4f phi_a = %.3f N_f = %zu N_a = %zu "
              "G = %.1f MPa sliding %.2f%% | %zu/%zu states, %.2f states/min, elapsed %s, ETA %s\n",
              ci + 1, todo.size(), c.name.c_str(), s.sigma3_target / 1e3, s.e, s.phi_a,
              s.volumes.n_fines, s.volumes.n_coarse, s.probe.G / 1e6, s.probe.end.sliding_percent,
              states_done, states_total, 60.0 * rate, format_seconds(el).c_str(),
              format_seconds(eta).c_str());
        });
        gapstiff::io::write_file_atomically((parts / (c.name + ".csv")).string(), part.str());
      } catch (const run_error& e) {
        // a numerical failure loses this case only; the others still run
        ++failed;
        std::cerr << "gapstiff-dem-series: case " << c.name << " FAILED: " << e.what() << "\n";
      }
    }
    std::cerr << "done in " << format_seconds(elapsed()) << "\n";
    if (shard_n == 1)
      merge();
    else
      std::cerr
          << "shard finished; run with --merge (same --out/--cases) once all shards are done\n";
    if (failed) {
      std::cerr << "gapstiff-dem-series: " << failed << " case(s) failed (see above)\n";
      return 2;
    }
    return 0;
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-series: error: " << e.what() << "\n";
    return 1;
  }
}
