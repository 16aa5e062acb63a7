// gapstiff-dem-lammps-bench: the same packing, the same fixed number of steps in gapstiff and in
// LAMMPS (1 core each, then 2: OpenMP threads for gapstiff, MPI ranks for LAMMPS), printing
// contact updates per second (touching contacts x steps / wall time of the stepping loop), their
// ratio, and the mean stress each code computes at the start and at the end. gapstiff runs twice
// per core count: with the step's streamed force loop and with the reference loop it is tested
// against (compute_forces then gather), so the table gives both ratios from one run; the machine's
// load average is printed with it. With --coarse the packing becomes a mixture first (coarse
// spheres, or natural aggregates with --clumps: LAMMPS is then skipped, it has no clumps here),
// brought to equilibrium at the packing's stress (--settle-at) so that both codes step a jammed
// mixture, not one still collapsing after the insertion.
// Both start from the data file (no tangential history in either); the cell is held fixed (all
// axes strain rate 0). Damping differs (gapstiff: local non-viscous; LAMMPS: fix viscous), so the
// end stresses agree only as far as the packing is in equilibrium.
// With --rounds N the whole set runs N times, the codes in turn at each core count (streamed,
// reference, LAMMPS), so that a ratio compares runs minutes apart at most; every ratio is then
// given per round and as the median over the rounds (on a shared machine absolute speed drifts).
// With --back-to-back N each code's speed-up over one core is measured once more in N pairs of
// runs, one core then n (or n then one, swapped from pair to pair) right after each other: the
// machine's load moves within seconds, and a round puts the other codes' runs between them. The
// two codes' pairs alternate, so that both meet the same minutes of the machine.
// gapstiff renumbers a sphere scene's bodies along the curve of its neighbour list at every build
// (--keep-numbering: as they are numbered), as LAMMPS sorts its atoms spatially.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/io/process.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;

namespace {
struct Row {
  std::string code;
  int cores = 1;
  int round = 1;
  double seconds = 0, contacts = 0, rate = 0, p0 = 0, p1 = 0;
  double bytes_per_body = 0;  ///< gapstiff: bodies, spheres, the list and the force loop's arrays
  bool ok = false;
};

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

bool tagged(const std::string& out, const std::string& tag, std::vector<double>& v) {
  const auto at = out.rfind(tag + " ");
  if (at == std::string::npos) return false;
  std::istringstream is(out.substr(at + tag.size(), out.find('\n', at) - at - tag.size()));
  v.clear();
  double x;
  while (is >> x) v.push_back(x);
  return !v.empty();
}
/// The sphere packing with its bodies stored in a random order (seeded): a packing whose ids are
/// random in space, as one numbered by another code.
Simulation shuffled(const Simulation& s, std::uint64_t seed) {
  if (s.bodies.clumps) throw std::invalid_argument("--shuffle: clump scenes are not supported");
  std::vector<std::size_t> order(s.bodies.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  Simulation t = s;
  t.bodies = Bodies{};
  t.spheres = Spheres{};
  const Bodies& B = s.bodies;
  for (std::size_t b : order) {
    const auto id = add_sphere(t.bodies, t.spheres, B.phase[b], B.x[b], B.y[b], B.z[b],
                               s.spheres.radius[b], 1.0 / (B.inv_mass[b] * B.volume[b]));
    Bodies& T = t.bodies;
    T.inv_mass[id] = B.inv_mass[b];
    T.inv_inertia[id] = B.inv_inertia[b];
    for (auto [to, from] : {std::pair{&T.vx, &B.vx},
                            {&T.vy, &B.vy},
                            {&T.vz, &B.vz},
                            {&T.wx, &B.wx},
                            {&T.wy, &B.wy},
                            {&T.wz, &B.wz}})
      (*to)[id] = (*from)[b];
  }
  t.invalidate();
  return t;
}

/// The 1-, 5- and 15-minute load averages of the machine.
std::string load_average() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(f >> a >> b >> c)) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

/// gapstiff stepping `base` for `steps` on n OpenMP threads (none without OpenMP) with the force
/// loop `loop`; with `renumber`, the bodies renumbered along the curve at every list build, the
/// first one at the first step.
std::optional<Row> run_gapstiff(const Simulation& base, std::uint64_t steps, int n, std::size_t nc0,
                                double p_start, ForceLoop loop, bool renumber) {
  Row r;
  r.code = loop == ForceLoop::streamed ? "gapstiff" : "reference";
  r.cores = n;
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  if (n > 1) {
    std::printf("gapstiff built without OpenMP: %d threads skipped\n", n);
    return std::nullopt;
  }
#endif
  Simulation sim = base;
  sim.step_count = 0;
  sim.force_loop = loop;
  if (renumber) {  // at the run's first step (its time counted)
    sim.neighbors.renumber_bodies = true;
    sim.neighbors.dirty = true;
  }
  std::size_t nc_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& c : sim.neighbors.pairs) nc_sum += c.delta > 0;
  std::size_t bytes = sim.neighbors.memory_bytes() + sim.streamed.memory_bytes();
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  for (auto* v : Bodies::double_arrays_of(sim.bodies)) bytes += held(*v);
  bytes += held(sim.bodies.phase) + held(sim.bodies.sphere_begin) + held(sim.bodies.sphere_count);
  for (auto* v : {&sim.spheres.radius, &sim.spheres.lx, &sim.spheres.ly, &sim.spheres.lz,
                  &sim.spheres.ox, &sim.spheres.oy, &sim.spheres.oz})
    bytes += held(*v);
  bytes += held(sim.spheres.body);
  r.bytes_per_body = static_cast<double>(bytes) / static_cast<double>(sim.bodies.size());
  r.contacts = 0.5 * static_cast<double>(nc0 + nc_sum);
  r.rate = r.contacts * static_cast<double>(steps) / r.seconds;
  r.p0 = p_start;
  sim.compute_forces();
  r.p1 = mean_stress(sim);
  r.ok = true;
  return r;
}

