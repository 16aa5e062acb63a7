// The homogenized model (Eqs. 10-17): limits of the equations, and accuracy against an
// independent quad-precision evaluation, hard cases included.
#include <array>
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <limits>
#include <random>
#include <vector>

#include "reference.hpp"

using namespace gapstiff;

namespace {
constexpr double eps = DBL_EPSILON;

double G(const Preset& p, const ReferenceState& s) {
  return shear_modulus(p.parameters, Mixture{s.psi_a, s.rho_f, s.rho_a},
                       State<double>{s.e, s.sigma3, s.mu_sigma});
}

// Within k (1 + cond + |L|) ulps of the quad reference, cond the inputs' condition number and
// L = ln(G / (A sigma_r)) the exponent of the exp/log kernel (measured: up to 2.7 (1 + cond) in the
// soil range; the three-power form, also checked, stays within 1.3 (1 + cond) whatever L).
void check_accurate(const Preset& p, const ReferenceState& s, bool psi_exact = false,
                    double k = 3.0) {
  const double g = G(p, s);
  const ref_real ref = ref_shear_modulus(p.parameters, s);
  const double cond = condition_number(p.parameters, s, psi_exact);
  const double L =
      std::abs(std::log(static_cast<double>(ref) / (p.parameters.A * p.parameters.sigma_r)));
  CAPTURE(p.key, s.e, s.psi_a, s.sigma3, g, static_cast<double>(ref), cond, L);
  REQUIRE(std::isfinite(g));
  REQUIRE(g > 0.0);
  REQUIRE(std::abs(relative_error(g, ref)) <= k * (cond + L) * eps);
  const double g_powers = shear_modulus_from_powers_unchecked(
      p.parameters, Mixture{s.psi_a, s.rho_f, s.rho_a}, State<double>{s.e, s.sigma3, s.mu_sigma});
  REQUIRE(std::abs(relative_error(g_powers, ref)) <= 2.0 * cond * eps);
  // The array kernel (packets of doubles, three logarithms from one division), same bound.
  const auto one = [](double x) { return Eigen::ArrayXd::Constant(1, x); };
  const Eigen::ArrayXd g_array =
      shear_modulus(p.parameters, Mixture{s.psi_a, s.rho_f, s.rho_a},
                    State<Eigen::ArrayXd>{one(s.e), one(s.sigma3), one(s.mu_sigma)});
  CAPTURE(g_array(0));
  REQUIRE(std::abs(relative_error(g_array(0), ref)) <= k * (cond + L) * eps);
}
}  // namespace

TEST_CASE("psi_a = 0 gives G = G_m exactly (Eq. 15: xi = 1)", "[model][limits]") {
  for (const Preset& p : presets::table2) {
    for (double e : {0.4, 0.6, 0.9}) {
      for (double s3 : {50e3, 100e3, 200e3}) {
        const double g =
            shear_modulus(p.parameters, Mixture{0.0, p.rho_f, p.rho_a}, State<double>{e, s3});
        CHECK(g == matrix_shear_modulus(p.parameters, e, s3));
      }
    }
  }
}

TEST_CASE("G follows Eq. (10): a power law in sigma3 with exponent n, and in e_m with -alpha",
          "[model][limits]") {
  for (const Preset& p : presets::table2) {
    const Mixture m{0.2, p.rho_f, p.rho_a};
    const double g1 = shear_modulus(p.parameters, m, State<double>{0.55, 100e3});
    const double g2 = shear_modulus(p.parameters, m, State<double>{0.55, 400e3});
    CHECK(std::log(g2 / g1) / std::log(4.0) == Approx(p.parameters.n).epsilon(1e-12));
    // mu_sigma scales the matrix stress: mu^n.
    const double g3 = shear_modulus(p.parameters, m, State<double>{0.55, 100e3, 0.8});
    CHECK(g3 / g1 == Approx(std::pow(0.8, p.parameters.n)).epsilon(1e-14));
    // Without aggregates, G_m ~ e^-alpha.
    const double h1 = matrix_shear_modulus(p.parameters, 0.5, 100e3);
    const double h2 = matrix_shear_modulus(p.parameters, 0.8, 100e3);
    CHECK(std::log(h2 / h1) / std::log(0.8 / 0.5) == Approx(-p.parameters.alpha).epsilon(1e-12));
  }
}

