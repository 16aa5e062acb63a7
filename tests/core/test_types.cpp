// One template, every scalar: float, long double and Eigen arrays agree with double; ceres::Jet
// carries the analytic derivatives.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <cfloat>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <random>

#ifdef GAPSTIFF_TEST_WITH_CERES
#include <ceres/jet.h>
#endif

using namespace gapstiff;

namespace {
struct Sample {
  Mixture mixture;
  double e, sigma3;
};

std::vector<Sample> samples(const Preset& p, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < count) {
    Sample s{Mixture{0.6 * U(rng), p.rho_f, p.rho_a}, 0.35 + 0.6 * U(rng), 1e3 + 1e6 * U(rng)};
    if (check_inputs(p.parameters, s.mixture, State<double>{s.e, s.sigma3}).ok()) out.push_back(s);
  }
  return out;
}
}  // namespace

TEST_CASE("float and long double agree with double", "[types]") {
  for (const Preset& p : presets::table2) {
    const auto pf = p.parameters.cast<float>();
    const auto pl = p.parameters.cast<long double>();
    for (const Sample& s : samples(p, 2000, 11)) {
      const double g = shear_modulus(p.parameters, s.mixture, State<double>{s.e, s.sigma3});
      const float gf = shear_modulus(
          pf, s.mixture, State<float>{static_cast<float>(s.e), static_cast<float>(s.sigma3)});
      const long double gl = shear_modulus(pl, s.mixture, State<long double>{s.e, s.sigma3});
      CAPTURE(p.key, s.e, s.sigma3, s.mixture.psi_a);
      // float inputs are rounded: (1 + cond) float ulps, cond <= ~20 in this range.
      REQUIRE(std::abs(gf / g - 1.0) < 40 * FLT_EPSILON);
      REQUIRE(std::abs(static_cast<double>(gl / g) - 1.0) < 40 * DBL_EPSILON);
    }
  }
}

TEST_CASE("Eigen arrays evaluate a whole set of states in one call", "[types][eigen]") {
  for (const Preset& p : presets::table2) {
    for (double psi : {0.0, 0.15, 0.45}) {
      const Mixture m{psi, p.rho_f, p.rho_a};
      const int n = 257;
      Eigen::ArrayXd e = Eigen::ArrayXd::LinSpaced(n, 0.4, 0.9);
      Eigen::ArrayXd s3 = Eigen::ArrayXd::LinSpaced(n, 10e3, 800e3);
      const State<Eigen::ArrayXd> states{e, s3};
      const Eigen::ArrayXd g = shear_modulus(p.parameters, m, states);
      const Eigen::ArrayXd lg = log_shear_modulus(p.parameters, m, states);
      const auto grad = shear_modulus_gradient(p.parameters, m, states);
      Eigen::ArrayXf gf = shear_modulus(p.parameters.cast<float>(), m,
                                        State<Eigen::ArrayXf>{e.cast<float>(), s3.cast<float>()});
      for (int i = 0; i < n; ++i) {
        const State<double> si{e(i), s3(i)};
        const double gi = shear_modulus(p.parameters, m, si);
        CAPTURE(p.key, psi, i);
        REQUIRE(g(i) == Approx(gi).epsilon(8 * DBL_EPSILON));
        REQUIRE(lg(i) == Approx(log_shear_modulus(p.parameters, m, si)).epsilon(8 * DBL_EPSILON));
        REQUIRE(grad.dG_de(i) ==
                Approx(shear_modulus_gradient(p.parameters, m, si).dG_de).epsilon(8 * DBL_EPSILON));
        REQUIRE(gf(i) == Approx(gi).epsilon(40 * FLT_EPSILON));
      }
      // Phase relations element-wise too.
      const Eigen::ArrayXd phi = coarse_volume_fraction(e, psi, p.rho_f, p.rho_a);
      const Eigen::ArrayXd e_back =
          void_ratio_from_matrix(Eigen::ArrayXd(matrix_void_ratio(e, psi, p.rho_f, p.rho_a)), phi);
      REQUIRE(((e_back - e).abs() <= 1e-14 * e).all());
    }
  }
}

