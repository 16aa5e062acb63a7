// Tests of gapstiff/elasticity.hpp against independent derivations: textbook isotropic
// elasticity, finite differences, a closed-form solution of the rate equation, Eq. (4), Eq. (2)
// as printed, rotations of 3x3 tensors, and (with Ceres) forward-mode automatic differentiation.
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <gapstiff/elasticity.hpp>
#include <gapstiff/gapstiff.hpp>
#include <random>

#ifdef GAPSTIFF_HAVE_CERES
#include <ceres/jet.h>
#endif

using namespace gapstiff;
using V6 = Voigt6<double>;
using M6 = Tangent6<double>;
using M3 = Eigen::Matrix3d;

namespace {

Parameters<double> params() { return presets::dem_spherical.parameters; }
Mixture mixture(double psi_a = 0.2) {
  Mixture m;
  m.psi_a = psi_a;
  m.rho_f = 2650.0;
  m.rho_a = 2650.0;
  return m;
}
const BulkShearRatio kRatio = BulkShearRatio::from_poisson(0.2);

V6 iso(double p) {
  V6 s = V6::Zero();
  s.head<3>().setConstant(-p);
  return s;
}

// A compressive, anisotropic stress with shear (p' between 50 and 150 kPa).
V6 random_stress(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  V6 s = iso(100e3 + 50e3 * u(rng));
  for (int i = 0; i < 3; ++i) s(i) += 15e3 * u(rng);
  for (int i = 3; i < 6; ++i) s(i) = 10e3 * u(rng);
  return s;
}

V6 random_strain(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  V6 d;
  for (int i = 0; i < 6; ++i) d(i) = scale * u(rng);
  d.head<3>().array() -= 0.5 * scale;  // net compression
  return d;
}

// Voigt (engineering shear for strains) <-> 3x3 tensors, written independently of the library.
M3 stress_tensor(const V6& s) {
  M3 t;
  t << s(0), s(3), s(4), s(3), s(1), s(5), s(4), s(5), s(2);
  return t;
}
M3 strain_tensor(const V6& e) {
  M3 t;
  t << e(0), e(3) / 2, e(4) / 2, e(3) / 2, e(1), e(5) / 2, e(4) / 2, e(5) / 2, e(2);
  return t;
}
V6 stress_voigt(const M3& t) {
  V6 s;
  s << t(0, 0), t(1, 1), t(2, 2), t(0, 1), t(0, 2), t(1, 2);
  return s;
}
V6 strain_voigt(const M3& t) {
  V6 e;
  e << t(0, 0), t(1, 1), t(2, 2), 2 * t(0, 1), 2 * t(0, 2), 2 * t(1, 2);
  return e;
}

double rel_max(const M6& a, const M6& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

const Integration kRules[] = {Integration::forward_euler, Integration::midpoint,
                              Integration::backward_euler};

}  // namespace

TEST_CASE("tangent: textbook isotropic elasticity in Abaqus order", "[fe][tangent]") {
  const double G = 80e6, nu = 0.25;
  const auto r = BulkShearRatio::from_poisson(nu);
  const M6 D = isotropic_tangent(G, r);
  const double E = 2 * G * (1 + nu);
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  // uniaxial strain eps11 = 1: sigma11 = lambda + 2G, sigma22 = sigma33 = lambda
  V6 e = V6::Zero();
  e(0) = 1;
  const V6 s = D * e;
  CHECK(s(0) == Approx(lambda + 2 * G).epsilon(1e-14));
  CHECK(s(1) == Approx(lambda).epsilon(1e-14));
  CHECK(s(2) == Approx(lambda).epsilon(1e-14));
  // engineering shear gamma12 = 1 gives tau12 = G; no coupling to the other components
  for (int i = 3; i < 6; ++i) {
    V6 g = V6::Zero();
    g(i) = 1;
    const V6 t = D * g;
    CHECK(t(i) == Approx(G).epsilon(1e-15));
    CHECK(t.norm() == Approx(G).epsilon(1e-15));
  }
  // uniaxial stress: E and nu come back from the compliance
  const M6 C = D.inverse();
  V6 u = V6::Zero();
  u(0) = 1;
  const V6 strain = C * u;
  CHECK(1 / strain(0) == Approx(E).epsilon(1e-12));
  CHECK(-strain(1) / strain(0) == Approx(nu).epsilon(1e-12));
  CHECK(r.poisson() == Approx(nu).epsilon(1e-15));
  CHECK(BulkShearRatio::from_g_over_k(G / (E / (3 * (1 - 2 * nu)))).k_over_g ==
        Approx(r.k_over_g).epsilon(1e-14));
  CHECK((D - D.transpose()).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("tangent: state derivatives equal central differences", "[fe][tangent]") {
  const auto p = params();
  const auto m = mixture();
  const double e = 0.55, pm = 80e3;
  const auto t = elastic_tangent_with_derivative(p, m, kRatio, e, pm);
  CHECK(t.D(3, 3) == Approx(shear_modulus(p, m, State<double>(e, pm))).epsilon(1e-15));
  const double he = 1e-6, hp = 1.0;
  const M6 fd_e = (elastic_tangent_with_derivative(p, m, kRatio, e + he, pm).D -
                   elastic_tangent_with_derivative(p, m, kRatio, e - he, pm).D) /
                  (2 * he);
  const M6 fd_p = (elastic_tangent_with_derivative(p, m, kRatio, e, pm + hp).D -
                   elastic_tangent_with_derivative(p, m, kRatio, e, pm - hp).D) /
                  (2 * hp);
  CHECK(rel_max(t.dD_de, fd_e) < 1e-8);
  CHECK(rel_max(t.dD_dp, fd_p) < 1e-8);
}

TEST_CASE("update: DDSDDE equals central differences of the stress update", "[fe][update]") {
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(7);
  double worst = 0.0;
  for (Integration rule : kRules) {
    for (int trial = 0; trial < 20; ++trial) {
      const V6 s0 = random_stress(rng);
      const V6 de = random_strain(rng, trial % 2 ? 2e-5 : 2e-4);
      const auto st = PointState<double>::from_total_strain(s0, 0.55, 1e-3);
      const auto r = hypoelastic_update(p, m, kRatio, st, de, rule);
      INFO(r.diagnostic.message());
      REQUIRE(r.ok());
      M6 fd;
      const double h = 1e-8;
      for (int j = 0; j < 6; ++j) {
        V6 dp = de, dm = de;
        dp(j) += h;
        dm(j) -= h;
        const auto rp = hypoelastic_update(p, m, kRatio, st, dp, rule);
        const auto rm = hypoelastic_update(p, m, kRatio, st, dm, rule);
        REQUIRE(rp.ok());
        REQUIRE(rm.ok());
        fd.col(j) = (rp.stress - rm.stress) / (2 * h);
      }
      INFO("rule " << to_string(rule) << " trial " << trial);
      CHECK(rel_max(r.tangent, fd) < 1e-6);
      worst = std::max(worst, rel_max(r.tangent, fd));
    }
  }
  std::printf(
      "fe: DDSDDE vs central differences (h = 1e-8) of hypoelastic_update, 60 random "
      "states and increments, 3 rules: worst relative difference %.2e\n",
      worst);
}

TEST_CASE("update: the tangent is symmetric where the law makes it so", "[fe][update]") {
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const V6 s0 = random_stress(rng);
    const auto st = PointState<double>::from_void_ratio(s0, 0.55);
    const V6 de = random_strain(rng, 1e-4);
    // forward Euler: G D_hat, exactly symmetric
    const auto fe = hypoelastic_update(p, m, kRatio, st, de, Integration::forward_euler);
    REQUIRE(fe.ok());
    CHECK((fe.tangent - fe.tangent.transpose()).cwiseAbs().maxCoeff() == 0.0);
    // implicit rules: symmetric for a zero increment (the tangent an FE code asks first), and
    // the asymmetry of a finite increment is O(|d eps|)
    for (Integration rule : {Integration::midpoint, Integration::backward_euler}) {
      const auto z = hypoelastic_update(p, m, kRatio, st, V6::Zero().eval(), rule);
      REQUIRE(z.ok());
      CHECK((z.tangent - z.tangent.transpose()).cwiseAbs().maxCoeff() <=
            1e-15 * z.tangent.cwiseAbs().maxCoeff());
      const auto a = hypoelastic_update(p, m, kRatio, st, de, rule);
      const auto b = hypoelastic_update(p, m, kRatio, st, (de / 10).eval(), rule);
      const double asym_a = (a.tangent - a.tangent.transpose()).cwiseAbs().maxCoeff();
      const double asym_b = (b.tangent - b.tangent.transpose()).cwiseAbs().maxCoeff();
      CHECK(asym_b / asym_a == Approx(0.1).margin(0.01));
    }
  }
}

TEST_CASE("update: a rotated strain increment gives the rotated stress increment", "[fe][update]") {
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(3);
  for (Integration rule : kRules) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
      (void)rng();
      const M3 R = q.toRotationMatrix();
      const V6 s0 = random_stress(rng);
      const V6 de = random_strain(rng, 5e-4);
      const auto a =
          hypoelastic_update(p, m, kRatio, PointState<double>::from_void_ratio(s0, 0.55), de, rule);
      const V6 de_rot = strain_voigt(R * strain_tensor(de) * R.transpose());
      // the same start stress, and the rotated start stress: both rotate the increment
      const auto b = hypoelastic_update(p, m, kRatio, PointState<double>::from_void_ratio(s0, 0.55),
                                        de_rot, rule);
      const V6 s0_rot = stress_voigt(R * stress_tensor(s0) * R.transpose());
      const auto c = hypoelastic_update(
          p, m, kRatio, PointState<double>::from_void_ratio(s0_rot, 0.55), de_rot, rule);
      REQUIRE(a.ok());
      REQUIRE(b.ok());
      REQUIRE(c.ok());
      const V6 expected = stress_voigt(R * stress_tensor(a.stress - s0) * R.transpose());
      const double scale = (a.stress - s0).cwiseAbs().maxCoeff();
      CHECK((b.stress - s0 - expected).cwiseAbs().maxCoeff() < 1e-12 * scale);
      CHECK((c.stress - s0_rot - expected).cwiseAbs().maxCoeff() < 1e-12 * scale);
      CHECK(b.e == a.e);
    }
  }
}

