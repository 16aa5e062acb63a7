// The static (contact-network) probe: closed-form lattice moduli, symmetry and positive
// definiteness, isotropy of a fines packing, agreement with the dynamic probe, rattlers and a
// floating cluster, the Voigt order conversion.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/dynamic_probe.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/static_probe.hpp"

using namespace gapstiff::dem;
using M6 = gapstiff::Tangent6<double>;

namespace {

constexpr double r0 = 0.75e-3;     // fines radius
constexpr double delta0 = 1.0e-6;  // lattice overlap

/// A simple cubic lattice of n^3 equal spheres (radius r0, overlap delta0, spacing d = 2 r0 -
/// delta0) filling a periodic cube of edge n d; forces evaluated once (isotropic pressure).
Simulation simple_cubic(int n) {
  Simulation sim;
  const double d = 2.0 * r0 - delta0;
  sim.cell.length = {n * d, n * d, n * d};
  sim.neighbors.skin = 0.1 * r0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        add_sphere(sim.bodies, sim.spheres, Phase::fine, (i + 0.5) * d, (j + 0.5) * d,
                   (k + 0.5) * d, r0, sim.material.density);
  return sim;
}

void update_contacts(Simulation& sim) {
  sim.dt = 1e-9;
  sim.invalidate();
  sim.neighbors.build(sim.cell, sim.bodies, sim.spheres);
  sim.compute_forces();
}

/// Servo to 100 kPa with the preparation friction 0.05, then settle with the probe friction 0.3
/// tightly (unbalanced < 1e-4).
void settle_at_100_kPa(Simulation& spec, const ProtocolSettings& ps) {
  set_stage_time_step(spec, ps, 100e3);
  equilibrate_isotropic(spec, 100e3, 0.05, ps, ps.unbalanced_tolerance, ps.max_equilibration_steps);
  equilibrate_isotropic(spec, 100e3, 0.3, ps, 1e-4, ps.max_equilibration_steps);
}

const Simulation& fines_packing() {
  // 300 fines at 100 kPa with the probe friction
  static const Simulation s = [] {
    ProtocolSettings ps;
    ps.max_equilibration_steps = 200000;
    Simulation spec = prepare_fines(300, 0.05, ps, 7).sim;
    settle_at_100_kPa(spec, ps);
    return spec;
  }();
  return s;
}

/// 300 fines and one natural aggregate (a clump of 123 spheres: many contacts per body) at
/// 100 kPa with the probe friction.
const Simulation& clump_mixture() {
  static const Simulation s = [] {
    ProtocolSettings ps;
    ps.max_equilibration_steps = 200000;
    Simulation spec = prepare_fines(300, 0.05, ps, 11).sim;
    const ClumpShape shape = natural_aggregate(3, ps.d_coarse);
    const auto centres = place_aggregates(1, spec.cell, ps, 5);
    set_stage_time_step(spec, ps, 5.0 * ps.preparation_stress);
    insert_aggregates(spec, centres, 0.05, ps, &shape, 5);
    settle_at_100_kPa(spec, ps);
    return spec;
  }();
  return s;
}

}  // namespace

