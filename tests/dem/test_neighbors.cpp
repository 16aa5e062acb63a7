// The cell-list + Verlet neighbour list against brute force over all periodic images.
#include <catch2/catch.hpp>
#include <map>
#include <random>

#include "helpers.hpp"

using namespace dem_test;

namespace {
// all pairs (a<b, different bodies) with |d + s L| < r_a + r_b + skin for some image s in
// {-1,0,1}^3
std::map<std::uint64_t, std::array<int, 3>> brute_force(const Simulation& sim) {
  std::map<std::uint64_t, std::array<int, 3>> out;
  const auto& L = sim.cell.length;
  const auto ns = static_cast<std::uint32_t>(sim.spheres.size());
  for (std::uint32_t a = 0; a < ns; ++a)
    for (std::uint32_t b = a + 1; b < ns; ++b) {
      if (sim.spheres.body[a] == sim.spheres.body[b]) continue;
      const auto pa = sphere_position(sim.bodies, sim.spheres, a),
                 pb = sphere_position(sim.bodies, sim.spheres, b);
      const double rc = sim.spheres.radius[a] + sim.spheres.radius[b] + sim.neighbors.skin;
      for (int sx = -2; sx <= 2; ++sx)
        for (int sy = -2; sy <= 2; ++sy)
          for (int sz = -2; sz <= 2; ++sz) {
            const double dx = pb[0] + sx * L[0] - pa[0], dy = pb[1] + sy * L[1] - pa[1],
                         dz = pb[2] + sz * L[2] - pa[2];
            if (dx * dx + dy * dy + dz * dz < rc * rc) {
              REQUIRE(out.count((std::uint64_t(a) << 32) | b) == 0);  // one image only
              out[(std::uint64_t(a) << 32) | b] = {sx, sy, sz};
            }
          }
    }
  return out;
}
}  // namespace

TEST_CASE("Neighbour list equals brute force on random packings with periodic images") {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    Simulation sim;
    // even trials: a few large spheres (wide stencil, brute force) in a larger cell; odd trials:
    // small cells with only 2 or 3 grid cells per axis (stencil wrap-around paths)
    const bool large = trial % 2 == 0;
    const double L0 = large ? 9e-3 + 1e-3 * trial : 3.8e-3 + 0.4e-3 * trial;
    sim.cell.length = {L0, 1.1 * L0, large ? 1.3 * L0 : 0.95 * L0};
    sim.neighbors.skin = 0.2e-3;
    std::uniform_real_distribution<double> U(0, 1), R(0.4e-3, 0.8e-3);
    const int n = large ? 150 + 40 * trial : 20 + 5 * trial;
    for (int k = 0; k < n; ++k)  // overlaps allowed: only geometry matters here
      add_sphere(sim.bodies, sim.spheres, Phase::fine, U(rng) * sim.cell.length[0],
                 U(rng) * sim.cell.length[1], U(rng) * sim.cell.length[2], R(rng), 2650);
    for (int k = 0; large && k < 1 + trial % 3; ++k)
      add_sphere(sim.bodies, sim.spheres, Phase::coarse, U(rng) * sim.cell.length[0],
                 U(rng) * sim.cell.length[1], U(rng) * sim.cell.length[2], 2.0e-3, 2650);
    // bodies outside the cell (not yet wrapped), as between rebuilds
    sim.bodies.x[0] += 1.3 * sim.cell.length[0];
    sim.bodies.y[1] -= 0.7 * sim.cell.length[1];
    sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
    const auto ref = brute_force(sim);
    REQUIRE(sim.neighbors.pairs.size() == ref.size());
    for (const auto& c : sim.neighbors.pairs) {
      const auto it = ref.find(c.key());
      REQUIRE(it != ref.end());
      CHECK(it->second[0] == c.shift[0]);
      CHECK(it->second[1] == c.shift[1]);
      CHECK(it->second[2] == c.shift[2]);
    }
    // the body incidence lists hold each pair exactly twice, once per side
    sim.neighbors.index_by_body(sim.spheres, sim.bodies.size());
    std::size_t entries = 0;
    for (std::size_t i = 0; i < sim.bodies.size(); ++i)
      for (auto e = sim.neighbors.body_offset[i]; e < sim.neighbors.body_offset[i + 1]; ++e) {
        const auto& c = sim.neighbors.pairs[sim.neighbors.body_entries[e] >> 1];
        const auto s = (sim.neighbors.body_entries[e] & 1u) ? c.b : c.a;
        CHECK(sim.spheres.body[s] == i);
        ++entries;
      }
    CHECK(entries == 2 * ref.size());
  }
}

