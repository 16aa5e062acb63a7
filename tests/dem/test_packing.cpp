// Packings through the paper's protocol: frozen-contact affine stiffness, G ~ p^n, sliding,
// coordination, linearity of the probe, and the Series-1 trend (G rises with phi_a).
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/dynamic_probe.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/dem/static_probe.hpp"

using namespace gapstiff::dem;

namespace {
ProtocolSettings quick_settings() {
  ProtocolSettings ps;
  ps.max_equilibration_steps = 200000;
  return ps;
}
/// One stress state with the dynamic probe (the paper's measurement).
StateResult probed_state(Simulation& spec, double s3, const ProtocolSettings& ps) {
  return probe_state(spec, s3, 0.05, ps, ProbeSettings{ProbeKind::dynamic_only, {}});
}
const FinesSpecimen& fines500() {
  static const FinesSpecimen f = prepare_fines(500, 0.05, quick_settings(), 7);
  return f;
}
/// 1,000 fines: a cell wide enough for aggregates of 6 mm.
const FinesSpecimen& fines1000() {
  static const FinesSpecimen f = prepare_fines(1000, 0.05, quick_settings(), 3);
  return f;
}
}  // namespace

TEST_CASE("Fines preparation reaches equilibrium at 10 kPa and phase stresses add up exactly") {
  const auto& f = fines500();
  REQUIRE(f.equilibrium.converged);
  const auto s = measure_state(f.sim, 10e3);
  CHECK(s.p == Approx(10e3).epsilon(5e-3));
  CHECK(s.e > 0.55);
  CHECK(s.e < 0.75);
  CHECK(s.phase_identity_error < 1e-12);
  CHECK(s.contacts.cn_total > 4.0);
  CHECK(s.contacts.cn_total < 7.0);
}

TEST_CASE(
    "Affine strain with frozen contacts gives the stress increment the contact stiffnesses "
    "predict") {
  Simulation sim = fines500().sim;
  const HertzMindlin hm(sim.material);
  sim.material.friction = 1e9;  // no sliding: the elastic increment only
  for (auto* v : {&sim.bodies.vx, &sim.bodies.vy, &sim.bodies.vz, &sim.bodies.wx, &sim.bodies.wy,
                  &sim.bodies.wz})
    std::fill(v->begin(), v->end(), 0.0);
  sim.cell.strain_rate = {0, 0, 0};
  sim.neighbors.dirty = true;
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  sim.compute_forces();
  const auto s0 = sim.stress;
  const double V0 = sim.cell.volume();
  const std::array<double, 3> eps{2e-9, -1e-9, -3e-9};
  // prediction from the contact list: dsigma_ij = -(1/V) sum (df_i D_j + f_i dD_j) - sigma_ij dV/V
  std::array<double, 9> pred{};
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0) continue;
    const double ra = sim.spheres.radius[c.a], rb = sim.spheres.radius[c.b],
                 Rs = ra * rb / (ra + rb);
    const std::uint32_t i = sim.spheres.body[c.a], j = sim.spheres.body[c.b];
    const double D[3] = {sim.bodies.x[j] + c.shift[0] * sim.cell.length[0] - sim.bodies.x[i],
                         sim.bodies.y[j] + c.shift[1] * sim.cell.length[1] - sim.bodies.y[i],
                         sim.bodies.z[j] + c.shift[2] * sim.cell.length[2] - sim.bodies.z[i]};
    const double dist = std::sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2]);
    double du[3], un = 0, dn[3], dnft = 0;
    for (int k = 0; k < 3; ++k) {
      du[k] = eps[k] * D[k];
      un += c.n[k] * du[k];
    }
    for (int k = 0; k < 3; ++k) {
      dn[k] = (du[k] - un * c.n[k]) / dist;
      dnft += dn[k] * c.ft[k];
    }
    const double kn = hm.normal_stiffness(Rs, c.delta), kt = hm.tangential_stiffness(Rs, c.delta);
    for (int r = 0; r < 3; ++r) {
      const double f = -c.fn * c.n[r] + c.ft[r];
      const double df =
          kn * un * c.n[r] - c.fn * dn[r] + kt * (du[r] - un * c.n[r]) - c.n[r] * dnft;
      for (int q = 0; q < 3; ++q) pred[3 * r + q] -= (df * D[q] + f * du[q]) / V0;
    }
  }
  const double dV = (eps[0] + eps[1] + eps[2]);
  for (int k = 0; k < 9; ++k) pred[k] -= s0[k] * dV;
  // the kernel: one step of affine deformation with every body frozen in the affine field
  sim.dt = 1e-7;
  for (int k = 0; k < 3; ++k) sim.cell.strain_rate[k] = eps[k] / sim.dt;
  sim.compute_forces();  // tangential increment from the affine relative motion
  for (std::size_t i = 0; i < sim.bodies.size(); ++i) {
    sim.bodies.x[i] *= 1 + eps[0];
    sim.bodies.y[i] *= 1 + eps[1];
    sim.bodies.z[i] *= 1 + eps[2];
  }
  sim.cell.advance(sim.dt);
  sim.cell.strain_rate = {0, 0, 0};
  sim.compute_forces();  // new geometry, normals, rotated tangential forces
  const double scale = std::abs(pred[8]);
  REQUIRE(scale > 0);
  for (int k = 0; k < 9; ++k)
    CHECK((sim.stress[k] - s0[k]) == Approx(pred[k]).epsilon(1e-3).margin(1e-3 * scale));
  // the affine axial modulus is the frozen-contact stiffness: much larger than the stress
  CHECK(std::abs(pred[8] / eps[2]) > 100 * 10e3);
}