TEST_CASE("ln G equals the log of G, and the pieces multiply", "[model]") {
  for (const Preset& p : presets::table2) {
    const Mixture m{0.3, p.rho_f, p.rho_a};
    const State<double> s{0.5, 150e3};
    const Evaluation ev = evaluate(p.parameters, m, s);
    CHECK(ev.G == Approx(ev.G_m * ev.xi).epsilon(2 * eps));
    CHECK(log_shear_modulus(p.parameters, m, s) == Approx(std::log(ev.G)).epsilon(4 * eps));
    CHECK(ev.e_m == Approx(matrix_void_ratio(0.5, 0.3, p.rho_f, p.rho_a)).epsilon(eps));
    CHECK(ev.regime == Regime::matrix_sustained);
  }
}

TEST_CASE("Accuracy against quad precision over random valid states", "[model][accuracy]") {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (const Preset& p : presets::table2) {
    for (int i = 0; i < 20000; ++i) {
      ReferenceState s{0.3 + 0.8 * U(rng), 0.0, p.rho_f, p.rho_a, std::pow(10.0, 8.0 * U(rng)),
                       0.5 + 0.5 * U(rng)};
      s.psi_a = 0.95 * U(rng);
      if (ref_coarse_volume_fraction(s) >= 0.999 * p.parameters.phi_tilde) continue;
      check_accurate(p, s);
    }
  }
}

TEST_CASE("Hard cases: tiny and extreme fractions, the pole, stresses from 1 Pa to 100 MPa",
          "[model][accuracy][hard]") {
  for (const Preset& p : presets::table2) {
    const Parameters<double>& q = p.parameters;
    // phi_a = 0, 1e-300, phi_tilde (1 - 1e-12), directly in Eq. (16): exact ends.
    CHECK(structure_variable(0.0, q.eta, q.phi_tilde) == 1.0);
    CHECK(structure_variable(1e-300, q.eta, q.phi_tilde) == 1.0);
    CHECK(log_structure_variable(1e-300, q.eta, q.phi_tilde) ==
          Approx(q.eta * 1e-300 / q.phi_tilde).epsilon(4 * eps));
    const double phi_near = q.phi_tilde * (1.0 - 1e-12);
    const ref_real xi_ref = ref_pow(
        ref_real(q.phi_tilde) / (ref_real(q.phi_tilde) - ref_real(phi_near)), ref_real(q.eta));
    CHECK(std::abs(relative_error(structure_variable(phi_near, q.eta, q.phi_tilde), xi_ref)) <=
          4 * eps);
    // Tiny psi_a (1e-15) and psi_a close to 1 (where phi_a stays below phi_tilde).
    check_accurate(p, ReferenceState{0.6, 1e-15, p.rho_f, p.rho_a, 100e3, 1.0});
    check_accurate(p, ReferenceState{0.6, 1e-300, p.rho_f, p.rho_a, 100e3, 1.0});
    // A coarse share just below the pole: phi_a = phi_tilde (1 - 1e-9) via psi_a.
    {
      const double e = 0.5;
      const double share = q.phi_tilde * (1.0 - 1e-9) * (1.0 + e);
      if (share < 1.0) {
        const double psi = coarse_mass_fraction(q.phi_tilde * (1.0 - 1e-9), e, p.rho_f, p.rho_a);
        check_accurate(p, ReferenceState{e, psi, p.rho_f, p.rho_a, 100e3, 1.0});
      }
    }
    // psi_a -> 1 with a void ratio large enough to stay matrix-sustained.
    for (double psi : {1.0 - 1e-6, 1.0 - 1e-12}) {
      const double e = 2.0 / q.phi_tilde;  // phi_a = share / (1 + e) < phi_tilde / 2
      check_accurate(p, ReferenceState{e, psi, p.rho_f, p.rho_a, 100e3, 1.0}, true);
    }
    // Stresses over eight decades.
    for (double s3 : {1.0, 10.0, 1e3, 1e5, 1e6, 1e7, 1e8}) {
      check_accurate(p, ReferenceState{0.55, 0.25, p.rho_f, p.rho_a, s3, 1.0});
    }
  }
}

