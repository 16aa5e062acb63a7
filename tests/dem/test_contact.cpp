// Two-sphere physics of the kernel against closed forms (Hertz, Mindlin, Coulomb) and the
// periodic boundary, plus the robustness checks (critical step, NaN, blow-up).
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gapstiff/dem/measure.hpp"
#include "helpers.hpp"

using namespace dem_test;

TEST_CASE("Hertz normal force and stiffness of two spheres equal the closed form") {
  const double M = 10e9, nu = 0.15;
  const double E = 2.0 * M * (1.0 + nu);             // Young's modulus of the particles
  const double Estar = E / (2.0 * (1.0 - nu * nu));  // two identical materials
  for (double r2 : {0.75e-3, 3.0e-3}) {
    const double r1 = 0.75e-3, Rs = r1 * r2 / (r1 + r2);
    for (double delta : {1e-8, 1e-7, 2e-6}) {
      auto sim = two_spheres(r1, r2, delta);
      sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
      sim.compute_forces();
      const auto& c = sim.neighbors.pairs.at(0);
      const double F = 4.0 / 3.0 * Estar * std::sqrt(Rs) * std::pow(delta, 1.5);
      CHECK(c.delta == Approx(delta).epsilon(1e-6));
      CHECK(c.fn == Approx(F).epsilon(1e-6));
      // stiffness: central difference of the kernel's force
      const double h = 1e-4 * delta;
      auto fp = two_spheres(r1, r2, delta + h), fm = two_spheres(r1, r2, delta - h);
      for (auto* s : {&fp, &fm}) {
        s->neighbors.build(s->cell, s->bodies, s->spheres);
        s->compute_forces();
      }
      const double k = (fp.neighbors.pairs[0].fn - fm.neighbors.pairs[0].fn) / (2 * h);
      CHECK(k == Approx(2.0 * Estar * std::sqrt(Rs * delta)).epsilon(1e-5));
      CHECK(sim.max_kn == Approx(2.0 * Estar * std::sqrt(Rs * delta)).epsilon(1e-9));
      CHECK(sim.max_kt == Approx(4.0 * M * std::sqrt(Rs * delta) / (2.0 - nu)).epsilon(1e-9));
      // equal and opposite forces on the two bodies
      sim.gather();
      CHECK(sim.bodies.fx[0] == Approx(-F).epsilon(1e-6));
      CHECK(sim.bodies.fx[1] == Approx(F).epsilon(1e-6));
    }
  }
}

TEST_CASE("Head-on impact: contact duration within 1% of Hertz theory and energy conserved") {
  const double r1 = 0.75e-3, r2 = 3.0e-3, v = 0.05;
  auto sim = two_spheres(r1, r2, -1e-6);
  const double m1 = 1.0 / sim.bodies.inv_mass[0], m2 = 1.0 / sim.bodies.inv_mass[1];
  const double ms = m1 * m2 / (m1 + m2), Rs = r1 * r2 / (r1 + r2);
  const HertzMindlin hm(sim.material);
  const double tc = hm.impact_duration(ms, Rs, v);
  sim.dt = tc / 4000.0;
  sim.bodies.vx[0] = v * m2 / (m1 + m2);
  sim.bodies.vx[1] = -v * m1 / (m1 + m2);
  const double E0 = sim.kinetic_energy();
  double t_in = -1, t_out = -1, emax_err = 0;
  double prev_delta = -1;
  for (int k = 0; k < 200000 && t_out < 0; ++k) {
    sim.step();
    const double d = sim.neighbors.pairs[0].delta;
    const double t = sim.time - sim.dt;  // forces evaluated at the start of the step
    if (prev_delta <= 0 && d > 0) t_in = t - sim.dt * d / (d - prev_delta);
    if (prev_delta > 0 && d <= 0) t_out = t - sim.dt * d / (d - prev_delta);
    if (d > 0) {
      const double e = sim.kinetic_energy() + sim.elastic_energy();
      emax_err = std::max(emax_err, std::abs(e - E0) / E0);
    }
    prev_delta = d;
  }
  REQUIRE(t_in > 0);
  REQUIRE(t_out > 0);
  CHECK((t_out - t_in) == Approx(tc).epsilon(0.01));
  CHECK(sim.kinetic_energy() == Approx(E0).epsilon(1e-3));  // elastic: all energy returned
  CHECK(emax_err < 5e-3);  // leapfrog half-step velocities: O(dt) phase error in KE
}