TEST_CASE(
    "Fines at 50 100 200 kPa: G ~ p^n with n in 0.30-0.45 and sliding under 2% and physical "
    "coordination") {
  // The sliding bound is set by the ensemble: twelve preparations of these 500 fines (seeds 7 to
  // 12, each with both force loops) ended the probe with 0.0-1.59 % of the contacts sliding.
  const ProtocolSettings ps = quick_settings();
  Simulation spec = fines500().sim;
  std::vector<double> G, p;
  for (double s3 : {50e3, 100e3, 200e3}) {
    const auto r = probed_state(spec, s3, ps);
    REQUIRE(r.dynamic_result);
    const DynamicProbeResult& probe = *r.dynamic_result;
    CHECK(r.sigma3 == Approx(s3).epsilon(5e-3));
    CHECK(probe.curve.back().eps_a == Approx(1e-5).epsilon(1e-3));
    CHECK(probe.end.sliding_percent < 2.0);
    CHECK(r.contacts.cn_total > 4.0);
    CHECK(r.contacts.cn_total < 7.0);
    CHECK(r.contacts.cn_ff == Approx(r.contacts.cn_total));
    CHECK(r.phase_identity_error < 1e-12);
    CHECK(probe.G > 20e6);
    CHECK(probe.G < 400e6);
    CHECK(r.G() == probe.G);
    G.push_back(probe.G);
    p.push_back(r.sigma3);
  }
  // least-squares slope of ln G against ln p
  double mx = 0, my = 0;
  for (int k = 0; k < 3; ++k) {
    mx += std::log(p[k]) / 3;
    my += std::log(G[k]) / 3;
  }
  double sxy = 0, sxx = 0;
  for (int k = 0; k < 3; ++k) {
    sxy += (std::log(p[k]) - mx) * (std::log(G[k]) - my);
    sxx += std::pow(std::log(p[k]) - mx, 2);
  }
  const double n = sxy / sxx;
  INFO("n = " << n << ", G = " << G[0] << ", " << G[1] << ", " << G[2]);
  CHECK(n > 0.30);
  CHECK(n < 0.45);
}