TEST_CASE("The analytic gradient equals central finite differences", "[model][gradient]") {
  for (const Preset& p : presets::table2) {
    const Mixture m{0.3, p.rho_f, p.rho_a};
    for (double e : {0.45, 0.6, 0.8}) {
      for (double s3 : {50e3, 200e3}) {
        const auto g = shear_modulus_gradient(p.parameters, m, State<double>{e, s3});
        const double he = 1e-6 * e, hs = 1e-6 * s3;
        const double fd_e = (shear_modulus(p.parameters, m, State<double>{e + he, s3}) -
                             shear_modulus(p.parameters, m, State<double>{e - he, s3})) /
                            (2 * he);
        const double fd_s = (shear_modulus(p.parameters, m, State<double>{e, s3 + hs}) -
                             shear_modulus(p.parameters, m, State<double>{e, s3 - hs})) /
                            (2 * hs);
        CAPTURE(p.key, e, s3);
        CHECK(g.dG_de == Approx(fd_e).epsilon(1e-7));
        CHECK(g.dG_dsigma3 == Approx(fd_s).epsilon(1e-7));
        CHECK(g.dlnG_de == Approx(g.dG_de / g.G).epsilon(1e-14));
        CHECK(g.dlnG_dsigma3 * s3 == Approx(p.parameters.n).epsilon(1e-14));
      }
    }
  }
}

TEST_CASE("Regime: phi_a above phi_hat is flagged, not refused", "[model][structure]") {
  const Preset& p = presets::dem_spherical;
  Mixture m{0.5, p.rho_f, p.rho_a};
  m.e_max_a = 1.5;                                                              // phi_hat = 0.4
  const Evaluation low = evaluate(p.parameters, m, State<double>{0.9, 100e3});  // phi = 0.263
  CHECK(low.phi_hat == Approx(0.4).epsilon(1e-15));
  CHECK(low.regime == Regime::matrix_sustained);
  m.psi_a = 0.7;
  const Evaluation high = evaluate(p.parameters, m, State<double>{0.4, 100e3});  // phi = 0.5
  CHECK(high.regime == Regime::transitional);
  CHECK(std::isfinite(high.G));
  CHECK(classify_structure(0.8, 0.4, 0.74) == Regime::aggregate_sustained);
}

TEST_CASE("Array kernel: every element within the bound, whatever the length and its place",
          "[model][accuracy][eigen]") {
  // Lengths around the packet sizes (2, 4, 8 doubles), so that full packets and the padded last
  // one are both exercised; each element must not depend on where in the array it sits.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (const Preset& p : presets::table2) {
    const Parameters<double>& q = p.parameters;
    const double psi = 0.6;
    const Mixture m{psi, p.rho_f, p.rho_a};
    const double share = psi * p.rho_f / (psi * p.rho_f + (1 - psi) * p.rho_a);
    const double e_pole = share / q.phi_tilde - 1.0;  // phi_a = phi_tilde here
    for (int n : {1, 2, 3, 5, 7, 8, 9, 15, 17, 64, 257}) {
      Eigen::ArrayXd e(n), s3(n), mu(n);
      for (int i = 0; i < n; ++i) {
        // every third state within 1e-10..1e-2 of the pole, the others across the range
        const double gap = i % 3 == 0 ? std::pow(10.0, -10.0 + 8.0 * U(rng)) : 0.05 + U(rng);
        e(i) = std::max(e_pole, 0.2) * (1.0 + gap);
        s3(i) = std::pow(10.0, 8.0 * U(rng));
        mu(i) = 0.5 + 0.5 * U(rng);
      }
      const Eigen::ArrayXd g = shear_modulus_unchecked(q, m, State<Eigen::ArrayXd>{e, s3, mu});
      const Eigen::ArrayXd g_reversed = shear_modulus_unchecked(
          q, m, State<Eigen::ArrayXd>{e.reverse(), s3.reverse(), mu.reverse()});
      for (int i = 0; i < n; ++i) {
        const ReferenceState s{e(i), psi, p.rho_f, p.rho_a, s3(i), mu(i)};
        const ref_real ref = ref_shear_modulus(q, s);
        const double cond = condition_number(q, s);
        const double L = std::abs(std::log(static_cast<double>(ref) / (q.A * q.sigma_r)));
        CAPTURE(p.key, n, i, e(i), s3(i), g(i), static_cast<double>(ref), cond, L);
        REQUIRE(std::abs(relative_error(g(i), ref)) <= 3.0 * (cond + L) * eps);
        REQUIRE(g_reversed(n - 1 - i) == g(i));
      }
    }
  }
}