TEST_CASE("Energy is conserved without damping in a frictionless periodic gas") {
  Simulation sim;
  const double r = 0.75e-3, L = 10e-3;
  sim.cell.length = {L, L, L};
  sim.local_damping = 0.0;
  sim.material.friction = 0.0;
  sim.neighbors.skin = 0.2 * r;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, L), V(-1.0, 1.0);
  while (sim.bodies.size() < 60) {
    const double x = U(rng), y = U(rng), z = U(rng);
    bool ok = true;
    for (std::size_t j = 0; j < sim.bodies.size() && ok; ++j) {
      double d2 = 0;
      for (auto [a, b] :
           {std::pair{x, sim.bodies.x[j]}, {y, sim.bodies.y[j]}, {z, sim.bodies.z[j]}}) {
        double d = a - b;
        d -= std::round(d / L) * L;
        d2 += d * d;
      }
      ok = d2 > 4.4 * r * r;
    }
    if (!ok) continue;
    const auto id = add_sphere(sim.bodies, sim.spheres, Phase::fine, x, y, z, r, 2650);
    sim.bodies.vx[id] = V(rng);
    sim.bodies.vy[id] = V(rng);
    sim.bodies.vz[id] = V(rng);
  }
  const double m = 1.0 / sim.bodies.inv_mass[0];
  const HertzMindlin hm(sim.material);
  const double tc = hm.impact_duration(0.5 * m, 0.5 * r, 3.0);
  sim.dt = tc / 100.0;
  sim.step();
  const double E0 = sim.kinetic_energy() + sim.elastic_energy();
  std::size_t collisions = 0;
  std::vector<char> touching;
  double worst = 0;
  for (int k = 0; k < 40000; ++k) {
    sim.step();
    touching.resize(sim.neighbors.pairs.size(), 0);
    for (std::size_t p = 0; p < sim.neighbors.pairs.size(); ++p) {
      const bool t = sim.neighbors.pairs[p].delta > 0;
      collisions += (t && !touching[p]);
      touching[p] = t;
    }
    if (k % 50 == 0)
      worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.elastic_energy() - E0) / E0);
  }
  CHECK(collisions > 30);  // collisions happened (list rebuilds may recount a few)
  CHECK(worst < 2e-3);
}

TEST_CASE("Tangential spring is kt du_t and rotates with the contact and is capped at mu Fn") {
  const double r = 0.75e-3, delta = 1e-6;
  auto sim = two_spheres(r, r, delta);
  sim.material.friction = 0.3;
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  const HertzMindlin hm(sim.material);
  const double Rs = 0.5 * r, kt = hm.tangential_stiffness(Rs, delta),
               Fn = hm.normal_force(Rs, delta);
  // move sphere 1 tangentially (y) at speed v; the spring force on sphere 0 is +kt u
  const double v = 2e-2;
  sim.dt = 1e-9;
  sim.bodies.vy[1] = v;
  double u = 0;
  bool slid = false;
  for (int k = 0; k < 200000 && !slid; ++k) {
    sim.compute_forces();
    u += v * sim.dt;
    const auto& c = sim.neighbors.pairs[0];
    if (!c.sliding) {
      REQUIRE(c.ft[1] == Approx(kt * u).epsilon(1e-9));
    } else {
      slid = true;
      CHECK(std::hypot(c.ft[0], c.ft[1], c.ft[2]) == Approx(0.3 * c.fn).epsilon(1e-12));
      CHECK(kt * u >= 0.3 * Fn * (1 - 1e-6));
      CHECK(kt * (u - v * sim.dt) <= 0.3 * Fn * (1 + 1e-6));
    }
    sim.bodies.y[1] += v * sim.dt * 1e-6;  // tiny real displacement (keeps geometry ~fixed)
  }
  REQUIRE(slid);
  // rigid rotation of the pair: the tangential force keeps its magnitude, stays tangent
  auto s2 = two_spheres(r, r, delta);
  s2.neighbors.build(s2.cell, s2.bodies, s2.spheres);
  s2.dt = 1e-9;
  s2.bodies.vy[1] = v;
  for (int k = 0; k < 1000; ++k) s2.compute_forces();
  const auto c0 = s2.neighbors.pairs[0];
  const double F0 = std::hypot(c0.ft[0], c0.ft[1], c0.ft[2]);
  s2.bodies.vy[1] = 0;
  const double th = 0.3;  // rotate body 1 about body 0 by 0.3 rad in the x-y plane
  const double d = 2 * r - delta;
  s2.bodies.x[1] = s2.bodies.x[0] + d * std::cos(th);
  s2.bodies.y[1] = s2.bodies.y[0] + d * std::sin(th);
  s2.compute_forces();
  const auto& c1 = s2.neighbors.pairs[0];
  CHECK(std::hypot(c1.ft[0], c1.ft[1], c1.ft[2]) == Approx(F0).epsilon(1e-12));
  CHECK(std::abs(c1.ft[0] * c1.n[0] + c1.ft[1] * c1.n[1] + c1.ft[2] * c1.n[2]) < 1e-12 * F0);
}

