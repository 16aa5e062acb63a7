// The streamed force loop (streamed_forces.hpp) against the reference loop (Simulation's
// compute_forces then gather): forces, torques, stress and the contact state (tangential history
// included) within 1e-12 of the scene's scale at every one of hundreds of sheared steps with list
// rebuilds (each step's reference from the streamed run's state and history),
// on a LAMMPS-written sphere packing and on the same packing with natural aggregates (clumps);
// and the same run twice gives the same bits.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/scene.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;

namespace {
const std::string data_dir = GAPSTIFF_LAMMPS_TEST_DATA;

void set_threads(int n) {
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  (void)n;
#endif
}

/// The 160-sphere LAMMPS packing (10 kPa) tiled 2 x 2 x 2, low friction so that contacts slide,
/// compressed along x at a constant rate with the lateral stresses held: the tangential forces
/// build up.
Simulation sheared_spheres() {
  Material m;
  m.friction = 0.1;
  Simulation s =
      tile_periodically(lammps::read_data(data_dir + "/lammps-written-160.data.gz", m), 2);
  const ProtocolSettings ps = protocol_settings_for(s);
  set_stage_time_step(s, ps, 50e3);
  s.neighbors.skin = ps.skin * ps.d_fine;
  s.servo.triaxial(0, -400.0, 10e3);  // about 1e-4 axial strain over 400 steps
  return s;
}

/// The same packing with four natural aggregates (rigid clumps of 30 spheres, 3 mm: the cell is
/// small) inserted, grown and settled at 10 kPa.
Simulation sheared_mixture() {
  Simulation s = sheared_spheres();
  ProtocolSettings ps = protocol_settings_for(s);
  ps.d_coarse = 3.0e-3;
  ps.growth_steps = 1500;
  const ClumpShape shape = natural_aggregate(11, ps.d_coarse, 30);
  const auto centres = place_aggregates(4, s.cell, ps, 3);
  insert_aggregates(s, centres, 0.1, ps, &shape, 5);
  s.servo.max_strain_per_step = 1e-6;
  s.run(300);
  s.material.friction = 0.1;
  s.servo.triaxial(0, -400.0, 10e3);
  return s;
}

/// The largest contact force of a scene (the scale its forces are compared on).
double largest_contact_force(const Simulation& s) {
  double f = 0.0;
  for (const auto& c : s.neighbors.pairs) f = std::max(f, c.fn);
  return f;
}

/// Largest |a - b| / scale over the bodies' forces and torques, the stress, the pairs' state and
/// the positions; scale: the largest contact force (forces), times the cell edge (torques, stress
/// times volume), the cell edge (positions).
double largest_difference(const Simulation& a, const Simulation& b) {
  const double F = largest_contact_force(b), L = b.cell.length[0];
  double worst = F > 0.0 ? 0.0 : 1.0;
  auto take = [&worst](double x, double y, double scale) {
    worst = std::max(worst, std::abs(x - y) / scale);
  };
  const Bodies &A = a.bodies, &B = b.bodies;
  if (A.size() != B.size() || a.neighbors.pairs.size() != b.neighbors.pairs.size()) return 1.0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    take(A.fx[i], B.fx[i], F);
    take(A.fy[i], B.fy[i], F);
    take(A.fz[i], B.fz[i], F);
    take(A.tx[i], B.tx[i], F * L);
    take(A.ty[i], B.ty[i], F * L);
    take(A.tz[i], B.tz[i], F * L);
    take(A.x[i], B.x[i], L);
    take(A.y[i], B.y[i], L);
    take(A.z[i], B.z[i], L);
  }
  const double V = b.cell.volume();
  for (std::size_t k = 0; k < 9; ++k) take(a.stress[k] * V, b.stress[k] * V, F * L);
  for (std::size_t p = 0; p < a.neighbors.pairs.size(); ++p) {
    const Contact &x = a.neighbors.pairs[p], &y = b.neighbors.pairs[p];
    if (x.key() != y.key() || x.sliding != y.sliding) return 1.0;
    take(x.fn, y.fn, F);
    take(x.delta, y.delta, L);
    for (std::size_t q = 0; q < 3; ++q) {
      take(x.ft[q], y.ft[q], F);
      take(x.n[q], y.n[q], 1.0);
    }
  }
  return worst;
}