TEST_CASE("From one state both force loops give the same e and probed G, and the same n") {
  // over a whole preparation their round-off grows into another jammed state; from one state the
  // probe's G agrees to 0.03 % and n to 2e-4 (measured), asserted at 0.2 % and 0.005
  const ProtocolSettings ps = quick_settings();
  std::array<std::vector<double>, 2> G, e;
  std::array<double, 2> n{};
  for (const ForceLoop loop : {ForceLoop::reference, ForceLoop::streamed}) {
    const std::size_t l = loop == ForceLoop::reference ? 0 : 1;
    Simulation spec = fines500().sim;
    spec.force_loop = loop;
    std::vector<double> lg, lp;
    for (double s3 : {50e3, 100e3, 200e3}) {
      const auto r = probed_state(spec, s3, ps);
      REQUIRE(r.dynamic_result);
      G[l].push_back(r.G());
      e[l].push_back(r.e);
      lg.push_back(std::log(r.G()));
      lp.push_back(std::log(s3));
    }
    const double mx = (lp[0] + lp[1] + lp[2]) / 3, my = (lg[0] + lg[1] + lg[2]) / 3;
    double sxy = 0, sxx = 0;
    for (int k = 0; k < 3; ++k) {
      sxy += (lp[k] - mx) * (lg[k] - my);
      sxx += (lp[k] - mx) * (lp[k] - mx);
    }
    n[l] = sxy / sxx;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("state " << k << ": reference G " << G[0][k] << ", streamed G " << G[1][k]);
    CHECK(std::abs(G[1][k] / G[0][k] - 1.0) < 2e-3);
    CHECK(e[1][k] == Approx(e[0][k]).epsilon(1e-4));
  }
  INFO("n: reference " << n[0] << ", streamed " << n[1]);
  CHECK(std::abs(n[1] - n[0]) < 5e-3);
}