TEST_CASE("A contact across the periodic boundary equals the same contact inside the cell") {
  const double r1 = 0.75e-3, r2 = 3e-3, delta = 1e-6, L = 0.02;
  auto inside = two_spheres(r1, r2, delta, 0.008, L);
  auto across = two_spheres(r1, r2, delta, L - 0.4 * r1, L);  // sphere 1 beyond x = L
  for (auto* s : {&inside, &across}) {
    s->material.friction = 0.3;
    s->dt = 1e-8;
    s->bodies.vy[1] = 1e-3;
    s->bodies.vz[0] = -2e-3;
    s->bodies.wz[1] = 3.0;
    s->servo.strain_rate = {1e-2, -2e-2, 0};
    for (int k = 0; k < 300; ++k) s->step();
  }
  const auto &a = inside.neighbors.pairs.at(0), &b = across.neighbors.pairs.at(0);
  REQUIRE(a.delta > 0);
  CHECK(b.delta == Approx(a.delta).epsilon(1e-9));
  CHECK(b.fn == Approx(a.fn).epsilon(1e-9));
  for (int k = 0; k < 3; ++k) {
    CHECK(b.ft[k] == Approx(a.ft[k]).epsilon(1e-7).margin(1e-12 * a.fn));
    CHECK(b.n[k] == Approx(a.n[k]).margin(1e-9));
  }
  for (int k = 0; k < 9; ++k)
    CHECK(across.stress[k] ==
          Approx(inside.stress[k]).epsilon(1e-6).margin(1e-9 * std::abs(inside.stress[0])));
  CHECK(across.bodies.tz[0] == Approx(inside.bodies.tz[0]).epsilon(1e-7));
}

TEST_CASE("A time step above the critical one is refused with the numbers") {
  auto sim = two_spheres(0.75e-3, 0.75e-3, 1e-6);
  const HertzMindlin hm(sim.material);
  const double kn = hm.normal_stiffness(0.375e-3, 1e-6),
               kt = hm.tangential_stiffness(0.375e-3, 1e-6);
  const double tc = critical_time_step(sim.min_mass(), kn, kt);
  sim.dt = 1.01 * tc;
  CHECK_THROWS_AS(sim.check_time_step(kn, kt, "test"), gapstiff::run_error);
  try {
    sim.check_time_step(kn, kt, "test");
  } catch (const gapstiff::run_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("critical step") && Catch::Contains("kn ="));
  }
  sim.dt = 0.99 * tc;
  CHECK_NOTHROW(sim.check_time_step(kn, kt, "test"));
  // and during a run: the stiffest contact is checked
  sim.dt = 3.0 * tc;
  sim.step_count = 0;
  CHECK_THROWS_AS(sim.step(), gapstiff::run_error);
}

TEST_CASE("A NaN or a blow-up stops the run naming the step and the body and the cause") {
  auto sim = two_spheres(0.75e-3, 0.75e-3, -1e-5);
  sim.dt = 1e-8;
  sim.run(3);
  sim.bodies.vy[1] = std::nan("");
  try {
    sim.step();
    FAIL("no error");
  } catch (const gapstiff::run_error& e) {
    CHECK_THAT(e.what(),
               Catch::Contains("step 3") && Catch::Contains("body 1") && Catch::Contains("NaN"));
  }
  auto s2 = two_spheres(0.75e-3, 0.75e-3, -1e-5);
  s2.dt = 1e-8;
  s2.bodies.vx[0] = 1e4;  // would cross 5 % of the radius in one step
  try {
    s2.step();
    FAIL("no error");
  } catch (const gapstiff::run_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("body 0") && Catch::Contains("blow-up"));
  }
}