TEST_CASE("update: convergence orders against the closed-form isotropic solution",
          "[fe][update][accuracy]") {
  // With alpha = eta = 0, G = A sigma_r (p/sigma_r)^n and dp = k G deps_v integrate to
  // p^(1-n) = p0^(1-n) + (1-n) k A sigma_r^(1-n) eps_v.
  Parameters<double> p = params();
  p.alpha = 0.0;
  p.eta = 0.0;
  const auto m = mixture();
  const double p0 = 10e3, eps_total = 2e-3, k = kRatio.k_over_g;
  const double exact = std::pow(
      std::pow(p0, 1 - p.n) + (1 - p.n) * k * p.A * std::pow(p.sigma_r, 1 - p.n) * eps_total,
      1 / (1 - p.n));
  auto run = [&](Integration rule, int steps) {
    auto st = PointState<double>::from_total_strain(iso(p0), 0.55, 0.0);
    V6 de = V6::Zero();
    de.head<3>().setConstant(-eps_total / 3 / steps);
    for (int i = 0; i < steps; ++i) {
      const auto r = hypoelastic_update(p, m, kRatio, st, de, rule);
      REQUIRE(r.ok());
      st = PointState<double>::from_total_strain(r.stress, st.e_ref, r.eps_v);
    }
    return std::abs(mean_effective_stress(st.stress) - exact) / exact;
  };
  const double order_fe =
      std::log2(run(Integration::forward_euler, 20) / run(Integration::forward_euler, 40));
  const double order_mp =
      std::log2(run(Integration::midpoint, 20) / run(Integration::midpoint, 40));
  const double order_be =
      std::log2(run(Integration::backward_euler, 20) / run(Integration::backward_euler, 40));
  std::printf(
      "fe: relative p' error after eps_v = 2e-3 from 10 kPa in 40 steps: forward Euler "
      "%.2e, midpoint %.2e, backward Euler %.2e; orders %.2f %.2f %.2f\n",
      run(Integration::forward_euler, 40), run(Integration::midpoint, 40),
      run(Integration::backward_euler, 40), order_fe, order_mp, order_be);
  CHECK(order_fe == Approx(1.0).margin(0.1));
  CHECK(order_mp == Approx(2.0).margin(0.1));
  CHECK(order_be == Approx(1.0).margin(0.1));
  CHECK(run(Integration::midpoint, 40) < 0.1 * run(Integration::forward_euler, 40));
}