TEST_CASE("Array kernel: states outside the domain give NaN unchecked, and a named error checked",
          "[model][errors][eigen]") {
  const Preset& p = presets::dem_natural;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Mixture m{0.6, p.rho_f, p.rho_a};
  const double e_pole = 0.6 / p.parameters.phi_tilde - 1.0;  // equal densities: share = psi_a
  REQUIRE(p.rho_f == p.rho_a);
  // one bad value per element, in each of the three inputs, amid valid states
  const std::vector<std::array<double, 3>> bad{
      {-0.1, 1e5, 1.0}, {0.0, 1e5, 1.0}, {nan, 1e5, 1.0},    {inf, 1e5, 1.0},
      {0.8, -1.0, 1.0}, {0.8, 0.0, 1.0}, {0.8, nan, 1.0},    {0.8, inf, 1.0},
      {0.8, 1e5, -1.0}, {0.8, 1e5, nan}, {e_pole, 1e5, 1.0}, {0.5 * e_pole, 1e5, 1.0}};
  for (std::size_t k = 0; k < bad.size(); ++k) {
    const int n = 11;
    const int at = static_cast<int>(k) % n;
    Eigen::ArrayXd e = Eigen::ArrayXd::Constant(n, 0.8), s3 = Eigen::ArrayXd::Constant(n, 1e5),
                   mu = Eigen::ArrayXd::Ones(n);
    e(at) = bad[k][0];
    s3(at) = bad[k][1];
    mu(at) = bad[k][2];
    CAPTURE(k, bad[k][0], bad[k][1], bad[k][2]);
    const State<Eigen::ArrayXd> states{e, s3, mu};
    const Eigen::ArrayXd g = shear_modulus_unchecked(p.parameters, m, states);
    const double good = shear_modulus(p.parameters, m, State<double>{0.8, 1e5});
    for (int i = 0; i < n; ++i) {
      if (i == at) {
        REQUIRE(std::isnan(g(i)));
      } else {
        REQUIRE(g(i) == Approx(good).epsilon(4 * eps));
      }
    }
    const Outcome<Eigen::ArrayXd> checked = try_shear_modulus(p.parameters, m, states);
    REQUIRE_FALSE(checked.ok());
    REQUIRE(checked.diagnostic.index == at);
  }
}

TEST_CASE("Checked arrays accept exactly the states the element-wise checks accept, at the pole",
          "[model][errors][eigen]") {
  // The array fast path of check_inputs tests all states in one pass; whatever it accepts, the
  // detailed checks (and the scalar path) must accept too, ulp by ulp across phi_a = phi_tilde.
  for (const Preset& p : presets::table2) {
    const Parameters<double>& q = p.parameters;
    const Mixture m{0.9, p.rho_f, p.rho_a};
    const double share = aggregate_solid_share_unchecked(m.psi_a, m.rho_f, m.rho_a);
    const double e_pole = share / q.phi_tilde - 1.0;
    REQUIRE(e_pole > 0);
    // steps of half an ulp of 1 + e, so that phi_a = share / (1 + e) moves ulp by ulp
    const double step = 0.5 * eps * (1.0 + e_pole);
    int accepted = 0;
    for (int k = 0; k < 80; ++k) {
      const double e = e_pole + (k - 40) * step;
      const bool below =
          coarse_volume_fraction_unchecked(e, m.psi_a, m.rho_f, m.rho_a) < q.phi_tilde;
      accepted += below;
      const State<Eigen::ArrayXd> one{Eigen::ArrayXd::Constant(1, e),
                                      Eigen::ArrayXd::Constant(1, 1e5)};
      CAPTURE(p.key, k, e, below);
      CHECK(check_inputs(q, m, one).ok() == below);
      CHECK(check_inputs(q, m, State<double>{e, 1e5}).ok() == below);
      // and among valid neighbours: the array is refused exactly when this state is
      Eigen::ArrayXd many = Eigen::ArrayXd::Constant(9, 2.0 * e_pole + 0.5);
      many(4) = e;
      const Diagnostic d =
          check_inputs(q, m, State<Eigen::ArrayXd>{many, Eigen::ArrayXd::Constant(9, 1e5)});
      CHECK(d.ok() == below);
      if (!below) CHECK(d.index == 4);
    }
    CHECK((accepted > 0 && accepted < 80));  // the scan crossed the pole
  }
}