TEST_CASE(
    "An overlap above the overlap limit stops the run, and the speed cap clamps speed and spin") {
  // half a fine's radius of overlap: 5 times the kernel's limit
  const double r1 = 0.75e-3, r2 = 3e-3, delta = 0.5 * r1;
  auto sim = two_spheres(r1, r2, delta);
  sim.dt = 1e-9;
  try {
    sim.step();
    FAIL("no error");
  } catch (const gapstiff::run_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("overlap 0.5") && Catch::Contains("exceeds 0.1"));
  }
  // the same step with the limit raised: the contact force (about 1.6e5 N on 4.7e-6 kg) would
  // give the fine 0.03 m/s in one step of 1e-9 s; the cap holds it at 1e-3 m/s along the normal
  auto capped = two_spheres(r1, r2, delta);
  capped.dt = 1e-9;
  capped.overlap_limit = 0.6;
  capped.speed_cap = 1e-3;
  capped.bodies.wy[0] = 1e3;  // a spin above the cap's 1e-3 / 0.75e-3 rad/s
  capped.step();
  const auto& B = capped.bodies;
  const double v0 = std::sqrt(B.vx[0] * B.vx[0] + B.vy[0] * B.vy[0] + B.vz[0] * B.vz[0]);
  CHECK(v0 == Approx(1e-3).epsilon(1e-12));
  CHECK(B.vx[0] < -0.999e-3);  // pushed away from the coarse sphere (the spin adds a little vz)
  CHECK(std::abs(B.vx[1]) <= 1e-3);
  CHECK(B.vx[1] > 0.0);
  const double w0 = std::sqrt(B.wx[0] * B.wx[0] + B.wy[0] * B.wy[0] + B.wz[0] * B.wz[0]);
  CHECK(w0 == Approx(1e-3 / r1).epsilon(1e-12));
  CHECK(capped.max_overlap == Approx(0.5).epsilon(1e-12));
}

TEST_CASE(
    "Contact geometry for a static probe: branch, arms and stiffnesses of a periodic contact") {
  const double r1 = 0.75e-3, r2 = 3e-3, delta = 1e-6, L = 0.02;
  auto sim = two_spheres(r1, r2, delta, L - 0.4 * r1, L);
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  sim.compute_forces();
  const auto g = contact_geometry(sim, sim.neighbors.pairs.at(0));
  const HertzMindlin hm(sim.material);
  const double Rs = r1 * r2 / (r1 + r2);
  CHECK(g.branch[0] == Approx(r1 + r2 - delta).epsilon(1e-9));  // through the boundary
  CHECK(std::abs(g.branch[1]) + std::abs(g.branch[2]) < 1e-15);
  CHECK(g.arm_a[0] - g.arm_b[0] == Approx(g.branch[0]).epsilon(1e-12));
  CHECK(g.kn == Approx(hm.normal_stiffness(Rs, delta)).epsilon(1e-6));
  CHECK(g.kt == Approx(hm.tangential_stiffness(Rs, delta)).epsilon(1e-6));
  CHECK(g.fn == Approx(hm.normal_force(Rs, delta)).epsilon(1e-6));
}

TEST_CASE("Invalid materials are refused with the quantity, its value and the allowed range") {
  auto message = [](const Material& m) {
    try {
      m.validate();
    } catch (const gapstiff::input_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  Material m;
  CHECK(message(m) == "accepted");
  m.shear_modulus = -1.0;
  CHECK(message(m).find("shear modulus M must be > 0, got -1") != std::string::npos);
  m = Material{};
  m.poisson = 0.5;
  CHECK(message(m).find("Poisson ratio must be in (-1, 0.5), got 0.5") != std::string::npos);
  m = Material{};
  m.density = 0.0;
  CHECK(message(m).find("density must be > 0, got 0") != std::string::npos);
  m = Material{};
  m.friction = std::nan("");
  CHECK(message(m).find("friction must be >= 0, got nan") != std::string::npos);
}