TEST_CASE("Static probe: simple cubic lattice gives the closed-form moduli kn/d and kt/(2d)") {
  // Simple cubic, spacing d, nearest-neighbour contacts only (next neighbours are d sqrt 2 apart):
  // per cubic cell of volume d^3 there are three contacts, one along each axis.
  //  - eps_11: only the x contacts change length, by eps d: W/V = 1/2 kn (eps d)^2 / d^3, so
  //    C11 = kn / d and C12 = 0 (the y, z contacts see no displacement).
  //  - gamma_23 (engineering shear): a y contact gets (E D)_z = gamma d / 2, a z contact gets
  //    (E D)_y = gamma d / 2, both tangential. A uniform spin theta_x of every sphere adds -2 l
  //    theta_x to the first and +2 l theta_x to the second, so the energy
  //    1/2 kt [(gamma d/2 - 2 l theta)^2 + (gamma d/2 + 2 l theta)^2] is least at theta = 0;
  //    translations do not relax either (every sphere is a centre of symmetry). W/V = kt gamma^2
  //    / (4 d), so C44 = kt / (2 d) (Voigt, engineering shear; the Mandel 2 C44 = kt / d).
  //  - With the geometric term the tangential spring becomes kt - fn/l with l = d: C44 = (kt -
  //    fn/d) / (2 d), C11 unchanged.
  Simulation sim = simple_cubic(4);
  update_contacts(sim);
  const HertzMindlin hm(sim.material);
  const double Rs = 0.5 * r0, d = 2.0 * r0 - delta0;
  const double kn = hm.normal_stiffness(Rs, delta0), kt = hm.tangential_stiffness(Rs, delta0);
  const double fn = hm.normal_force(Rs, delta0);
  const auto r = static_probe(sim);
  INFO("C =\n" << r.C);
  REQUIRE(r.contacts_active == 3 * 64);
  CHECK(r.rattlers_removed == 0);
  CHECK(r.clusters_removed == 0);
  const double tol = 1e-7 * kn / d;
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(r.C(i, i) - kn / d) < tol);
    CHECK(std::abs(r.C(3 + i, 3 + i) - kt / (2.0 * d)) < tol);
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (i != j) CHECK(std::abs(r.C(i, j)) < tol);
  // the affine tensor equals the relaxed one here (no relaxation in SC)
  CHECK((r.C - r.C_affine).cwiseAbs().maxCoeff() < tol);
  // the isotropic projection of a cubic tensor: K = (C11 + 2 C12)/3, G = (C11 - C12 + 3 C44)/5
  CHECK(r.K_iso == Approx(kn / d / 3.0).epsilon(1e-7));
  CHECK(r.G_iso == Approx((kn / d + 1.5 * kt / d) / 5.0).epsilon(1e-7));
  {
    // anisotropy in the Mandel norm for this cubic tensor (C12 = 0): C = diag(a, a, a, 2c, 2c, 2c)
    // with a = kn/d, c = kt/(2d); its isotropic projection has lambda = K - 2G/3 off the normal
    // diagonal, lambda + 2G on it and 2G on the shear diagonal.
    const double a = kn / d, c = kt / (2.0 * d), K = a / 3.0, G = (a + 3.0 * c) / 5.0;
    const double lam = K - 2.0 * G / 3.0;
    const double diff2 = 3.0 * std::pow(a - lam - 2.0 * G, 2) + 6.0 * lam * lam +
                         3.0 * std::pow(2.0 * c - 2.0 * G, 2);
    const double norm2 = 3.0 * a * a + 3.0 * 4.0 * c * c;
    CHECK(r.anisotropy == Approx(std::sqrt(diff2 / norm2)).epsilon(1e-6));
    CHECK(r.anisotropy > 0.0);  // kt/kn = 2(1-nu)/(2-nu) != 1: simple cubic is not isotropic
  }
  StaticProbeSettings geo;
  geo.geometric = true;
  const auto rg = static_probe(sim, geo);
  CHECK(std::abs(rg.C(0, 0) - kn / d) < tol);
  CHECK(std::abs(rg.C(3, 3) - (kt - fn / d) / (2.0 * d)) < tol);
}