/// Writes <work>/bench.data and bench.in: the scene, then `steps` steps with the contact counts.
void write_lammps_run(const Simulation& base, const std::string& work, std::uint64_t steps) {
  std::filesystem::create_directories(work);
  lammps::ExportOptions eo;
  eo.probe = false;
  eo.relax_steps = 0;  // both codes step the packing as read
  lammps::export_scene(base, work + "/bench", eo);
  std::ofstream f(work + "/bench.in", std::ios::app);
  f << "compute cn all contact/atom\ncompute ncs all reduce sum c_cn\n"
    << "variable nc equal c_ncs/2\n"
    << "thermo_style custom step c_pvir v_nc\nthermo " << steps << "\n"
    << "run 0\nprint \"GAPSTIFF_NC0 ${nc}\"\n"
    << "run " << steps << "\n"
    << "print \"GAPSTIFF_END ${p} ${nc}\"\n";
}

/// LAMMPS running bench.in on n MPI ranks (nothing when it fails; the reason is printed).
std::optional<Row> run_lammps(const std::string& work, const std::string& lmp,
                              const std::string& mpirun, std::uint64_t steps, int n) {
  Row r;
  r.code = "lammps";
  r.cores = n;
  const std::string out = "bench_" + std::to_string(n) + ".out";
  // started with an argument vector in the work folder (no shell: paths may hold anything)
  std::vector<std::string> argv;
  if (n > 1) argv = {mpirun, "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(n)};
  argv.insert(argv.end(), {lmp, "-in", "bench.in", "-log", "none", "-screen", out});
  gapstiff::io::ProgramOptions po;
  po.working_directory = work;
  const gapstiff::io::ProgramRun run = gapstiff::io::run_program(argv, po);
  const int rc = run.ok() ? 0 : (run.exit_code != 0 ? run.exit_code : -1);
  const std::string text = slurp(work + "/" + out);
  std::vector<double> p0, nc0v, end;
  const auto lt = text.rfind("Loop time of ");
  if (rc != 0 || lt == std::string::npos || !tagged(text, "GAPSTIFF_P0", p0) ||
      !tagged(text, "GAPSTIFF_NC0", nc0v) || !tagged(text, "GAPSTIFF_END", end) || end.size() < 2) {
    std::printf("LAMMPS on %d core(s) failed (rc %d); see %s/%s\n", n, rc, work.c_str(),
                out.c_str());
    return std::nullopt;
  }
  r.seconds = std::atof(text.c_str() + lt + 13);
  r.contacts = 0.5 * (nc0v[0] + end[1]);
  r.rate = r.contacts * static_cast<double>(steps) / r.seconds;
  r.p0 = p0[0];
  r.p1 = end[0];
  r.ok = true;
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gapstiff-dem-lammps-bench: gapstiff and LAMMPS side by side on one packing"};
  std::string input, lmp = "lmp", mpirun = "mpirun", work = "lammps-bench";
  std::uint64_t steps = 2000;
  int tile = 1;
  std::uint64_t shuffle_seed = 0;
  std::size_t coarse = 0;
  bool clumps = false;
  double settle_at = -1.0;
  bool renumber = true;
  std::vector<int> cores{1, 2};
  int rounds = 1;
  int back_to_back = 0;
  double M = 10e9, nu = 0.15, mu = 0.30;
  app.add_option("input", input,
                 "packing (LAMMPS data file, plain or gzip, or gapstiff checkpoint)")
      ->required();
  app.add_option("--steps", steps, "time steps in each run");
  app.add_option("--tile", tile,
                 "tile the periodic packing n x n x n times first (same state, n^3 bodies)")
      ->check(CLI::Range(1, 10));
  app.add_option(
      "--shuffle", shuffle_seed,
      "store the bodies in a random order drawn from this seed (after tiling; 0: as read)");
  app.add_option("--coarse", coarse,
                 "insert this many coarse aggregates (6 mm, as the protocol does: fines inside "
                 "deleted, grown at 10 kPa) before the runs");
  app.add_option("--settle-at", settle_at,
                 "with --coarse: bring the mixture to equilibrium at this mean stress (Pa; FIRE, "
                 "the protocol's tolerances) before the runs; default the packing's stress as "
                 "read, 0 as the insertion leaves it")
      ->check(CLI::Validator(
          [](std::string& v) {
            const double x = std::strtod(v.c_str(), nullptr);
            return x >= 0.0 && x <= 1e9 ? std::string{}
                                        : "a mean stress in Pa from 0 to 1e9, not " + v;
          },
          "Pa"));
  app.add_flag("--clumps", clumps,
               "the aggregates are natural ones (clumps of 123 spheres; LAMMPS is skipped)");
  app.add_flag("--renumber,!--keep-numbering", renumber,
               "gapstiff renumbers a sphere scene's bodies along its neighbour list's Morton "
               "curve at every list build (the default; LAMMPS sorts its atoms every 1000 steps)");
  app.add_option("--cores", cores, "core counts to run (OpenMP threads / MPI ranks)");
  app.add_option("--rounds", rounds,
                 "run every code at every core count this many times, in turn; the ratios are "
                 "then medians over the rounds")
      ->check(CLI::Range(1, 50));
  app.add_option("--back-to-back", back_to_back,
                 "then measure each code's speed-up over one core in this many pairs of runs "
                 "back to back (the order swapped from pair to pair); their median")
      ->check(CLI::Range(0, 50));
  app.add_option("--lmp", lmp, "LAMMPS executable");
  app.add_option("--mpirun", mpirun, "MPI launcher for more than one LAMMPS rank");
  app.add_option("--workdir", work, "folder for the LAMMPS files");
  app.add_option("--shear-modulus", M, "particle shear modulus M, Pa");
  app.add_option("--poisson", nu, "Poisson ratio");
  app.add_option("--friction", mu, "contact friction");
  CLI11_PARSE(app, argc, argv);

  Simulation base;
  try {
    Material mat;
    mat.shear_modulus = M;
    mat.poisson = nu;
    mat.friction = mu;
    LoadedScene scene = load_scene(input, mat);
    base = std::move(scene.sim);
    base.material.friction = mu;
    // no tangential history in either code: start both from the positions only, as LAMMPS
    // reads them
    auto positions_only = [&] {
      base = lammps::parse_data(lammps::data_text(base), input, base.material);
    };
    if (scene.checkpoint) positions_only();
    if (tile > 1) base = tile_periodically(base, tile);
    if (shuffle_seed != 0) base = shuffled(base, shuffle_seed);
    if (coarse > 0) {
      ProtocolSettings ps = protocol_settings_for(base);
      if (settle_at < 0) {  // the packing's stress as read
        base.neighbors.build(base.cell, base.bodies, base.spheres);
        base.compute_forces();
        settle_at = mean_stress(base);
      }
      const ClumpShape shape = clumps ? natural_aggregate(1) : ClumpShape{};
      set_stage_time_step(base, ps, 5.0 * ps.preparation_stress);
      insert_aggregates(base, place_aggregates(coarse, base.cell, ps, 1), mu, ps,
                        clumps ? &shape : nullptr, 1);
      if (settle_at > 0) {
        set_stage_time_step(base, ps, settle_at);
        const EquilibriumResult eq = equilibrate_isotropic(
            base, settle_at, mu, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
        std::printf("mixture settled at %.6g Pa: %s after %llu steps (unbalanced %.3g)\n",
                    settle_at, eq.converged ? "in equilibrium" : "NOT in equilibrium",
                    static_cast<unsigned long long>(eq.steps), eq.unbalanced);
      }
      base.material.friction = mu;
      if (!clumps) positions_only();
    }
  } catch (const std::exception& e) {
    std::cerr << "gapstiff-dem-lammps-bench: " << e.what() << "\n";
    return 2;
  }
  base.neighbors.build(base.cell, base.bodies, base.spheres);
  base.compute_forces();
  const double p_start = mean_stress(base);
  const ProtocolSettings ps = protocol_settings_for(base);
  set_stage_time_step(base, ps, std::max(p_start, 1.0));
  base.servo = Servo{};  // all axes strain rate 0: fixed cell
  std::size_t nc0 = 0;
  for (const auto& c : base.neighbors.pairs) nc0 += c.delta > 0;
  std::printf(
      "packing %s: %zu bodies (%zu spheres), %zu contacts, p = %.9g Pa, dt = %.3g s, %llu "
      "steps\n",
      input.c_str(), base.bodies.size(), base.spheres.size(), nc0, p_start, base.dt,
      static_cast<unsigned long long>(steps));
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  std::printf(
      "load average at the start: %s; streamed force loop: %s law; bodies %s; OMP_WAIT_POLICY "
      "%s\n",
      load_average().c_str(), base.streamed.vectorised() ? "AVX2" : "scalar",
      renumber && !base.bodies.clumps ? "renumbered along the curve" : "as numbered",
      wait ? wait : "unset");

  std::vector<Row> rows;
  const bool lammps = !base.bodies.clumps;
  if (lammps)
    write_lammps_run(base, work, steps);
  else
    std::printf("clumps: LAMMPS skipped\n");
  for (int round = 1; round <= rounds; ++round)
    for (int n : cores) {
      std::vector<std::optional<Row>> runs;
      for (ForceLoop loop : {ForceLoop::streamed, ForceLoop::reference})
        runs.push_back(run_gapstiff(base, steps, n, nc0, p_start, loop, renumber));
      if (lammps) runs.push_back(run_lammps(work, lmp, mpirun, steps, n));
      for (auto& r : runs)
        if (r) {
          r->round = round;
          rows.push_back(*r);
        }
    }
  std::printf("\n%-9s %5s %5s %10s %10s %16s %16s %16s %12s\n", "code", "cores", "round", "loop s",
              "contacts", "contact upd/s", "p start (Pa)", "p end (Pa)", "bytes/body");
  for (const auto& r : rows)
    std::printf("%-9s %5d %5d %10.3f %10.0f %16.4g %16.9g %16.9g %12.0f\n", r.code.c_str(), r.cores,
                r.round, r.seconds, r.contacts, r.rate, r.p0, r.p1, r.bytes_per_body);
  std::printf("\n");
  auto find = [&rows](const std::string& code, int n, int round) -> const Row* {
    for (const auto& r : rows)
      if (r.code == code && r.cores == n && r.round == round) return &r;
    return nullptr;
  };
  // the ratio a / b of the rates of two codes at core counts na, nb in every round where both ran
  auto ratios = [&](const std::string& a, int na, const std::string& b, int nb) {
    std::vector<double> out;
    for (int round = 1; round <= rounds; ++round)
      if (const Row* x = find(a, na, round), *y = find(b, nb, round); x && y)
        out.push_back(x->rate / y->rate);
    return out;
  };
  auto report = [](const std::string& what, std::vector<double> v, const char* of = "rounds") {
    if (v.empty()) return;
    if (v.size() == 1) {
      std::printf("%s %.3f\n", what.c_str(), v[0]);
      return;
    }
    std::string each;
    for (double x : v) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s%.3f", each.empty() ? "" : " ", x);
      each += buf;
    }
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    const double median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
    std::printf("%s %.3f: median over %zu %s (each: %s)\n", what.c_str(), median, v.size(), of,
                each.c_str());
  };
  for (int n : cores) {
    const std::string at = std::to_string(n) + " core(s): ";
    report(at + "streamed/reference speed ratio", ratios("gapstiff", n, "reference", n));
    report(at + "gapstiff/LAMMPS speed ratio", ratios("gapstiff", n, "lammps", n));
    report(at + "reference loop/LAMMPS speed ratio", ratios("reference", n, "lammps", n));
    if (const Row* g = find("gapstiff", n, 1), *l = find("lammps", n, 1); g && l)
      std::printf("%sp start differs from LAMMPS's by %.2e, p end by %.2e (relative)\n", at.c_str(),
                  (g->p0 - l->p0) / l->p0, (g->p1 - l->p1) / l->p1);
  }
  for (int n : cores)
    if (n > 1) {
      report("streamed loop: " + std::to_string(n) + " threads / 1 thread",
             ratios("gapstiff", n, "gapstiff", 1));
      report("LAMMPS: " + std::to_string(n) + " ranks / 1 rank", ratios("lammps", n, "lammps", 1));
    }
  // pairs of runs at one core and at n back to back, gapstiff's and LAMMPS's in turn so that both
  // codes' k-th pairs fall in the same minute: each pair's speed-up, then their median
  using Runner = std::function<std::optional<Row>(int)>;
  struct Code {
    std::string what;
    Runner run;
    std::vector<double> speed_up;
    bool ok = true;
  };
  for (int n : cores) {
    if (n <= 1 || back_to_back <= 0) continue;
    std::vector<Code> codes;
    auto add = [&codes](std::string what, Runner run) {
      codes.push_back({std::move(what), std::move(run), {}, true});
    };
    add("streamed loop: " + std::to_string(n) + " threads / 1 thread", [&](int c) {
      return run_gapstiff(base, steps, c, nc0, p_start, ForceLoop::streamed, renumber);
    });
    if (lammps)
      add("LAMMPS: " + std::to_string(n) + " ranks / 1 rank",
          [&](int c) { return run_lammps(work, lmp, mpirun, steps, c); });
    for (int k = 0; k < back_to_back; ++k) {
      const bool one_first = k % 2 == 0;
      for (Code& code : codes) {
        if (!code.ok) continue;
        const std::optional<Row> a = code.run(one_first ? 1 : n), b = code.run(one_first ? n : 1);
        if (!a || !b) {
          code.ok = false;
          continue;
        }
        const Row &one = one_first ? *a : *b, &many = one_first ? *b : *a;
        std::printf("back to back, pair %d, %s: %.3f s on 1, %.3f s on %d\n", k + 1,
                    one.code.c_str(), one.seconds, many.seconds, n);
        code.speed_up.push_back(many.rate / one.rate);
      }
    }
    for (const Code& code : codes)
      if (code.ok) report(code.what + ", back to back", code.speed_up, "pairs");
  }
  std::printf("load average at the end: %s\n", load_average().c_str());
  return 0;
}
