// The DEM step's OpenMP loops with the reference force loop: two threads step a gas of spheres and
// two-sphere clumps exactly as one thread does. Each loop writes one pair or one body per
// iteration (the pairs' forces, then the gather, the leapfrog and the clump offsets), so the
// bodies' and the contacts' state is bit-identical whatever the thread count; only the stress
// sums are reduced in another order. (The streamed loop sums per-thread force arrays, so it is
// bit-reproducible per thread count instead: test_streamed_forces.cpp.) The thread-sanitizer
// preset runs this test with two threads to check the loops for races. The neighbour search is
// parallel too: two threads find the list one thread finds.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/contact_law.hpp"
#include "gapstiff/dem/particles.hpp"
#include "gapstiff/dem/simulation.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace gapstiff::dem;

namespace {

/// 40 two-sphere clumps and 40 spheres at random, apart, with random velocities (up to 5 m/s) and
/// spins, in a periodic cell compressed at a constant strain rate; friction on (tangential
/// history).
Simulation clump_gas() {
  Simulation sim;
  const double r = 0.75e-3, L = 12e-3;
  sim.cell.length = {L, L, L};
  sim.local_damping = 0.05;
  sim.material.friction = 0.5;
  sim.neighbors.skin = 0.2 * r;
  sim.servo.strain_rate = {-0.5, -0.5, -0.5};
  sim.force_loop = ForceLoop::reference;
  enable_clumps(sim.bodies, sim.spheres);
  const ClumpShape pair = make_clump_shape({-0.5 * r, 0.5 * r}, {0, 0}, {0, 0}, {r, r}, 32);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, L), V(-5.0, 5.0);
  std::vector<std::array<double, 3>> centres;
  while (centres.size() < 80) {
    const std::array<double, 3> c{U(rng), U(rng), U(rng)};
    bool apart = true;
    for (const auto& o : centres) {
      double d2 = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        double d = c[k] - o[k];
        d -= std::round(d / L) * L;
        d2 += d * d;
      }
      apart = apart && d2 > 9.0 * r * r;  // clump extent 1.5 r from its centre
    }
    if (!apart) continue;
    const auto id =
        centres.size() % 2 == 0
            ? add_clump(sim.bodies, sim.spheres, Phase::coarse, pair, c[0], c[1], c[2], 2650)
            : add_sphere(sim.bodies, sim.spheres, Phase::fine, c[0], c[1], c[2], r, 2650);
    centres.push_back(c);
    sim.bodies.vx[id] = V(rng);
    sim.bodies.vy[id] = V(rng);
    sim.bodies.vz[id] = V(rng);
    sim.bodies.wx[id] = 2e3 * V(rng);
    sim.bodies.wy[id] = 2e3 * V(rng);
    sim.bodies.wz[id] = 2e3 * V(rng);
  }
  const double m = 1.0 / sim.bodies.inv_mass[1];
  const HertzMindlin hm(sim.material);
  sim.dt = hm.impact_duration(0.5 * m, 0.5 * r, 3.0) / 100.0;
  return sim;
}

/// Runs `steps` steps on `threads` OpenMP threads and returns the counted contacts that touched.
std::size_t run(Simulation& sim, int threads, int steps) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  std::size_t touching = 0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    for (const Contact& c : sim.neighbors.pairs) touching += c.delta > 0.0 ? 1 : 0;
  }
  return touching;
}

}  // namespace