TEST_CASE("update: convergence orders of the full model on a mixed path",
          "[fe][update][accuracy]") {
  // Full Eq. (17) (e enters through alpha and eta), a strain path with volumetric and shear parts;
  // the reference is the midpoint rule with 2560 steps (its error is 4^-6 of the 40-step one).
  const auto p = params();
  const auto m = mixture(0.3);
  V6 total;
  total << -1.5e-3, -0.5e-3, -0.5e-3, 4e-4, -2e-4, 1e-4;
  auto run = [&](Integration rule, int steps) {
    auto st = PointState<double>::from_total_strain(iso(20e3), 0.6, 0.0);
    const V6 de = total / steps;
    for (int i = 0; i < steps; ++i) {
      const auto r = hypoelastic_update(p, m, kRatio, st, de, rule);
      REQUIRE(r.ok());
      st = PointState<double>::from_total_strain(r.stress, st.e_ref, r.eps_v);
    }
    return st.stress;
  };
  const V6 ref = run(Integration::midpoint, 2560);
  auto err = [&](Integration rule, int steps) {
    return (run(rule, steps) - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
  };
  for (Integration rule : kRules) {
    const double e20 = err(rule, 20), e40 = err(rule, 40);
    const double order = std::log2(e20 / e40);
    std::printf(
        "fe: full model, mixed path, %s: relative stress error %.2e (20 steps), %.2e "
        "(40 steps), order %.2f\n",
        to_string(rule), e20, e40, order);
    CHECK(order == Approx(rule == Integration::midpoint ? 2.0 : 1.0).margin(0.15));
  }
}

TEST_CASE("update: e follows Eq. (4), phi_a Eq. (2), psi_a is conserved", "[fe][update]") {
  const auto p = params();
  const auto m = mixture(0.3);
  std::mt19937 rng(5);
  auto st = PointState<double>::from_total_strain(iso(50e3), 0.6, 0.0);
  double eps_v = 0.0;
  for (int i = 0; i < 50; ++i) {
    const V6 de = random_strain(rng, 2e-4);
    eps_v -= de(0) + de(1) + de(2);
    const auto r = hypoelastic_update(p, m, kRatio, st, de, Integration::midpoint);
    REQUIRE(r.ok());
    // Eq. (4) as printed, from e0 and the total volumetric strain
    CHECK(r.e == Approx((1 + 0.6) * std::exp(-eps_v) - 1).epsilon(1e-14));
    CHECK(r.e == void_ratio_after_volumetric_strain(0.6, r.eps_v));
    CHECK(r.eps_v == Approx(eps_v).epsilon(1e-13));
    // Eq. (2) as printed with Eq. (3)'s e_m
    const double e_m = (1 + m.psi_a * m.rho_f / ((1 - m.psi_a) * m.rho_a)) * r.e;
    CHECK(r.phi_a == Approx((e_m - r.e) / (e_m * (1 + r.e))).epsilon(1e-13));
    // psi_a back from phi_a and e
    CHECK(coarse_mass_fraction(r.phi_a, r.e, m.rho_f, m.rho_a) == Approx(m.psi_a).epsilon(1e-14));
    CHECK(r.G == shear_modulus(p, m, State<double>(r.e, mean_effective_stress(r.stress))));
    st = PointState<double>::from_total_strain(r.stress, st.e_ref, r.eps_v);
  }
}

TEST_CASE("update: invalid states are refused with a named quantity, never thrown",
          "[fe][update][invalid]") {
  const auto p = params();
  const auto m = mixture();
  const V6 de = V6::Constant(1e-5);
  {  // tension
    V6 s = iso(-10e3);
    const auto r =
        hypoelastic_update(p, m, kRatio, PointState<double>::from_void_ratio(s, 0.5), de);
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.diagnostic.message(), Catch::Contains("p' at the start"));
  }
  {  // phi_a beyond phi_tilde: psi_a = 0.9 at e = 0.2 gives phi_a = 0.75 > 0.74
    const auto r = hypoelastic_update(p, mixture(0.9), kRatio,
                                      PointState<double>::from_void_ratio(iso(50e3), 0.2), de);
    CHECK_FALSE(r.ok());
    CHECK(r.diagnostic.status == Status::aggregate_sustained);
    CHECK_THAT(r.diagnostic.message(), Catch::Contains("phi_a"));
  }
  {  // an extension the stress cannot take: forward Euler and midpoint have no admissible p'_1
    V6 big = V6::Zero();
    big.head<3>().setConstant(5e-3);
    const auto st = PointState<double>::from_void_ratio(iso(10e3), 0.5);
    for (Integration rule : {Integration::forward_euler, Integration::midpoint}) {
      const auto r = hypoelastic_update(p, m, kRatio, st, big, rule);
      INFO(to_string(rule) << ": " << r.diagnostic.message());
      CHECK_FALSE(r.ok());
    }
    // backward Euler always has a root in (0, p'_0): it returns one, and it solves its equation
    const auto r = hypoelastic_update(p, m, kRatio, st, big, Integration::backward_euler);
    INFO(r.diagnostic.message());
    REQUIRE(r.ok());
    const double p1 = mean_effective_stress(r.stress);
    CHECK(p1 > 0.0);
    CHECK(p1 < 10e3);
    // residual of p1 = p0 - k G(e1, p1) tr, relative to p0. p1 = -tr(sigma1)/3 is a
    // cancellation (0.03 Pa from 1e4 Pa), carrying ~1e-12 Pa, and G ~ p^n amplifies that
    // relative error by n k G tr / p1 ~ 1e5, hence the tolerance.
    const double residual =
        p1 - (10e3 - kRatio.k_over_g * 15e-3 * shear_modulus(p, m, State<double>(r.e, p1)));
    CHECK(std::abs(residual) < 1e-9 * 10e3);
  }
  {  // NaN strain
    V6 bad = de;
    bad(2) = std::nan("");
    const auto r =
        hypoelastic_update(p, m, kRatio, PointState<double>::from_void_ratio(iso(10e3), 0.5), bad);
    CHECK_FALSE(r.ok());
  }
  {  // nu = 0.5 (K/G infinite)
    const auto r = hypoelastic_update(p, m, BulkShearRatio::from_poisson(0.5),
                                      PointState<double>::from_void_ratio(iso(10e3), 0.5), de);
    CHECK_FALSE(r.ok());
  }
}