TEST_CASE("Views: states read in place from caller memory, G written in place, refusals by index",
          "[model][eigen][view]") {
  // The states sit in the middle of larger buffers (every offset, so any alignment); G goes into
  // the middle of another with guard values around it, which must stay untouched.
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Preset& p = presets::gonzalez_hurtado_newson;
  const Mixture m{0.4, p.rho_f, p.rho_a};
  const double guard = -12345.0;
  for (int offset = 0; offset < 9; ++offset) {
    for (int n : {0, 1, 3, 8, 19, 300}) {
      std::vector<double> e(n + 2 * offset + 1), s3(e.size()), mu(e.size());
      for (std::size_t i = 0; i < e.size(); ++i) {
        e[i] = 0.45 + 0.4 * U(rng);
        s3[i] = std::pow(10.0, 3.0 + 4.0 * U(rng));
        mu[i] = 0.5 + U(rng);
      }
      std::vector<double> out(e.size() + 2, guard);
      const StateView<double> view{ConstArrayView<double>(e.data() + offset, n),
                                   ConstArrayView<double>(s3.data() + offset, n),
                                   ConstArrayView<double>(mu.data() + offset, n)};
      shear_modulus(p.parameters, m, view, ArrayView<double>(out.data() + offset + 1, n));
      for (std::size_t i = 0; i < out.size(); ++i) {
        const auto k = static_cast<long>(i) - offset - 1;
        CAPTURE(offset, n, i);
        if (k < 0 || k >= n) {
          REQUIRE(out[i] == guard);
          continue;
        }
        const auto j = static_cast<std::size_t>(k + offset);
        const ReferenceState s{e[j], m.psi_a, m.rho_f, m.rho_a, s3[j], mu[j]};
        const ref_real ref = ref_shear_modulus(p.parameters, s);
        const double L =
            std::abs(std::log(static_cast<double>(ref) / (p.parameters.A * p.parameters.sigma_r)));
        REQUIRE(std::abs(relative_error(out[i], ref)) <=
                3.0 * (condition_number(p.parameters, s) + L) * eps);
      }
      // the float path over the same states
      std::vector<float> ef(e.begin(), e.end()), s3f(s3.begin(), s3.end()),
          muf(mu.begin(), mu.end());
      std::vector<float> outf(e.size());
      const Parameters<float> pf = p.parameters.cast<float>();
      shear_modulus(pf, m,
                    StateView<float>{ConstArrayView<float>(ef.data() + offset, n),
                                     ConstArrayView<float>(s3f.data() + offset, n),
                                     ConstArrayView<float>(muf.data() + offset, n)},
                    ArrayView<float>(outf.data() + offset, n));
      for (int k = 0; k < n; ++k) {
        const auto j = static_cast<std::size_t>(k + offset);
        const ReferenceState s{ef[j], m.psi_a, m.rho_f, m.rho_a, s3f[j], muf[j]};
        REQUIRE(std::abs(relative_error(outf[j], ref_shear_modulus(p.parameters, s))) < 1e-5);
      }
    }
  }
  // A refusal names the element of the view, as for an owned array.
  std::vector<double> e(40, 0.6), s3(40, 1e5), mu(40, 1.0), out(40);
  s3[37] = -2.0;
  const StateView<double> view{ConstArrayView<double>(e.data() + 5, 35),
                               ConstArrayView<double>(s3.data() + 5, 35),
                               ConstArrayView<double>(mu.data() + 5, 35)};
  const Diagnostic d = try_shear_modulus(p.parameters, m, view, ArrayView<double>(out.data(), 35));
  REQUIRE(d.message() == "gapstiff: sigma3[32] = -2 is out of range; allowed: finite and > 0");
  REQUIRE_THROWS_WITH(shear_modulus(p.parameters, m, view, ArrayView<double>(out.data(), 35)),
                      d.message());
  // phi_a beyond phi_tilde is found by the element-wise checks behind the one-pass test
  e[20] = 0.01;
  s3[37] = 1e5;
  const Diagnostic pole = try_shear_modulus(p.parameters, Mixture{0.9, p.rho_f, p.rho_a}, view,
                                            ArrayView<double>(out.data(), 35));
  REQUIRE(pole.status == Status::aggregate_sustained);
  REQUIRE(pole.index == 15);
}