TEST_CASE("Two OpenMP threads step spheres and clumps exactly as one thread does (reference loop)",
          "[threads]") {
#ifndef _OPENMP
  WARN("built without OpenMP: one thread only, nothing to compare");
  return;
#else
  const int saved = omp_get_max_threads();
  Simulation one = clump_gas();
  Simulation two = one;
  const std::size_t touching = run(one, 1, 3000);
  REQUIRE(run(two, 2, 3000) == touching);
  omp_set_num_threads(saved);
  CHECK(touching > 1000);  // contact-steps: the bodies collided, with friction and spin

  const Bodies& a = one.bodies;
  const Bodies& b = two.bodies;
  for (const auto member : {&Bodies::x, &Bodies::y, &Bodies::z, &Bodies::vx, &Bodies::vy,
                            &Bodies::vz, &Bodies::wx, &Bodies::wy, &Bodies::wz, &Bodies::qw,
                            &Bodies::qx, &Bodies::qy, &Bodies::qz, &Bodies::fx, &Bodies::tx}) {
    CHECK(a.*member == b.*member);  // bit for bit
  }
  CHECK(one.spheres.ox == two.spheres.ox);
  REQUIRE(one.neighbors.pairs.size() == two.neighbors.pairs.size());
  bool same_contacts = true;
  for (std::size_t p = 0; p < one.neighbors.pairs.size(); ++p) {
    const Contact& c = one.neighbors.pairs[p];
    const Contact& d = two.neighbors.pairs[p];
    same_contacts = same_contacts && c.key() == d.key() && c.delta == d.delta &&
                    c.ft[0] == d.ft[0] && c.ft[1] == d.ft[1] && c.ft[2] == d.ft[2];
  }
  CHECK(same_contacts);
  double scale = 0;
  for (const double s : one.stress) scale = std::max(scale, std::abs(s));
  for (std::size_t k = 0; k < 9; ++k) {
    CHECK(std::abs(one.stress[k] - two.stress[k]) <= 1e-12 * scale);
  }
#endif
}

TEST_CASE("Two OpenMP threads build the neighbour list one thread builds, and every pair in range",
          "[threads]") {
  // 6,000 spheres (the search runs on the threads from 4,096 on) in a cell of about 16 grid cells
  // per axis (the half stencil), overlaps allowed: only geometry matters here
  Simulation sim;
  const double L = 30e-3;
  sim.cell.length = {L, 1.05 * L, 0.95 * L};
  sim.neighbors.skin = 0.2e-3;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1), R(0.5e-3, 0.8e-3);
  for (int k = 0; k < 6000; ++k)
    add_sphere(sim.bodies, sim.spheres, Phase::fine, U(rng) * sim.cell.length[0],
               U(rng) * sim.cell.length[1], U(rng) * sim.cell.length[2], R(rng), 2650);
  Simulation two = sim;
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  omp_set_num_threads(2);
  two.neighbors.build(two.cell, two.bodies, two.spheres);
  omp_set_num_threads(saved);
#else
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  two.neighbors.build(two.cell, two.bodies, two.spheres);
#endif
  const auto& p1 = sim.neighbors.pairs;
  const auto& p2 = two.neighbors.pairs;
  REQUIRE(p1.size() == p2.size());
  for (std::size_t k = 0; k < p1.size(); ++k) {
    REQUIRE(p1[k].key() == p2[k].key());
    for (std::size_t q = 0; q < 3; ++q) REQUIRE(p1[k].shift[q] == p2[k].shift[q]);
  }
  // every pair within r_a + r_b + skin in its minimum image (the cell is over ten cut-offs wide)
  const auto& S = sim.spheres;
  const auto& B = sim.bodies;
  std::size_t in_range = 0;
  for (std::uint32_t a = 0; a < S.size(); ++a)
    for (std::uint32_t b = a + 1; b < S.size(); ++b) {
      double d2 = 0.0;
      const double d[3] = {B.x[b] - B.x[a], B.y[b] - B.y[a], B.z[b] - B.z[a]};
      for (std::size_t k = 0; k < 3; ++k) {
        const double m = d[k] - std::round(d[k] / sim.cell.length[k]) * sim.cell.length[k];
        d2 += m * m;
      }
      const double rc = S.radius[a] + S.radius[b] + sim.neighbors.skin;
      in_range += d2 < rc * rc ? 1 : 0;
    }
  CHECK(in_range > 5000);
  CHECK(p1.size() == in_range);
}