TEST_CASE("Halving the probe strain changes G by under 2% (linear range)") {
  const ProtocolSettings ps = quick_settings();
  Simulation spec = fines500().sim;
  set_stage_time_step(spec, ps, 100e3);
  equilibrate_isotropic(spec, 100e3, 0.05, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
  equilibrate_isotropic(spec, 100e3, 0.3, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
  Simulation a = spec, b = spec;
  const auto full = dynamic_probe(a, 100e3, 1e-5, 4000, 20, ps);
  const auto half = dynamic_probe(b, 100e3, 0.5e-5, 4000, 20, ps);
  INFO("G(1e-5) = " << full.G << ", G(5e-6) = " << half.G);
  CHECK(std::abs(half.G - full.G) < 0.02 * full.G);
}

TEST_CASE("Series-1 mixture: G rises with phi_a for the dense matrix") {
  ProtocolSettings ps = quick_settings();
  const FinesSpecimen& f = fines1000();
  REQUIRE(f.equilibrium.converged);
  Simulation fines = f.sim, mix = f.sim;
  // about Table 1's psi_a = 28.9 % (101 aggregates per 20,000 fines -> 5 per 1,000)
  const auto centres = place_aggregates(5, mix.cell, ps, 5);
  insert_aggregates(mix, centres, 0.05, ps);
  equilibrate_isotropic(mix, ps.preparation_stress, 0.05, ps, ps.unbalanced_tolerance,
                        ps.max_equilibration_steps);
  const auto rf = probed_state(fines, 100e3, ps);
  const auto rm = probed_state(mix, 100e3, ps);
  INFO("fines: G = " << rf.G() << " e = " << rf.e << "; mixture: G = " << rm.G() << " e = " << rm.e
                     << " phi_a = " << rm.phi_a);
  CHECK(rm.volumes.n_coarse == 5);
  CHECK(rm.phi_a > 0.12);
  CHECK(rm.phi_a < 0.25);
  CHECK(rm.e < rf.e);
  CHECK(rm.e_m > rm.e);
  CHECK(rm.phase_identity_error < 1e-12);
  CHECK(rm.G() > rf.G());
}

TEST_CASE("The paper's insertion relieves a fine's radius of overlap at the capped speed") {
  // a fine overlapping a coarse sphere by 0.9 of its radius, on a fixed cell
  ProtocolSettings ps = quick_settings();
  const double rf = 0.5 * ps.d_fine, Ra = 0.5 * ps.d_coarse;
  Simulation sim;
  sim.cell.length = {0.05, 0.05, 0.05};
  sim.material = ps.material;
  sim.neighbors.skin = ps.skin * ps.d_fine;
  add_sphere(sim.bodies, sim.spheres, Phase::fine, 0.02, 0.025, 0.025, rf, ps.material.density);
  add_sphere(sim.bodies, sim.spheres, Phase::coarse, 0.02 + Ra + 0.1 * rf, 0.025, 0.025, Ra,
             ps.material.density);
  set_stage_time_step(sim, ps, 50e3);
  const double dt0 = sim.dt, cap = ps.insertion_speed * rf / dt0;
  const std::uint64_t n0 = sim.step_count;
  aggregates_detail::relieve_overlaps(sim, ps);
  const std::uint64_t n = sim.step_count - n0;
  // each body moves at most cap * dt0 per step, so the overlap shrinks by at most 2 cap dt0 per
  // step: at least (0.9 - 0.1) rf / (2 cap dt0) = 40 steps to get within the kernel's limit
  INFO("steps " << n << ", overlap left " << sim.max_overlap);
  CHECK(n >= 40);
  CHECK(n < 2000);
  CHECK(sim.max_overlap <= 0.1);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& B = sim.bodies;
    CHECK(std::hypot(B.vx[i], B.vy[i], B.vz[i]) <= cap * (1 + 1e-12));
  }
  // the stage's settings are back
  CHECK(sim.dt == dt0);
  CHECK(sim.speed_cap == 0.0);
  CHECK(sim.overlap_limit == 0.1);
}

TEST_CASE("The paper's insertion deletes exactly the fines whose centres fall inside") {
  ProtocolSettings ps = quick_settings();
  ps.insertion = Insertion::paper;
  Simulation mix = fines1000().sim;
  set_stage_time_step(mix, ps, 5.0 * ps.preparation_stress);
  const auto centres = place_aggregates(5, mix.cell, ps, 5);
  // the paper's rule, counted here from the positions: a fine stays unless its centre is
  // inside an aggregate (minimum image)
  const auto& L = mix.cell.length;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < mix.bodies.size(); ++i) {
    bool in = false;
    for (const auto& c : centres) {
      double d2 = 0;
      const double p[3] = {mix.bodies.x[i], mix.bodies.y[i], mix.bodies.z[i]};
      for (std::size_t k = 0; k < 3; ++k) {
        const double d = p[k] - c[k] - std::round((p[k] - c[k]) / L[k]) * L[k];
        d2 += d * d;
      }
      in = in || d2 < 0.25 * ps.d_coarse * ps.d_coarse;
    }
    inside += in ? 1 : 0;
  }
  const std::size_t n_fines = mix.bodies.size();
  insert_aggregates(mix, centres, 0.05, ps);
  std::size_t fines = 0, coarse = 0;
  for (std::size_t i = 0; i < mix.bodies.size(); ++i)
    (mix.bodies.phase[i] == Phase::fine ? fines : coarse) += 1;
  CHECK(coarse == 5);
  CHECK(fines == n_fines - inside);
  // the overlaps are relieved and the stage's step and limits are back
  CHECK(mix.max_overlap <= 0.1);
  CHECK(mix.speed_cap == 0.0);
  CHECK(mix.overlap_limit == 0.1);
  // it reaches equilibrium at the preparation stress like the grown insertion
  const auto eq = equilibrate_isotropic(mix, ps.preparation_stress, 0.05, ps,
                                        ps.unbalanced_tolerance, ps.max_equilibration_steps);
  CHECK(eq.converged);
}