TEST_CASE("update: the batched update equals the scalar one point by point", "[fe][batch]") {
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(9);
  const int n = 64;
  std::array<Eigen::ArrayXd, 6> s0, de;
  for (auto& a : s0) a.resize(n);
  for (auto& a : de) a.resize(n);
  Eigen::ArrayXd e_ref(n), eps_v(n);
  std::vector<V6> ss(n), dd(n);
  for (int i = 0; i < n; ++i) {
    ss[i] = random_stress(rng);
    dd[i] = random_strain(rng, 3e-4);
    for (int k = 0; k < 6; ++k) {
      s0[k](i) = ss[i](k);
      de[k](i) = dd[i](k);
    }
    e_ref(i) = 0.5 + 0.001 * i;
    eps_v(i) = 1e-4 * (i % 7);
  }
  for (Integration rule : kRules) {
    const auto b = hypoelastic_update_batch(p, m, kRatio, s0, e_ref, eps_v, de, rule);
    REQUIRE(b.diagnostic.ok());
    for (int i = 0; i < n; ++i) {
      const auto r = hypoelastic_update(
          p, m, kRatio, PointState<double>::from_total_strain(ss[i], e_ref(i), eps_v(i)), dd[i],
          rule);
      REQUIRE(r.ok());
      // Eigen's vectorised log/exp differ from std:: by an ulp or two: compare on the stress scale
      const double scale = r.stress.cwiseAbs().maxCoeff();
      for (int k = 0; k < 6; ++k)
        CHECK(b.stress[k](i) == Approx(r.stress(k)).epsilon(1e-14).margin(1e-14 * scale));
      CHECK(b.e(i) == r.e);
      CHECK(rel_max(b.tangent(i, kRatio), r.tangent) < 1e-13);
    }
  }
  // one bad point is named
  s0[0](17) = 1e6;
  s0[1](17) = 1e6;
  s0[2](17) = 1e6;
  const auto bad = hypoelastic_update_batch(p, m, kRatio, s0, e_ref, eps_v, de);
  CHECK_FALSE(bad.diagnostic.ok());
  CHECK(bad.diagnostic.index == 17);
}