/// Contacts with a tangential force, and sliding ones (the history the comparison covers).
std::pair<std::size_t, std::size_t> history(const Simulation& s) {
  std::size_t with_ft = 0, sliding = 0;
  for (const auto& c : s.neighbors.pairs) {
    with_ft += (c.ft[0] != 0.0 || c.ft[1] != 0.0 || c.ft[2] != 0.0) ? 1 : 0;
    sliding += c.sliding;
  }
  return {with_ft, sliding};
}

/// Pairs of `before` (the list of revision `revision`) that held a force and are apart in
/// `after`'s list a step later; 0 where the list was rebuilt in between.
std::size_t touching_to_apart(const std::vector<Contact>& before, std::uint64_t revision,
                              const Simulation& after) {
  const auto& Q = after.neighbors.pairs;
  if (after.neighbors.revision != revision || before.size() != Q.size()) return 0;
  std::size_t n = 0;
  for (std::size_t p = 0; p < Q.size(); ++p) n += (before[p].fn > 0.0 && Q[p].delta <= 0.0) ? 1 : 0;
  return n;
}

/// Steps `fast` (streamed loop, the four-pair law if `vector`) for `steps` steps, its list rebuilt
/// every 50 steps besides the skin's own rebuilds; before every step a copy of it with the reference
/// loop, stepped once beside it: the largest difference of one step's forces over the run.
double largest_difference_over(Simulation fast, int steps, bool vector) {
  fast.force_loop = ForceLoop::streamed;
  fast.streamed.allow_vector = vector;
  fast.streamed.min_pairs_per_thread = 0;  // as many threads as asked, on these small packings
  Simulation ref = fast;
  double worst = 0.0;
  std::size_t broken = 0;  // pairs touching before a step and apart after it (history cleared)
  for (int k = 1; k <= steps; ++k) {
    if (k % 50 == 0) fast.neighbors.dirty = true;
    ref = fast;
    ref.force_loop = ForceLoop::reference;
    const std::vector<Contact> before = fast.neighbors.pairs;
    const std::uint64_t revision = fast.neighbors.revision;
    fast.step();
    ref.step();
    worst = std::max(worst, largest_difference(fast, ref));
    broken += touching_to_apart(before, revision, fast);
  }
  const auto [with_ft, sliding] = history(ref);
  INFO("contacts with a tangential force: " << with_ft << ", sliding: " << sliding
                                            << ", contacts broken: " << broken);
  CHECK(with_ft > 100);
  CHECK(sliding > 0);
  CHECK(broken > 0);
  CHECK(fast.neighbors.builds >= static_cast<std::uint64_t>(steps / 50));
  return worst;
}

/// The whole state after `steps` steps of the streamed loop on `threads` threads.
std::vector<double> state_after(Simulation s, int steps, int threads) {
  set_threads(threads);
  s.force_loop = ForceLoop::streamed;
  s.streamed.min_pairs_per_thread = 0;
  for (int k = 1; k <= steps; ++k) {
    if (k % 50 == 0) s.neighbors.dirty = true;
    s.step();
  }
  set_threads(1);
  std::vector<double> out;
  for (auto* v : Bodies::double_arrays_of(s.bodies)) out.insert(out.end(), v->begin(), v->end());
  for (const auto& c : s.neighbors.pairs) {
    out.insert(out.end(), {c.delta, c.fn, c.n[0], c.n[1], c.n[2], c.ft[0], c.ft[1], c.ft[2]});
  }
  out.insert(out.end(), s.stress.begin(), s.stress.end());
  out.insert(out.end(), s.cell.length.begin(), s.cell.length.end());
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
}  // namespace