TEST_CASE("FIRE reaches the equilibrium of local damping") {
  // from one state (a packing at 50 kPa, the probe friction), servoed to 100 kPa: by local
  // damping and by FIRE
  ProtocolSettings ps = quick_settings();
  ps.relaxation = Relaxation::damping;
  Simulation low = fines500().sim;
  set_stage_time_step(low, ps, 200e3);
  REQUIRE(equilibrate_isotropic(low, 50e3, 0.3, ps, ps.unbalanced_tolerance, 200000).converged);
  Simulation damped = low, fired = low;
  ProtocolSettings pf = ps;
  pf.relaxation = Relaxation::fire;
  const auto ed = equilibrate_isotropic(damped, 100e3, 0.3, ps, ps.unbalanced_tolerance, 200000);
  const auto ef = equilibrate_isotropic(fired, 100e3, 0.3, pf, ps.unbalanced_tolerance, 200000);
  REQUIRE(ed.converged);
  REQUIRE(ef.converged);
  CHECK(ef.stress_error < ps.stress_tolerance);
  CHECK(ef.unbalanced < ps.unbalanced_tolerance);
  const double Gd = static_probe(damped).G_triaxial, Gf = static_probe(fired).G_triaxial;
  const double e_d = phase_volumes(damped).void_ratio(), e_f = phase_volumes(fired).void_ratio();
  INFO("damping: " << ed.steps << " steps, G " << Gd << ", e " << e_d << "; FIRE: " << ef.steps
                   << " steps, G " << Gf << ", e " << e_f << ", " << fired.fire.restarts
                   << " restarts");
  CHECK(std::abs(Gf / Gd - 1.0) < 2e-3);
  CHECK(std::abs(e_f - e_d) < 1e-4);
  // the stage's step and local damping are back
  CHECK(fired.dt == damped.dt);
  CHECK(!fired.fire.on);
}

TEST_CASE("probe_state with both probes: the static and the dynamic G of one state side by side") {
  // on the 500 fines at 100 kPa the network's tangent stiffness and the 4,000-step strain probe
  // agree within 2 % (the static probe's own test: within 1 % of a slow dynamic probe)
  const ProtocolSettings ps = quick_settings();
  Simulation spec = fines500().sim;
  ProbeSettings probes;
  probes.kind = ProbeKind::both;
  const StateResult s = probe_state(spec, 100e3, 0.05, ps, probes);
  REQUIRE(s.static_result);
  REQUIRE(s.dynamic_result);
  CHECK(s.probes == ProbeKind::both);
  CHECK(s.G() == s.dynamic_result->G);
  CHECK(s.G_static() == s.static_result->G_triaxial);
  INFO("static G = " << s.G_static() << ", dynamic G = " << s.G_dynamic());
  CHECK(std::abs(s.G_static() / s.G_dynamic() - 1.0) < 0.02);
  // the static probe leaves the state as it is: a static-only probe of the same specimen gives
  // the same static G, and no dynamic result
  Simulation spec2 = fines500().sim;
  const StateResult t =
      probe_state(spec2, 100e3, 0.05, ps, ProbeSettings{ProbeKind::static_only, {}});
  CHECK_FALSE(t.dynamic_result);
  CHECK(t.G() == s.G_static());
  // the steps of each stage, from the step counter: the servo's are the specimen's own, both
  // equilibrations stop on a check every 100 steps, the probe takes its steps (none when static)
  CHECK(spec.step_count - fines500().sim.step_count == s.steps.servo);
  CHECK(s.steps.servo > 0);
  CHECK(s.steps.servo % 100 == 0);
  CHECK(s.steps.settle > 0);
  CHECK(s.steps.settle % 100 == 0);
  CHECK(s.steps.probe == ps.probe_steps);
  CHECK(s.steps.matrix + s.steps.insertion + s.steps.reequilibration == 0);  // run_case's
  CHECK(t.steps.probe == 0);
  CHECK(t.steps.servo == s.steps.servo);  // the same specimen, the same run
  CHECK(t.steps.settle == s.steps.settle);
}