#ifdef GAPSTIFF_HAVE_CERES
TEST_CASE("update: ceres::Jet derivatives equal DDSDDE", "[fe][jet]") {
  using J = ceres::Jet<double, 6>;
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(13);
  for (Integration rule : kRules) {
    const V6 s0 = random_stress(rng);
    const V6 de = random_strain(rng, 5e-4);
    Voigt6<J> sj = s0.cast<J>();
    Voigt6<J> dj;
    for (int i = 0; i < 6; ++i) dj(i) = J(de(i), i);
    const auto rj = hypoelastic_update(
        p, m, kRatio, PointState<J>::from_total_strain(sj, J(0.55), J(1e-3)), dj, rule);
    const auto rd = hypoelastic_update(
        p, m, kRatio, PointState<double>::from_total_strain(s0, 0.55, 1e-3), de, rule);
    REQUIRE(rj.ok());
    REQUIRE(rd.ok());
    M6 ad;
    for (int i = 0; i < 6; ++i) ad.row(i) = rj.stress(i).v.transpose();
    INFO(to_string(rule));
    CHECK(rel_max(rd.tangent, ad) < 1e-12);
  }
}
#endif

TEST_CASE("update: float scalars and float arrays agree with double", "[fe][float]") {
  const auto p = params();
  const auto m = mixture();
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial)
    for (Integration rule : kRules) {
      const V6 s0 = random_stress(rng);
      const V6 de = random_strain(rng, trial % 2 ? 1e-5 : 1e-4);
      INFO("trial " << trial << " rule " << to_string(rule));
      const auto rd =
          hypoelastic_update(p, m, kRatio, PointState<double>::from_void_ratio(s0, 0.55), de, rule);
      const auto rf = hypoelastic_update(
          p, m, kRatio, PointState<float>::from_void_ratio(s0.cast<float>(), 0.55f),
          Voigt6<float>(de.cast<float>()), rule);
      REQUIRE(rd.ok());
      REQUIRE(rf.ok());
      const V6 inc_d = rd.stress - s0;
      const V6 inc_f = (rf.stress.cast<double>() - s0);
      // float carries ~7 digits of a stress of 1e5 Pa: compare increments at that resolution
      CHECK((inc_f - inc_d).cwiseAbs().maxCoeff() <
            1e-6 * s0.cwiseAbs().maxCoeff() + 1e-4 * inc_d.cwiseAbs().maxCoeff());
      CHECK(rel_max(rf.tangent.cast<double>(), rd.tangent) < 1e-5);
      std::array<Eigen::ArrayXf, 6> sa, da;
      for (int k = 0; k < 6; ++k) {
        sa[k] = Eigen::ArrayXf::Constant(3, float(s0(k)));
        da[k] = Eigen::ArrayXf::Constant(3, float(de(k)));
      }
      const Eigen::ArrayXf e_ref = Eigen::ArrayXf::Constant(3, 0.55f);
      const Eigen::ArrayXf eps_v = Eigen::ArrayXf::Zero(3);
      const auto b = hypoelastic_update_batch(p, m, kRatio, sa, e_ref, eps_v, da, rule);
      REQUIRE(b.diagnostic.ok());
      for (int k = 0; k < 6; ++k)
        CHECK(b.stress[k](1) ==
              Approx(rf.stress(k)).epsilon(1e-5).margin(1e-6 * s0.cwiseAbs().maxCoeff()));
    }
}