TEST_CASE("Checked float arrays accept exactly the states the element-wise checks accept",
          "[model][errors][eigen]") {
  // The float states' one-pass test forms phi_a in float as the detailed checks do; scan e ulp
  // by ulp (of float) across the pole, alone and among valid neighbours.
  for (const Preset& p : presets::table2) {
    const Parameters<float> q = p.parameters.cast<float>();
    const Mixture m{0.9, p.rho_f, p.rho_a};
    const double share = aggregate_solid_share_unchecked(m.psi_a, m.rho_f, m.rho_a);
    float e = static_cast<float>(share / static_cast<double>(q.phi_tilde) - 1.0);
    for (int k = 0; k < 40; ++k) e = std::nextafter(e, 0.0F);
    int accepted = 0;
    for (int k = 0; k < 80; ++k, e = std::nextafter(e, 1.0F)) {
      const Eigen::ArrayXf one = Eigen::ArrayXf::Constant(1, e);
      const float phi = coarse_volume_fraction_unchecked(one, m.psi_a, m.rho_f, m.rho_a)(0);
      const bool below = phi < q.phi_tilde;
      accepted += below;
      CAPTURE(p.key, k, e, phi, below);
      const Eigen::ArrayXf s3 = Eigen::ArrayXf::Constant(1, 1e5F);
      CHECK(check_inputs(q, m, State<Eigen::ArrayXf>{one, s3}).ok() == below);
      Eigen::ArrayXf many = Eigen::ArrayXf::Constant(9, 2.0F * e + 0.5F);
      many(4) = e;
      const Diagnostic d =
          check_inputs(q, m, State<Eigen::ArrayXf>{many, Eigen::ArrayXf::Constant(9, 1e5F)});
      CHECK(d.ok() == below);
      if (!below) CHECK(d.index == 4);
    }
    CHECK((accepted > 0 && accepted < 80));
  }
}

TEST_CASE("Array paths: a state's value does not depend on its place or the memory's alignment",
          "[model][eigen][view]") {
  // The same states as one array, reversed, at every offset of a buffer (misaligned inputs and
  // outputs) and one at a time: bit-identical results, for the float path, the double packet
  // kernel, and ln G (Eigen's array functions, block by block).
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Preset& p = presets::ruan_et_al;
  const Mixture m{0.3, p.rho_f, p.rho_a};
  const int n = 307;  // a whole block of 256 and a remainder of 51: not whole packets
  std::vector<double> e(n), s3(n), mu(n);
  for (int i = 0; i < n; ++i) {
    e[static_cast<std::size_t>(i)] = 0.4 + 0.6 * U(rng);
    s3[static_cast<std::size_t>(i)] = std::pow(10.0, 3.0 + 4.0 * U(rng));
    mu[static_cast<std::size_t>(i)] = 0.5 + U(rng);
  }
  const auto check = [&](auto scalar, auto evaluate) {
    using S = decltype(scalar);
    const std::vector<S> es(e.begin(), e.end()), s3s(s3.begin(), s3.end()),
        mus(mu.begin(), mu.end());
    std::vector<S> whole(n);
    evaluate(es.data(), s3s.data(), mus.data(), whole.data(), n);
    for (int offset = 1; offset < 17; ++offset) {
      std::vector<S> ein(n + 17), s3in(n + 17), muin(n + 17), out(n + 17);
      std::copy(es.begin(), es.end(), ein.begin() + offset);
      std::copy(s3s.begin(), s3s.end(), s3in.begin() + offset);
      std::copy(mus.begin(), mus.end(), muin.begin() + offset);
      evaluate(ein.data() + offset, s3in.data() + offset, muin.data() + offset,
               out.data() + 17 - offset, n);
      for (int i = 0; i < n; ++i) {
        CAPTURE(offset, i);
        REQUIRE(out[static_cast<std::size_t>(17 - offset + i)] ==
                whole[static_cast<std::size_t>(i)]);
      }
    }
    for (int i = 0; i < n; ++i) {
      S one;
      const auto k = static_cast<std::size_t>(i);
      evaluate(&es[k], &s3s[k], &mus[k], &one, 1);
      CAPTURE(i);
      REQUIRE(one == whole[k]);
    }
  };
  const auto G = [&](const auto* x, const auto* y, const auto* z, auto* out, int len) {
    using S = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
    const auto q = p.parameters.cast<S>();
    shear_modulus(q, m,
                  StateView<S>{ConstArrayView<S>(x, len), ConstArrayView<S>(y, len),
                               ConstArrayView<S>(z, len)},
                  ArrayView<S>(out, len));
  };
  check(0.0F, G);
  check(0.0, G);
  check(0.0, [&](const double* x, const double* y, const double* z, double* out, int len) {
    const Eigen::ArrayXd lg =
        log_shear_modulus(p.parameters, m,
                          State<Eigen::ArrayXd>{Eigen::Map<const Eigen::ArrayXd>(x, len),
                                                Eigen::Map<const Eigen::ArrayXd>(y, len),
                                                Eigen::Map<const Eigen::ArrayXd>(z, len)});
    Eigen::Map<Eigen::ArrayXd>(out, len) = lg;
  });
}
