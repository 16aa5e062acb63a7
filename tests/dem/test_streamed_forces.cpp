// The streamed force loop (streamed_forces.hpp) against the reference loop (Simulation's
// compute_forces then gather): forces, torques, stress and the contact state (tangential history
// included) within 1e-12 of the scene's scale at every one of hundreds of sheared steps with list
// rebuilds (each step's reference from the streamed run's state and history),
// on a LAMMPS-written sphere packing and on the same packing with natural aggregates (clumps);
// and the same run twice gives the same bits, as do the integration four spheres at a time and
// one at a time. Renumbering the bodies along the curve moves every body with its contact state,
// and a step after it gives them the motion they have numbered as built (to round-off), as does
// splitting the list into the threads' shares with each share's ghosts numbered first.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/pair_shares.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/scene.hpp"
#include "gapstiff/dem/simd.hpp"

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

/// largest_difference_over (60 steps, the four-pair law) on two and on three threads, where the
/// pairs are split into shares with ghosts: below 1e-12 on each.
void check_on_more_threads(const Simulation& s) {
  for (int threads : {2, 3}) {
    set_threads(threads);
    const double d = largest_difference_over(s, 60, true);
    set_threads(1);
    INFO(threads << " threads");
    CHECK(d < 1e-12);
  }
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
  SECTION("two and three threads (their shares' ghosts)") { check_on_more_threads(s); }
  SECTION(
      "two and three threads, the bodies renumbered at each build (each share's ghosts first)") {
    Simulation renumbered = s;
    renumbered.neighbors.renumber_bodies = true;
    check_on_more_threads(renumbered);
  }
}

TEST_CASE("Streamed force loop = reference loop on a packing with clumps over 250 sheared steps") {
  set_threads(1);
  const Simulation s = sheared_mixture();
  REQUIRE(s.bodies.clumps);
  SECTION("one thread") { CHECK(largest_difference_over(s, 250, true) < 1e-12); }
  SECTION("two and three threads (their shares' ghosts)") { check_on_more_threads(s); }
}