TEST_CASE("Static probe: rattlers and a floating cluster are removed and reported, C unchanged") {
  Simulation sim = simple_cubic(4);
  const double d = 2.0 * r0 - delta0;
  const double rho = sim.material.density;
  const double rs = 0.08 * d;  // fits in the body-centre hole (radius 0.866 d - r0 ~ 0.37 d)
  auto hole = [&](int i, int j, int k) {
    return std::array<double, 3>{(i + 1.0) * d, (j + 1.0) * d, (k + 1.0) * d};
  };
  // a lone sphere (0 contacts)
  auto h0 = hole(0, 0, 0);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, h0[0], h0[1], h0[2], rs, rho);
  // a touching pair (1 contact each: both rattlers, the second found on the first pass too)
  auto h1 = hole(1, 2, 0);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, h1[0] - rs + 1e-7, h1[1], h1[2], rs, rho);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, h1[0] + rs - 1e-7, h1[1], h1[2], rs, rho);
  // a triangle of three touching spheres (2 contacts each: not rattlers, but a cluster that does
  // not reach through the periodic boundary)
  auto h2 = hole(2, 0, 2);
  const double cr = (2.0 * rs - 2e-7) / std::sqrt(3.0);
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * pi * k / 3.0;
    add_sphere(sim.bodies, sim.spheres, Phase::fine, h2[0] + cr * std::cos(a),
               h2[1] + cr * std::sin(a), h2[2], rs, rho);
  }
  update_contacts(sim);
  Simulation clean = simple_cubic(4);
  update_contacts(clean);
  const auto ref = static_probe(clean);
  StaticProbeResult r;
  REQUIRE_NOTHROW(r = static_probe(sim));
  CHECK(r.bodies == 64 + 6);
  CHECK(r.rattlers_removed == 3);
  CHECK(r.clusters_removed == 1);
  CHECK(r.cluster_bodies_removed == 3);
  CHECK(r.bodies_active == 64);
  CHECK(r.contacts == 3 * 64 + 1 + 3);
  CHECK(r.C.allFinite());
  CHECK((r.C - ref.C).cwiseAbs().maxCoeff() < 1e-9 * ref.C.cwiseAbs().maxCoeff());
  // everything removed (a scene of rattlers only): no crash, a zero tensor
  Simulation gas;
  gas.cell.length = {0.01, 0.01, 0.01};
  gas.neighbors.skin = 0.1 * r0;
  add_sphere(gas.bodies, gas.spheres, Phase::fine, 0.002, 0.002, 0.002, r0, rho);
  add_sphere(gas.bodies, gas.spheres, Phase::fine, 0.007, 0.007, 0.007, r0, rho);
  update_contacts(gas);
  StaticProbeResult e;
  REQUIRE_NOTHROW(e = static_probe(gas));
  CHECK(e.rattlers_removed == 2);
  CHECK(e.bodies_active == 0);
  CHECK(e.C.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("Static probe: fines packing tensor is symmetric, positive definite, nearly isotropic") {
  const Simulation& sim = fines_packing();
  StaticProbeSettings st;
  st.measure_geometric = true;
  st.solver = StaticSolver::ldlt;  // exact: its asymmetry is a check (pcg's tensor is symmetric)
  const auto r = static_probe(sim, st);
  INFO("C [MPa] =\n"
       << r.C / 1e6 << "\nG_tri = " << r.G_triaxial << " G_iso = " << r.G_iso
       << " K_iso = " << r.K_iso << " anisotropy = " << r.anisotropy
       << " affine G = " << r.G_affine_triaxial << " geometric effect = " << r.geometric_effect
       << " regularisation effect = " << r.regularisation_effect
       << " rattlers = " << r.rattlers_removed << " symmetry error = " << r.symmetry_error);
  CHECK(r.symmetry_error < 1e-8);
  CHECK(r.min_eigenvalue > 0.0);
  CHECK(r.regularisation_effect < 1e-6);
  const double c = (r.C(0, 0) + r.C(1, 1) + r.C(2, 2)) / 3.0;
  for (int i = 0; i < 3; ++i) CHECK(std::abs(r.C(i, i) - c) < 0.1 * c);
  // the triaxial G is 1 / (2 w.S.e_a) with S = C^-1 (Mandel form), e_a the axial stress and
  // w = (1, -1/2, -1/2, 0, 0, 0); for the isotropic projection it is G_iso, and a departure dC
  // from it moves it by |dG / G| <= |w| |dC| |S_iso e_a| = sqrt(3/2) |dC| sqrt(1/(27 K^2) +
  // 1/(6 G^2)) to first order (b), so by at most b / (1 - b)
  const double dC = r.anisotropy * static_detail::to_mandel(r.C).norm();
  const double b = std::sqrt(1.5) * dC *
                   std::sqrt(1.0 / (27.0 * r.K_iso * r.K_iso) + 1.0 / (6.0 * r.G_iso * r.G_iso));
  REQUIRE(b < 0.5);
  CHECK(std::abs(r.G_triaxial - r.G_iso) / r.G_iso < b / (1.0 - b));
  CHECK(r.anisotropy < 0.15);
  // the non-affine relaxation is large for shear: the affine number is not G
  CHECK(r.G_affine_triaxial > 1.2 * r.G_triaxial);
  // every solver gives the same tensor
  for (auto sv : {StaticSolver::ldlt, StaticSolver::cholmod, StaticSolver::cg, StaticSolver::pcg}) {
    StaticProbeSettings s2;
    s2.solver = sv;
    s2.check_regularisation = false;
    s2.pcg_tolerance = 1e-9;  // energy error 1e-9: entries within ~1e-8 of the exact ones
    const auto r2 = static_probe(sim, s2);
    INFO("solver " << r2.solver);
    CHECK((r2.C - r.C).cwiseAbs().maxCoeff() < 1e-6 * r.C.cwiseAbs().maxCoeff());
  }
  // the geometric term is tiny at 100 kPa (order delta/d)
  CHECK(std::abs(r.geometric_effect) < 2e-3);
  CHECK(r.geometric_effect < 0.0);
}

TEST_CASE("Static probe: the first-order regularisation effect bounds a second factorisation") {
  // C(100 eps) - C(eps) from two factorisations against the reported 99 eps dC/deps; at a
  // regularisation large enough to matter (1e-4, 1e-3) so that the exact change is well above
  // round-off.
  const Simulation& sim = fines_packing();
  for (double eps : {1e-4, 1e-3}) {
    StaticProbeSettings a, b;
    a.regularisation = eps;
    a.solver = b.solver = StaticSolver::ldlt;
    b.regularisation = 100.0 * eps;
    b.check_regularisation = false;
    const auto ra = static_probe(sim, a), rb = static_probe(sim, b);
    const double exact = (rb.C - ra.C).cwiseAbs().maxCoeff() / ra.C.cwiseAbs().maxCoeff();
    INFO("eps " << eps << ": exact " << exact << ", first order " << ra.regularisation_effect);
    CHECK(exact > 1e-9);
    CHECK(ra.regularisation_effect >= 0.9 * exact);   // it does not understate the change
    CHECK(ra.regularisation_effect <= 30.0 * exact);  // and is of its order
  }
}

TEST_CASE("Static probe agrees with a slow dynamic probe within 1 %") {
  const Simulation& spec = fines_packing();
  const auto st = static_probe(spec);
  ProtocolSettings ps;
  // slow: 16,000 steps to eps_a = 1e-5 (4x the default probe)
  Simulation s = spec;
  const auto dyn = dynamic_probe(s, 100e3, 1e-5, 16000, 20, ps);
  const double rel = dyn.G / st.G_triaxial - 1.0;
  INFO("static G = " << st.G_triaxial << " dynamic G = " << dyn.G << " relative " << rel
                     << " sliding % " << dyn.end.sliding_percent);
  CHECK(std::abs(rel) < 0.01);
}

TEST_CASE("Static probe: the PCG tensor exceeds the exact one by a small semi-definite matrix") {
  // Galerkin property (linalg/schur_pcg.hpp): C(X) - C = E^T K E / V >= 0 for any approximate
  // solution X, second order in its error; the diagonal excess is the energy-norm error the
  // solver estimates. Checked against a direct factorisation on fines and on a clump mixture.
  for (const Simulation* sim : {&fines_packing(), &clump_mixture()}) {
    StaticProbeSettings exact;
    exact.solver = StaticSolver::ldlt;
    const auto re = static_probe(*sim, exact);
    for (auto [pc, tol] : {std::pair{linalg::Preconditioner::ssor, 1e-3},
                           std::pair{linalg::Preconditioner::ssor, 1e-6},
                           std::pair{linalg::Preconditioner::block_jacobi, 1e-3},
                           std::pair{linalg::Preconditioner::block_jacobi, 1e-6}}) {
      StaticProbeSettings iterative;
      iterative.solver = StaticSolver::pcg;
      iterative.pcg_preconditioner = pc;
      iterative.pcg_tolerance = tol;
      const auto rp = static_probe(*sim, iterative);
      REQUIRE(rp.solver == "pcg");
      const M6 D = rp.C - re.C;
      const double cmax = re.C.cwiseAbs().maxCoeff();
      INFO((pc == linalg::Preconditioner::ssor ? "SSOR" : "block Jacobi")
           << ", bodies " << sim->bodies.size() << " tol " << tol << " iterations "
           << rp.solver_iterations << " estimate " << rp.solver_error_estimate
           << "\nC_pcg - C_exact [Pa] =\n"
           << D);
      CHECK(rp.solver_iterations > 0);
      CHECK(rp.solver_error_estimate < tol);
      // semi-definite up to the round-off of the direct solve
      const double lmin =
          Eigen::SelfAdjointEigenSolver<M6>(static_detail::to_mandel(D)).eigenvalues().minCoeff();
      CHECK(lmin > -1e-9 * cmax);
      // per column, the excess is what the estimate says, within a factor of a few
      for (int i = 0; i < 6; ++i) CHECK(D(i, i) / re.C(i, i) < 5.0 * tol + 1e-9);
      // Cauchy-Schwarz for the off-diagonal entries
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          CHECK(std::abs(D(i, j)) <=
                std::sqrt(std::max(D(i, i), 0.0) * std::max(D(j, j), 0.0)) + 1e-9 * cmax);
      CHECK(std::abs(rp.G_triaxial / re.G_triaxial - 1.0) < 20.0 * tol);
    }
  }
}

TEST_CASE("Static probe: a PCG solve that does not converge falls back to a direct one") {
  const Simulation& sim = fines_packing();
  StaticProbeSettings st;
  st.pcg_max_iterations = 3;
  const auto r = static_probe(sim, st);
  INFO("solver " << r.solver);
  CHECK(r.solver.find("did not converge") != std::string::npos);
  CHECK(r.solver_iterations == 0);
  StaticProbeSettings exact;
  exact.solver = StaticSolver::ldlt;
  const auto re = static_probe(sim, exact);
  CHECK((r.C - re.C).cwiseAbs().maxCoeff() < 1e-8 * re.C.cwiseAbs().maxCoeff());
}

TEST_CASE("Static probe settings out of range are refused by name") {
  const Simulation& sim = fines_packing();
  auto message = [&sim](const StaticProbeSettings& st) {
    try {
      (void)static_probe(sim, st);
    } catch (const gapstiff::input_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  StaticProbeSettings axis, tol, iters, reg;
  axis.triaxial_axis = 3;
  tol.pcg_tolerance = 0.0;
  iters.pcg_max_iterations = 0;
  reg.regularisation = -1e-10;
  CHECK_THAT(message(axis), Catch::Contains("triaxial_axis = 3"));
  CHECK_THAT(message(tol), Catch::Contains("pcg_tolerance = 0"));
  CHECK_THAT(message(iters), Catch::Contains("pcg_max_iterations = 0"));
  CHECK_THAT(message(reg), Catch::Contains("regularisation = -1e-10"));
  BlockNetwork empty;
  linalg::PcgSettings ps;
  ps.omega = 2.0;
  CHECK_THROWS_WITH(linalg::solve_schur_pcg(empty.K, empty.kbe, empty.kee, {0.0, 0.0}, ps),
                    Catch::Contains("omega = 2"));
}

TEST_CASE("SSOR PCG: bodies whose diagonal block takes the shift (none, some, all) solve exactly") {
  // The SSOR solver scales each body by the Cholesky factor of its own diagonal block, and only
  // where that block is nearly singular (a free spin) by the shifted block, with a correction
  // term in the iteration. A large preconditioner shift sends every body down the second path;
  // the solve must still reach the direct tensor.
  const Simulation& sim = fines_packing();
  StaticProbeSettings exact;
  exact.solver = StaticSolver::ldlt;
  const StaticProbeResult re = static_probe(sim, exact);
  StaticProbeResult info;
  const std::vector<char> active = static_probe_active_bodies(sim, info);
  std::vector<std::int64_t> index(sim.bodies.size(), -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < active.size(); ++i)
    if (active[i]) index[i] = static_cast<std::int64_t>(m++);
  BlockNetwork N = assemble_block_network(sim, active, index, m, false);
  const auto [dt, dr] = N.K.mean_diagonal();
  N.K.add_to_diagonal(exact.regularisation * dt, exact.regularisation * dr);
  const double V = sim.cell.volume(), cmax = re.C.cwiseAbs().maxCoeff();
  for (const double f : {1e-6, 5e-4, 10.0}) {
    const std::array<double, 2> shift{f * dt, f * dr};
    const auto scaling = linalg::detail::ssor_scaling(N.K, shift, 1.2);
    linalg::PcgSettings ps;
    ps.tolerance = 1e-9;
    const linalg::SchurPcgResult r = linalg::solve_schur_pcg(N.K, N.kbe, N.kee, shift, ps);
    INFO("shift " << f << " x mean diagonal: " << scaling.shifted.size() << " of " << m
                  << " bodies shifted, " << r.iterations << " iterations");
    if (f == 10.0) CHECK(scaling.shifted.size() == m);
    if (f == 5e-4) CHECK((scaling.shifted.size() > 0 && scaling.shifted.size() < m));
    CHECK(r.converged);
    CHECK((r.schur / V - re.C).cwiseAbs().maxCoeff() < 1e-7 * cmax);
  }
}

TEST_CASE("Large blocks are 2 MiB-aligned, kept for reuse up to the limit, and released") {
  release_large_blocks();
  auto& cache = large_pages_detail::BlockCache::instance();
  REQUIRE(cache.kept_bytes() == 0);
  constexpr std::size_t n = (std::size_t{6} << 20) / sizeof(M6);  // 6 MiB of blocks
  const M6* first = nullptr;
  {
    linalg::BlockVector v(n, M6::Constant(1.0));
    first = v.data();
    CHECK(reinterpret_cast<std::uintptr_t>(first) % (std::size_t{2} << 20) == 0);
  }
  CHECK(cache.kept_bytes() >= n * sizeof(M6));
  {
    linalg::BlockVector w(n, M6::Zero());  // the same size again: the kept block, zeroed
    CHECK(w.data() == first);
    CHECK(w.back().isZero());
    CHECK(cache.kept_bytes() == 0);
  }
  {  // more than the limit freed at once: the excess goes back to the system
    std::vector<linalg::BlockVector> many;
    const std::size_t count = large_block_cache_limit / (n * sizeof(M6)) + 3;
    for (std::size_t k = 0; k < count; ++k) many.emplace_back(n);
  }
  CHECK(cache.kept_bytes() <= large_block_cache_limit);
  CHECK(cache.kept_bytes() > 0);
  // two threads allocating and freeing at once (for the sanitizer builds)
  auto churn = [] {
    for (int k = 0; k < 20; ++k) {
      linalg::BlockVector v(n / 2 + static_cast<std::size_t>(k) * 1000);
      v.front() = M6::Identity();
    }
  };
  std::thread a(churn), b(churn);
  a.join();
  b.join();
  release_large_blocks();
  CHECK(cache.kept_bytes() == 0);
}

TEST_CASE("The contact element equals B_p^T K_c B_q formed densely") {
  // An independent dense evaluation of the element from its definition (static_network.hpp):
  // B_a = [-I, S(r_a)], B_b = [I, -S(r_b)], B_e E = E D, K_c = kn n n^T + kt' (I - n n^T).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N01(0.0, 1.0);
  auto S = [](const double* v) {
    Eigen::Matrix3d m;
    m << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
    return m;
  };
  for (int trial = 0; trial < 200; ++trial) {
    ContactGeometry g;
    Eigen::Vector3d n(N01(rng), N01(rng), N01(rng));
    n.normalize();
    for (int k = 0; k < 3; ++k) {
      g.n[k] = n[k];
      g.arm_a[k] = 1e-3 * N01(rng);
      g.arm_b[k] = 1e-3 * N01(rng);
      g.branch[k] = 1e-3 * N01(rng);
    }
    g.kn = 1e6 * (1.0 + std::abs(N01(rng)));
    g.kt = 0.7 * g.kn;
    g.fn = 0.2;
    const double l = 1.4e-3;
    for (const bool geometric : {false, true}) {
      const double kt = geometric ? g.kt - g.fn / l : g.kt;
      const Eigen::Matrix3d Kc =
          g.kn * n * n.transpose() + kt * (Eigen::Matrix3d::Identity() - n * n.transpose());
      Eigen::Matrix<double, 3, 6> Ba, Bb, Be = Eigen::Matrix<double, 3, 6>::Zero();
      Ba << -Eigen::Matrix3d::Identity(), S(g.arm_a);
      Bb << Eigen::Matrix3d::Identity(), -S(g.arm_b);
      // (E D)_i = sum_j E_ij D_j with the Voigt order 11 22 33 23 13 12 and gamma = 2 eps
      const double* D = g.branch;
      const int voigt[3][3] = {{0, 5, 4}, {5, 1, 3}, {4, 3, 2}};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) Be(i, voigt[i][j]) += (i == j ? 1.0 : 0.5) * D[j];
      const auto e = network_detail::contact_element(g, l, geometric);
      const std::array<std::pair<const M6*, M6>, 6> pairs{
          std::pair{&e.aa, M6(Ba.transpose() * Kc * Ba)},
          std::pair{&e.ab, M6(Ba.transpose() * Kc * Bb)},
          std::pair{&e.bb, M6(Bb.transpose() * Kc * Bb)},
          std::pair{&e.ae, M6(Ba.transpose() * Kc * Be)},
          std::pair{&e.be, M6(Bb.transpose() * Kc * Be)},
          std::pair{&e.ee, M6(Be.transpose() * Kc * Be)}};
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        const M6& ref = pairs[k].second;
        CAPTURE(trial, geometric, k);
        CHECK((*pairs[k].first - ref).cwiseAbs().maxCoeff() <= 1e-14 * ref.cwiseAbs().maxCoeff());
      }
    }
  }
}

TEST_CASE("The probe's Voigt order converts to Abaqus order by swapping the 23 and 12 entries") {
  // An anisotropic tensor built from a fourth-order tensor C_ijkl = a_ij a_kl + b_ik b_jl +
  // b_il b_jk (major and minor symmetries), written out in both orders from the definition:
  // sigma_I = C_IJ eps_J with engineering shear strains, so C_IJ = C_ijkl for the index pairs
  // (i, j) of I and (k, l) of J. The probe's order is 11 22 33 23 13 12, Abaqus's 11 22 33 12
  // 13 23.
  const double a[3][3] = {{1.0, 0.3, -0.2}, {0.3, 2.0, 0.5}, {-0.2, 0.5, 1.5}};
  const double b[3][3] = {{0.7, 0.1, 0.4}, {0.1, 1.1, -0.3}, {0.4, -0.3, 0.9}};
  auto C4 = [&](int i, int j, int k, int l) {
    return a[i][j] * a[k][l] + b[i][k] * b[j][l] + b[i][l] * b[j][k];
  };
  const int probe_pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  const int abaqus_pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
  M6 probe, abaqus;
  for (int I = 0; I < 6; ++I)
    for (int J = 0; J < 6; ++J) {
      probe(I, J) = C4(probe_pairs[I][0], probe_pairs[I][1], probe_pairs[J][0], probe_pairs[J][1]);
      abaqus(I, J) =
          C4(abaqus_pairs[I][0], abaqus_pairs[I][1], abaqus_pairs[J][0], abaqus_pairs[J][1]);
    }
  CHECK((abaqus_order(probe) - abaqus).cwiseAbs().maxCoeff() == 0.0);
  // the isotropic tangent of elasticity.hpp is the same in both orders
  const M6 iso = gapstiff::isotropic_tangent(30e6, 50e6);
  CHECK((abaqus_order(iso) - iso).cwiseAbs().maxCoeff() == 0.0);
  // and a probe result of the cubic lattice: C44 (the 23 shear) lands at Abaqus's (5, 5)
  Simulation sim = simple_cubic(3);
  update_contacts(sim);
  const auto r = static_probe(sim);
  const M6 A = abaqus_order(r.C);
  CHECK(A(5, 5) == r.C(3, 3));
  CHECK(A(3, 3) == r.C(5, 5));
  CHECK(A(0, 5) == r.C(0, 3));
}
