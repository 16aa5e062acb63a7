// Property tests: physical monotonicity and consistency over thousands of seeded random valid
// states (each GENERATE value is one seed, so a failure names a reproducible state).
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <gapstiff/gapstiff.hpp>
#include <random>
#include <thread>
#include <vector>

using namespace gapstiff;

namespace {
struct RandomCase {
  Parameters<double> p;
  Mixture m;
  State<double> s;
};

// A random valid parameter set, mixture and state (matrix-sustained: phi_a < 0.95 phi_tilde).
RandomCase random_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (;;) {
    RandomCase c{
        Parameters<double>{1.0 + 2000.0 * U(rng), 5.0 * U(rng), U(rng), 4.0 * U(rng),
                           0.3 + 0.6 * U(rng), 100e3},
        Mixture{0.7 * U(rng), 1500.0 + 2000.0 * U(rng), 1500.0 + 2000.0 * U(rng)},
        State<double>{0.2 + 1.2 * U(rng), std::pow(10.0, 1.0 + 6.0 * U(rng)), 0.3 + 0.7 * U(rng)}};
    const double phi = coarse_volume_fraction(c.s.e, c.m.psi_a, c.m.rho_f, c.m.rho_a);
    if (phi < 0.95 * c.p.phi_tilde) return c;
  }
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST_CASE("Properties: G grows with sigma3 and with phi_a, falls with e_m, xi >= 1",
          "[properties]") {
  const auto seed = GENERATE(range(0, 3000));
  const RandomCase c = random_case(static_cast<std::uint64_t>(seed));
  CAPTURE(seed);
  const double g = shear_modulus(c.p, c.m, c.s);
  REQUIRE(std::isfinite(g));
  REQUIRE(g > 0.0);
  // sigma3 up by 10 %: G up by exactly 1.1^n (>= for n = 0).
  State<double> up = c.s;
  up.sigma3 *= 1.1;
  REQUIRE(shear_modulus(c.p, c.m, up) >= g);
  if (c.p.n > 1e-3) REQUIRE(shear_modulus(c.p, c.m, up) > g);
  // At a fixed matrix state (e_m, sigma3), more aggregates never soften: G = xi(phi_a) G_m.
  const double e_m = matrix_void_ratio(c.s.e, c.m.psi_a, c.m.rho_f, c.m.rho_a);
  const double phi = coarse_volume_fraction(c.s.e, c.m.psi_a, c.m.rho_f, c.m.rho_a);
  const double g_m = matrix_shear_modulus(c.p, e_m, c.s.sigma3, c.s.mu_sigma);
  const double xi = structure_variable(phi, c.p.eta, c.p.phi_tilde);
  REQUIRE(xi >= 1.0);
  // Same value, different arithmetic (one exponential vs a product of factors): agreement to the
  // rounding of the exponent, a few ulps times its size and the conditioning.
  const double exponent = std::abs(std::log(g / (c.p.A * c.p.sigma_r)));
  const double cond = 1.0 + c.p.alpha + c.p.n + c.p.eta * phi / (c.p.phi_tilde - phi);
  REQUIRE(g == Approx(xi * g_m).epsilon(4 * (cond + exponent) * DBL_EPSILON));
  const double phi_more = phi + 0.5 * (c.p.phi_tilde - phi);
  REQUIRE(structure_variable(phi_more, c.p.eta, c.p.phi_tilde) >= xi);
  // A looser matrix is softer (alpha >= 0).
  REQUIRE(matrix_shear_modulus(c.p, 1.05 * e_m, c.s.sigma3, c.s.mu_sigma) <= g_m);
  // psi_a = 0 gives G = G_m exactly.
  const Mixture pure{0.0, c.m.rho_f, c.m.rho_a};
  REQUIRE(shear_modulus(c.p, pure, c.s) ==
          matrix_shear_modulus(c.p, c.s.e, c.s.sigma3, c.s.mu_sigma));
}

TEST_CASE("Properties: the phase relations agree in every direction", "[properties][phase]") {
  const auto seed = GENERATE(range(0, 3000));
  const RandomCase c = random_case(1000000 + static_cast<std::uint64_t>(seed));
  CAPTURE(seed);
  const double e = c.s.e;
  const Mixture& m = c.m;
  // e -> e_m -> phi_a -> psi_a -> e
  const double e_m = matrix_void_ratio(e, m.psi_a, m.rho_f, m.rho_a);
  const double phi = coarse_volume_fraction_from_void_ratios(e, e_m);
  REQUIRE(
      phi ==
      Approx(coarse_volume_fraction(e, m.psi_a, m.rho_f, m.rho_a)).epsilon(1e-12).margin(1e-15));
  REQUIRE(coarse_mass_fraction(phi, e, m.rho_f, m.rho_a) ==
          Approx(m.psi_a).epsilon(1e-12).margin(1e-15));
  REQUIRE(void_ratio_from_matrix(e_m, phi) == Approx(e).epsilon(1e-12));
  REQUIRE(matrix_void_ratio_from_fraction(e, phi) == Approx(e_m).epsilon(1e-12));
  // Volumes: with V_f = 1, V_a = r, V_v = e (1 + r): Eq. (1) gives the same phi_a, and the
  // matrix void ratio V_v / V_f is e_m.
  const double r = solid_volume_ratio(m.psi_a, m.rho_f, m.rho_a);
  const double V_v = e * (1.0 + r);
  REQUIRE(coarse_volume_fraction_from_volumes(r, 1.0, V_v) ==
          Approx(phi).epsilon(1e-12).margin(1e-15));
  REQUIRE(V_v / 1.0 == Approx(e_m).epsilon(1e-12));
  // Eq. (4) keeps the solids: a compression then the opposite extension returns e.
  const double e2 = void_ratio_after_volumetric_strain(e, 0.01);
  REQUIRE(void_ratio_after_volumetric_strain(e2, -0.01) == Approx(e).epsilon(1e-14));
}

TEST_CASE("Properties: float agrees with double to float precision", "[properties][types]") {
  const auto seed = GENERATE(range(0, 2000));
  const RandomCase c = random_case(2000000 + static_cast<std::uint64_t>(seed));
  CAPTURE(seed);
  const Parameters<float> pf = c.p.cast<float>();
  const State<float> sf{static_cast<float>(c.s.e), static_cast<float>(c.s.sigma3),
                        static_cast<float>(c.s.mu_sigma)};
  // Reference: double evaluation at the float-rounded inputs, so only arithmetic differs.
  const Parameters<double> pr = pf.cast<double>();
  const State<double> sr{static_cast<double>(sf.e), static_cast<double>(sf.sigma3),
                         static_cast<double>(sf.mu_sigma)};
  const double ref = shear_modulus(pr, c.m, sr);
  const double phi = coarse_volume_fraction(sr.e, c.m.psi_a, c.m.rho_f, c.m.rho_a);
  const double cond = 1.0 + pr.alpha + pr.n + pr.eta * phi / (pr.phi_tilde - phi);
  REQUIRE(std::abs(shear_modulus(pf, c.m, sf) / ref - 1.0) <= 4.0 * cond * FLT_EPSILON);
}

TEST_CASE("Properties: results are bit-identical across calls and threads", "[properties]") {
  std::vector<RandomCase> cases;
  for (std::uint64_t i = 0; i < 2000; ++i) cases.push_back(random_case(3000000 + i));
  auto run = [&](std::vector<double>& out) {
    out.resize(cases.size());
    for (std::size_t i = 0; i < cases.size(); ++i) {
      out[i] = shear_modulus(cases[i].p, cases[i].m, cases[i].s);
    }
  };
  std::vector<double> first, second, t1, t2;
  run(first);
  run(second);
  std::thread a([&] { run(t1); });
  std::thread b([&] { run(t2); });
  a.join();
  b.join();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    REQUIRE(same_bits(first[i], second[i]));
    REQUIRE(same_bits(first[i], t1[i]));
    REQUIRE(same_bits(first[i], t2[i]));
  }
}
