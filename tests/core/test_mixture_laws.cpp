// The classical mixture laws: limits, bounds, identities, and the self-consistent divergence.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <limits>
#include <string>

using namespace gapstiff;

namespace {
const double rigid = std::numeric_limits<double>::infinity();
const MixtureLaw classical[] = {MixtureLaw::reuss, MixtureLaw::hashin_shtrikman_lower,
                                MixtureLaw::mori_tanaka, MixtureLaw::self_consistent};
}  // namespace

TEST_CASE("Every law gives G = G_m at phi_a = 0", "[models][mixture]") {
  for (MixtureLaw law : classical) CHECK(mixture_law_ratio(law, 0.0, 0.25) == 1.0);
  CHECK(mixture_law_ratio(MixtureLaw::voigt, 0.0, 0.25, 300.0) == 1.0);
  CHECK(structure_variable(0.0, 2.8, 0.74) == 1.0);
}

TEST_CASE("Matrix only: the inclusions add nothing, the structure variable at eta = 0",
          "[models][mixture]") {
  for (const double phi : {0.0, 0.2, 0.45, 0.9}) {
    CHECK(mixture_law_ratio(MixtureLaw::matrix_only, phi, 0.25) == 1.0);
    CHECK(structure_variable(phi * 0.7, 0.0, 0.74) == 1.0);
  }
  CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::matrix_only, 1.0, 0.25), invalid_state);
  CHECK(std::string(to_string(MixtureLaw::matrix_only)) == "matrix-only");
}

TEST_CASE("Hand-derived points", "[models][mixture]") {
  // nu = 1/4: beta = 2 (4 - 5/4) / (15 * 3/4) = 5.5 / 11.25 = 22/45.
  CHECK(eshelby_shear_factor(0.25) == Approx(22.0 / 45.0).epsilon(1e-15));
  // Mori-Tanaka, rigid, phi = 0.3: 1 + 0.3 / (0.7 * 22/45) = 1 + 13.5 / 15.4.
  CHECK(mixture_law_ratio(MixtureLaw::mori_tanaka, 0.3, 0.25) ==
        Approx(1.0 + 13.5 / 15.4).epsilon(1e-15));
  // Reuss, rigid, phi = 0.3: 1 / 0.7.
  CHECK(mixture_law_ratio(MixtureLaw::reuss, 0.3, 0.25) == Approx(1.0 / 0.7).epsilon(1e-15));
  // Voigt with contrast 100 at phi = 0.3: 0.7 + 30.
  CHECK(mixture_law_ratio(MixtureLaw::voigt, 0.3, 0.25, 100.0) == Approx(30.7).epsilon(1e-15));
  // HS lower bound in its printed modulus form (K_m = 5/3 G_m for nu = 1/4), contrast 100:
  const double Gm = 1.0, Km = 5.0 / 3.0, Ga = 100.0, phi = 0.3;
  const double hs = Gm + phi / (1.0 / (Ga - Gm) +
                                6.0 * (1 - phi) * (Km + 2 * Gm) / (5.0 * Gm * (3 * Km + 4 * Gm)));
  CHECK(mixture_law_ratio(MixtureLaw::hashin_shtrikman_lower, phi, 0.25, 100.0) ==
        Approx(hs).epsilon(1e-14));
}

TEST_CASE("Mori-Tanaka equals the Hashin-Shtrikman lower bound for spheres", "[models][mixture]") {
  for (double nu : {0.0, 0.2, 0.3, 0.45}) {
    for (double c : {2.0, 10.0, 1e3, rigid}) {
      for (double phi = 0.0; phi < 0.95; phi += 0.05) {
        CAPTURE(nu, c, phi);
        REQUIRE(mixture_law_ratio(MixtureLaw::mori_tanaka, phi, nu, c) ==
                Approx(mixture_law_ratio(MixtureLaw::hashin_shtrikman_lower, phi, nu, c))
                    .epsilon(1e-14));
      }
    }
  }
}

TEST_CASE("The Voigt and Reuss bounds bracket Mori-Tanaka", "[models][mixture]") {
  for (double nu : {0.1, 0.3}) {
    for (double c : {1.5, 10.0, 300.0}) {
      for (double phi = 0.05; phi < 0.95; phi += 0.05) {
        const double mt = mixture_law_ratio(MixtureLaw::mori_tanaka, phi, nu, c);
        CAPTURE(nu, c, phi);
        REQUIRE(mixture_law_ratio(MixtureLaw::reuss, phi, nu, c) <= mt);
        REQUIRE(mt <= mixture_law_ratio(MixtureLaw::voigt, phi, nu, c));
      }
    }
    // Rigid inclusions: Reuss stays below (Voigt is infinite and refused).
    CHECK(mixture_law_ratio(MixtureLaw::reuss, 0.4, nu) <
          mixture_law_ratio(MixtureLaw::mori_tanaka, 0.4, nu));
    CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::voigt, 0.4, nu), invalid_state);
  }
}

TEST_CASE("Dilute limit: MT, HS and SC share the slope 1 / beta", "[models][mixture]") {
  for (double nu : {0.0, 0.25, 0.45}) {
    const double phi = 1e-7;
    const double slope = 1.0 / eshelby_shear_factor(nu);
    for (MixtureLaw law : {MixtureLaw::hashin_shtrikman_lower, MixtureLaw::mori_tanaka,
                           MixtureLaw::self_consistent}) {
      CAPTURE(nu, to_string(law));
      CHECK((mixture_law_ratio(law, phi, nu) - 1.0) / phi == Approx(slope).epsilon(1e-5));
    }
  }
}

TEST_CASE("Self-consistent: the incompressible limit and the divergence at phi_a = 0.5",
          "[models][mixture][self-consistent]") {
  // nu -> 1/2: G*/G_m -> 1 / (1 - 5 phi / 2).
  for (double phi : {0.05, 0.1, 0.2, 0.3}) {
    CHECK(mixture_law_ratio(MixtureLaw::self_consistent, phi, 0.4999999) ==
          Approx(1.0 / (1.0 - 2.5 * phi)).epsilon(1e-4));
  }
  // A compressible matrix: finite below 0.5, growing like 1 / (0.5 - phi) towards it.
  for (double nu : {0.0, 0.25, 0.4}) {
    const double a = mixture_law_ratio(MixtureLaw::self_consistent, 0.5 - 1e-3, nu);
    const double b = mixture_law_ratio(MixtureLaw::self_consistent, 0.5 - 1e-4, nu);
    CAPTURE(nu, a, b);
    CHECK(std::isfinite(b));
    CHECK(b / a == Approx(10.0).epsilon(0.01));
    // It lies above Mori-Tanaka (stiffer self-consistent coupling) for phi > 0.
    CHECK(mixture_law_ratio(MixtureLaw::self_consistent, 0.3, nu) >
          mixture_law_ratio(MixtureLaw::mori_tanaka, 0.3, nu));
  }
  CHECK_THROWS_WITH(mixture_law_ratio(MixtureLaw::self_consistent, 0.5, 0.25),
                    Catch::Contains("diverges at 0.5"));
}

TEST_CASE("Mixture laws refuse bad input", "[models][mixture][errors]") {
  CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::mori_tanaka, -0.1, 0.25), invalid_state);
  CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::mori_tanaka, 0.3, 0.5), invalid_state);
  CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::mori_tanaka, 0.3, 0.25, 0.5), invalid_state);
  CHECK_THROWS_AS(mixture_law_ratio(MixtureLaw::structure_variable, 0.3, 0.25), invalid_state);
}