TEST_CASE("Streamed force loop = reference loop on a sphere packing over 400 sheared steps") {
  const Simulation s = sheared_spheres();
  set_threads(1);
  SECTION("one thread, the four-pair law") { CHECK(largest_difference_over(s, 400, true) < 1e-12); }
  SECTION("one thread, the scalar law") { CHECK(largest_difference_over(s, 400, false) < 1e-12); }
  SECTION("two threads") {
    set_threads(2);
    const double d = largest_difference_over(s, 60, true);
    set_threads(1);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("Streamed force loop = reference loop on a packing with clumps over 250 sheared steps") {
  set_threads(1);
  const Simulation s = sheared_mixture();
  REQUIRE(s.bodies.clumps);
  SECTION("one thread") { CHECK(largest_difference_over(s, 250, true) < 1e-12); }
  SECTION("two threads") {
    set_threads(2);
    const double d = largest_difference_over(s, 60, true);
    set_threads(1);
    CHECK(d < 1e-12);
  }
}

TEST_CASE("A streamed run is bit-reproducible for a thread count") {
  const Simulation s = sheared_spheres();
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    CHECK(same_bits(state_after(s, 60, threads), state_after(s, 60, threads)));
  }
}

TEST_CASE("A run relaxed by FIRE is bit-reproducible for a thread count") {
  Simulation s = sheared_spheres();
  s.begin_fire();
  for (int threads : {1, 2}) {
    INFO(threads << " thread(s)");
    CHECK(same_bits(state_after(s, 200, threads), state_after(s, 200, threads)));
  }
}

TEST_CASE("The pairs are stored along the bodies' Morton ranks") {
  Simulation s = sheared_spheres();
  s.neighbors.build(s.cell, s.bodies, s.spheres);
  const auto& NL = s.neighbors;
  REQUIRE(NL.body_rank.size() == s.bodies.size());
  std::vector<char> seen(s.bodies.size(), 0);
  for (auto r : NL.body_rank) seen[std::min<std::size_t>(r, seen.size() - 1)] = 1;
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(seen.size()));
  // consecutive pairs: the lower of their bodies' ranks never decreases
  std::uint32_t last = 0;
  std::size_t out_of_order = 0;
  for (const auto& c : NL.pairs) {
    const std::uint32_t lo =
        std::min(NL.body_rank[s.spheres.body[c.a]], NL.body_rank[s.spheres.body[c.b]]);
    out_of_order += lo < last ? 1 : 0;
    last = lo;
  }
  CHECK(out_of_order == 0);
  // neighbours in rank are neighbours in space: bodies of consecutive ranks are about a diameter
  // apart on average (the curve's jumps included)
  std::vector<std::size_t> by_rank(s.bodies.size());
  for (std::size_t i = 0; i < by_rank.size(); ++i) by_rank[NL.body_rank[i]] = i;
  auto mean_gap = [&s](auto index) {
    double sum = 0.0;
    const auto& B = s.bodies;
    for (std::size_t r = 1; r < B.size(); ++r) {
      const std::size_t i = index(r - 1), j = index(r);
      sum +=
          std::sqrt((B.x[i] - B.x[j]) * (B.x[i] - B.x[j]) + (B.y[i] - B.y[j]) * (B.y[i] - B.y[j]) +
                    (B.z[i] - B.z[j]) * (B.z[i] - B.z[j]));
    }
    return sum / static_cast<double>(B.size() - 1);
  };
  const double along_curve = mean_gap([&by_rank](std::size_t r) { return by_rank[r]; });
  const double d = 2.0 * s.min_radius();
  INFO("mean distance of rank neighbours: " << along_curve / d << " diameters");
  CHECK(along_curve < 2.0 * d);
}