TEST_CASE("A streamed run is bit-reproducible for a thread count") {
  Simulation s = sheared_spheres();
  for (bool renumber : {false, true}) {
    s.neighbors.renumber_bodies = renumber;
    for (int threads : {1, 2, 3}) {
      INFO(threads << " thread(s), bodies renumbered at each build: " << renumber);
      CHECK(same_bits(state_after(s, 60, threads), state_after(s, 60, threads)));
    }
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

TEST_CASE("Integrating four spheres at a time gives the bits of one at a time") {
  Simulation lanes = sheared_spheres();
  REQUIRE(lanes.local_damping > 0.0);
  if (!simd::cpu_has_avx2()) WARN("no AVX2 here: both runs integrate one sphere at a time");
  Simulation single = lanes;
  single.integrate_in_lanes = false;
  SECTION("local damping") {
    CHECK(same_bits(state_after(lanes, 200, 1), state_after(single, 200, 1)));
  }
  SECTION("FIRE") {
    lanes.begin_fire();
    single.begin_fire();
    CHECK(same_bits(state_after(lanes, 200, 1), state_after(single, 200, 1)));
  }
}

namespace {
/// For each body of `renumbered`, the body of `original` at exactly its position (none: -1).
std::vector<long> same_place(const Simulation& renumbered, const Simulation& original) {
  std::map<std::array<double, 3>, long> at;
  const Bodies& O = original.bodies;
  for (std::size_t i = 0; i < O.size(); ++i) at[{O.x[i], O.y[i], O.z[i]}] = static_cast<long>(i);
  const Bodies& R = renumbered.bodies;
  std::vector<long> out(R.size(), -1);
  for (std::size_t k = 0; k < R.size(); ++k) {
    const auto it = at.find({R.x[k], R.y[k], R.z[k]});
    if (it != at.end()) out[k] = it->second;
  }
  return out;
}
}  // namespace

TEST_CASE("Renumbering the bodies along the curve moves every body with its contacts") {
  Simulation original = sheared_spheres();
  original.run(100);  // tangential forces and sliding contacts
  original.neighbors.build(original.cell, original.bodies, original.spheres);
  Simulation renumbered = original;
  renumbered.neighbors.renumber_bodies = true;
  renumbered.neighbors.build(renumbered.cell, renumbered.bodies, renumbered.spheres);
  REQUIRE(renumbered.neighbors.renumberings == 1);
  Simulation ranked = renumbered;  // the curve's ranks taken afresh, without renumbering
  ranked.neighbors.renumber_bodies = false;
  ranked.neighbors.build(ranked.cell, ranked.bodies, ranked.spheres);
  const auto& rank = ranked.neighbors.body_rank;
  std::size_t in_place = 0;
  for (std::size_t i = 0; i < rank.size(); ++i) in_place += rank[i] == i ? 1 : 0;
  CHECK(in_place == rank.size());  // body i is the i-th along the curve

  const std::vector<long> from = same_place(renumbered, original);
  const Bodies &R = renumbered.bodies, &O = original.bodies;
  std::vector<char> taken(O.size(), 0);
  std::size_t moved = 0, same = 0;
  for (std::size_t k = 0; k < R.size(); ++k) {
    REQUIRE(from[k] >= 0);
    const auto i = static_cast<std::size_t>(from[k]);
    taken[i] = 1;
    moved += i != k ? 1 : 0;
    same += (R.vx[k] == O.vx[i] && R.wz[k] == O.wz[i] && R.inv_mass[k] == O.inv_mass[i] &&
             R.inv_inertia[k] == O.inv_inertia[i] && R.phase[k] == O.phase[i] &&
             renumbered.spheres.radius[k] == original.spheres.radius[i])
                ? 1
                : 0;
  }
  CHECK(std::count(taken.begin(), taken.end(), 1) == static_cast<long>(O.size()));
  CHECK(moved > O.size() / 2);
  CHECK(same == R.size());

  // every pair with its state: the same contact, seen from the other sphere where swapped
  std::map<std::uint64_t, const Contact*> by_key;
  for (const auto& c : original.neighbors.pairs) by_key[c.key()] = &c;
  std::size_t matched = 0, swapped = 0, with_force = 0;
  for (const auto& c : renumbered.neighbors.pairs) {
    const auto a = static_cast<std::uint64_t>(from[c.a]), b = static_cast<std::uint64_t>(from[c.b]);
    const bool flip = a > b;
    const auto it = by_key.find(flip ? (b << 32) | a : (a << 32) | b);
    if (it == by_key.end()) continue;
    const Contact& o = *it->second;
    const double s = flip ? -1.0 : 1.0;
    bool equal = c.fn == o.fn && c.sliding == o.sliding;
    for (std::size_t q = 0; q < 3; ++q)
      equal = equal && c.ft[q] == s * o.ft[q] && c.shift[q] == (flip ? -o.shift[q] : o.shift[q]);
    matched += equal ? 1 : 0;
    swapped += flip ? 1 : 0;
    with_force += o.ft[0] != 0.0 ? 1 : 0;  // (a build clears fn: the next step sets it)
  }
  CHECK(matched == renumbered.neighbors.pairs.size());
  CHECK(swapped > 0);
  CHECK(with_force > 100);
}

namespace {
/// A step of `renumbered` against one of `original` (the same scene numbered otherwise): the
/// largest difference of a body's force, torque and position and of the stress from those of the
/// body at its place in `original`, over the scale of largest_difference; 1 where a body has none.
double motion_difference(Simulation renumbered, Simulation original) {
  const std::vector<long> from = same_place(renumbered, original);
  if (std::count(from.begin(), from.end(), -1L) != 0) return 1.0;
  original.step();
  renumbered.step();
  const double F = largest_contact_force(original), L = original.cell.length[0];
  const Bodies &R = renumbered.bodies, &O = original.bodies;
  double worst = 0.0;
  for (std::size_t k = 0; k < R.size(); ++k) {
    const auto i = static_cast<std::size_t>(from[k]);
    for (auto [x, y, scale] : {std::array{R.fx[k], O.fx[i], F},
                               {R.fy[k], O.fy[i], F},
                               {R.fz[k], O.fz[i], F},
                               {R.tx[k], O.tx[i], F * L},
                               {R.ty[k], O.ty[i], F * L},
                               {R.tz[k], O.tz[i], F * L},
                               {R.x[k], O.x[i], L},
                               {R.y[k], O.y[i], L},
                               {R.z[k], O.z[i], L}})
      worst = std::max(worst, std::abs(x - y) / scale);
  }
  const double V = original.cell.volume();
  for (std::size_t k = 0; k < 9; ++k)
    worst = std::max(worst, std::abs(renumbered.stress[k] - original.stress[k]) * V / (F * L));
  return worst;
}
}  // namespace

TEST_CASE("After a renumbering a step gives every body the motion it has numbered as built") {
  Simulation original = sheared_spheres();
  double worst = 0.0;
  for (int round = 0; round < 4; ++round) {  // four states of the sheared run, with history
    original.run(50);
    original.neighbors.build(original.cell, original.bodies, original.spheres);
    Simulation renumbered = original;
    renumbered.neighbors.renumber_bodies = true;
    renumbered.neighbors.build(renumbered.cell, renumbered.bodies, renumbered.spheres);
    REQUIRE(renumbered.neighbors.renumberings == 1);
    worst = std::max(worst, motion_difference(renumbered, original));
  }
  INFO("largest difference " << worst << " of the scale");
  CHECK(worst < 1e-12);
}

TEST_CASE("Splitting the list into shares numbers each share's ghosts first") {
  Simulation along = sheared_spheres();
  along.run(100);  // tangential forces and sliding contacts
  along.neighbors.renumber_bodies = true;
  along.neighbors.build(along.cell, along.bodies, along.spheres);
  const std::size_t nb = along.bodies.size(), np = along.neighbors.pairs.size();
  for (std::size_t threads : {2, 3}) {
    INFO(threads << " shares");
    Simulation split = along;
    split.neighbors.split_into_shares(split.bodies, split.spheres, threads);
    const NeighborList& NL = split.neighbors;
    const PairShares& sh = NL.shares;
    REQUIRE(sh.count() == threads);
    CHECK(NL.shares_revision == NL.revision);
    CHECK((sh.pair_at.front() == 0 && sh.pair_at.back() == np));
    CHECK((sh.rank_at.front() == 0 && sh.rank_at.back() == nb));
    std::size_t in_place = 0;
    for (std::size_t i = 0; i < nb; ++i) in_place += NL.body_rank[i] == i ? 1 : 0;
    CHECK(in_place == nb);  // body i has rank i
    // each share's pairs have their lower body among its ranks; the bodies of later shares they
    // reach are the first of those shares' ranks
    std::vector<char> reached(nb, 0);
    std::size_t outside = 0;
    for (std::size_t t = 0; t < threads; ++t) {
      CHECK(sh.pair_at[t + 1] - sh.pair_at[t] > np / threads / 2);
      for (std::size_t p = sh.pair_at[t]; p < sh.pair_at[t + 1]; ++p) {
        const Contact& c = NL.pairs[p];
        const std::uint32_t lo = std::min(c.a, c.b), hi = std::max(c.a, c.b);
        outside += (lo < sh.rank_at[t] || lo >= sh.rank_at[t + 1]) ? 1 : 0;
        if (hi >= sh.rank_at[t + 1]) reached[hi] = 1;
      }
    }
    CHECK(outside == 0);
    // the pairs in the order of their bodies' new ranks: the lower, then the higher
    auto ranks = [](const Contact& c) { return std::minmax(c.a, c.b); };
    CHECK(std::is_sorted(NL.pairs.begin(), NL.pairs.end(),
                         [&](const Contact& x, const Contact& y) { return ranks(x) < ranks(y); }));
    for (std::size_t t = 1; t < threads; ++t) {
      const auto first = reached.begin() + sh.rank_at[t], end = reached.begin() + sh.rank_at[t + 1];
      const auto ghosts = std::count(first, end, 1);
      INFO("share " << t << ": " << ghosts << " bodies reached from earlier shares");
      CHECK(ghosts > 0);
      CHECK(std::count(first, first + ghosts, 1) == ghosts);
    }
    // the renumbering moves every body with its contacts, and the rebuild criterion with them
    CHECK(motion_difference(split, along) < 1e-12);
    const std::vector<long> from = same_place(split, along);
    std::size_t moved = 0;
    for (std::size_t k = 0; k < nb; ++k) moved += from[k] != static_cast<long>(k) ? 1 : 0;
    CHECK(moved > 0);
    const double skin = NL.skin;
    for (const double push : {0.4 * skin, 0.6 * skin}) {
      Simulation a = along, b = split;
      const std::size_t k = sh.rank_at[1];  // the first ghost of share 1, moved
      a.bodies.x[static_cast<std::size_t>(from[k])] += push;
      b.bodies.x[k] += push;
      INFO("a body moved by " << push / skin << " skin");
      CHECK(a.neighbors.needs_rebuild(a.cell, a.bodies, a.spheres) == push > 0.5 * skin);
      CHECK(b.neighbors.needs_rebuild(b.cell, b.bodies, b.spheres) == push > 0.5 * skin);
    }
  }
}