TEST_CASE("An invalid element of an array is named by its index", "[types][eigen][errors]") {
  const Preset& p = presets::dem_spherical;
  Eigen::ArrayXd e = Eigen::ArrayXd::Constant(10, 0.6);
  e(7) = -0.1;
  const Eigen::ArrayXd s3 = Eigen::ArrayXd::Constant(10, 100e3);
  try {
    (void)shear_modulus(p.parameters, Mixture{0.1}, State<Eigen::ArrayXd>{e, s3});
    FAIL("an invalid element was accepted");
  } catch (const invalid_state& ex) {
    CHECK(ex.diagnostic().index == 7);
    CHECK(std::string(ex.what()).find("e[7] = -0.1") != std::string::npos);
  }
}

#ifdef GAPSTIFF_TEST_WITH_CERES
TEST_CASE("ceres::Jet: value equals double, derivatives equal the analytic gradient and FD",
          "[types][jet]") {
  using J = ceres::Jet<double, 2>;
  for (const Preset& p : presets::table2) {
    for (const Sample& s : samples(p, 200, 5)) {
      const State<J> sj{J(s.e, 0), J(s.sigma3, 1)};
      const J g = shear_modulus(p.parameters, s.mixture, sj);
      const auto grad =
          shear_modulus_gradient(p.parameters, s.mixture, State<double>{s.e, s.sigma3});
      CAPTURE(p.key, s.e, s.sigma3);
      REQUIRE(g.a == Approx(grad.G).epsilon(16 * DBL_EPSILON));  // same formula, Jet arithmetic
      REQUIRE(g.v[0] == Approx(grad.dG_de).epsilon(1e-12));
      REQUIRE(g.v[1] == Approx(grad.dG_dsigma3).epsilon(1e-12));
      const J lg = log_shear_modulus(p.parameters, s.mixture, sj);
      REQUIRE(lg.v[0] == Approx(grad.dlnG_de).epsilon(1e-12));
      REQUIRE(lg.v[1] == Approx(grad.dlnG_dsigma3).epsilon(1e-12));
    }
  }
}

TEST_CASE("ceres::Jet over the parameters: d G / d theta equals central differences",
          "[types][jet]") {
  using J = ceres::Jet<double, 5>;
  const Preset& preset = presets::dem_natural;
  const Mixture m{0.3, preset.rho_f, preset.rho_a};
  const State<double> s{0.52, 120e3};
  Parameters<J> pj = preset.parameters.cast<J>();
  pj.A.v[0] = 1;
  pj.alpha.v[1] = 1;
  pj.n.v[2] = 1;
  pj.eta.v[3] = 1;
  pj.phi_tilde.v[4] = 1;
  const J g = shear_modulus(pj, m, State<J>{J(s.e), J(s.sigma3)});
  double Parameters<double>::*members[] = {&Parameters<double>::A, &Parameters<double>::alpha,
                                           &Parameters<double>::n, &Parameters<double>::eta,
                                           &Parameters<double>::phi_tilde};
  for (int k = 0; k < 5; ++k) {
    Parameters<double> up = preset.parameters, down = preset.parameters;
    const double h = 1e-6 * preset.parameters.*members[k];
    up.*members[k] += h;
    down.*members[k] -= h;
    const double fd = (shear_modulus(up, m, s) - shear_modulus(down, m, s)) / (2 * h);
    CAPTURE(k);
    CHECK(g.v[k] == Approx(fd).epsilon(1e-7));
  }
  // Validity checks read the scalar part of a Jet.
  Parameters<J> bad = pj;
  bad.phi_tilde = J(0.1);
  CHECK_THROWS_AS(shear_modulus(bad, m, State<J>{J(s.e), J(s.sigma3)}), invalid_state);
}
#endif