TEST_CASE("Contact state survives list rebuilds and the skin criterion catches approaching pairs") {
  auto sim = two_spheres(0.75e-3, 0.75e-3, 1e-6);
  sim.material.friction = 0.3;
  sim.bodies.vy[1] = 1e-3;
  sim.run(10);
  REQUIRE(sim.neighbors.pairs[0].ft[1] != 0.0);
  Simulation rebuilt = sim;
  rebuilt.neighbors.dirty = true;  // same state, but the list is rebuilt before the next step
  const auto builds = rebuilt.neighbors.builds;
  sim.step();
  rebuilt.step();
  CHECK(rebuilt.neighbors.builds == builds + 1);
  for (int k = 0; k < 3; ++k)
    CHECK(rebuilt.neighbors.pairs[0].ft[k] == sim.neighbors.pairs[0].ft[k]);
  // a third sphere coming from outside the list range enters the list before it touches
  Simulation s3 = two_spheres(0.75e-3, 0.75e-3, -0.5e-3);
  add_sphere(s3.bodies, s3.spheres, Phase::fine, s3.bodies.x[0], s3.bodies.y[0] + 3e-3, 0.05,
             0.75e-3, 2650);
  s3.bodies.vy[2] = -2.0;
  s3.dt = 1e-7;
  bool touched = false;
  for (int k = 0; k < 20000 && !touched; ++k) {
    s3.step();
    for (const auto& c : s3.neighbors.pairs) touched |= (c.delta > 0 && (c.a == 2 || c.b == 2));
  }
  CHECK(touched);
}

#include <cstdio>
#include <filesystem>

#include "gapstiff/dem/checkpoint.hpp"

TEST_CASE("A checkpointed run resumes exactly where it stopped") {
  auto sim = two_spheres(0.75e-3, 3e-3, 1e-6);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, 0.045, 0.0505, 0.05, 0.75e-3, 2650);
  sim.material.friction = 0.3;
  sim.local_damping = 0.7;
  sim.bodies.vy[1] = 1e-3;
  sim.servo.isotropic(1e3);
  sim.run(50);
  const std::string path =
      (std::filesystem::temp_directory_path() / "gapstiff-dem-ckpt-test.bin").string();
  save_checkpoint(sim, path);
  Simulation resumed = load_checkpoint(path);
  std::remove(path.c_str());
  sim.neighbors.dirty = true;  // the loaded run rebuilds its list first: do the same
  sim.run(100);
  resumed.run(100);
  CHECK(resumed.step_count == sim.step_count);
  for (std::size_t i = 0; i < sim.bodies.size(); ++i) {
    CHECK(resumed.bodies.x[i] == sim.bodies.x[i]);
    CHECK(resumed.bodies.vy[i] == sim.bodies.vy[i]);
  }
  for (int k = 0; k < 9; ++k) CHECK(resumed.stress[k] == sim.stress[k]);
  CHECK(resumed.cell.length == sim.cell.length);
  CHECK_THROWS(load_checkpoint(path));  // gone: a clear error, not garbage
}

TEST_CASE("A rebuild writes the list into the memory it holds where the pairs fit") {
  // fresh memory costs a page fault per page on first touch: a list copied with its scene (whose
  // memory holds exactly its pairs) and rebuilt at the same positions keeps its storage
  std::mt19937_64 rng(5);
  Simulation sim;
  sim.cell.length = {8e-3, 8e-3, 8e-3};
  sim.neighbors.skin = 0.2e-3;
  std::uniform_real_distribution<double> U(0, 1), R(0.4e-3, 0.6e-3);
  for (int k = 0; k < 600; ++k)
    add_sphere(sim.bodies, sim.spheres, Phase::fine, U(rng) * 8e-3, U(rng) * 8e-3, U(rng) * 8e-3,
               R(rng), 2650);
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  const std::size_t np = sim.neighbors.pairs.size();
  REQUIRE(np > 1000);
  Simulation copy = sim;
  REQUIRE(copy.neighbors.pairs.capacity() == np);
  const Contact* held = copy.neighbors.pairs.data();
  copy.neighbors.build(copy.cell, copy.bodies, copy.spheres);
  CHECK(copy.neighbors.pairs.size() == np);
  CHECK(copy.neighbors.pairs.data() == held);
  // a list that grows gets room for 1/8 more pairs than it holds: growing a little again keeps it
  const std::size_t held_before = sim.neighbors.pairs.capacity();
  for (auto& r : sim.spheres.radius) r *= 1.2;
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  const std::size_t grown = sim.neighbors.pairs.size();
  REQUIRE(grown > held_before);
  CHECK(sim.neighbors.pairs.capacity() >= grown + grown / 8);
  const Contact* room = sim.neighbors.pairs.data();
  for (std::size_t k = 40; k < 45; ++k) sim.spheres.radius[k] *= 1.15;
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  CHECK(sim.neighbors.pairs.size() > grown);
  CHECK(sim.neighbors.pairs.data() == room);
}
