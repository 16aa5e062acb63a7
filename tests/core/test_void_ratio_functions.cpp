// The alternative void-ratio functions against hand-computed and published values.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/gapstiff.hpp>

using namespace gapstiff;

TEST_CASE("Void-ratio functions at e = 0.6 (hand-computed)", "[models][void-ratio]") {
  // (2.17 - 0.6)^2 / 1.6 = 2.4649 / 1.6; (2.97 - 0.6)^2 / 1.6 = 5.6169 / 1.6;
  // 1 / (0.3 + 0.7 * 0.36) = 1 / 0.552; 0.6^-3.9 = exp(3.9 * 0.5108256) = 7.3406.
  CHECK(void_ratio_function(VoidRatioFunction::hardin_richart_round, 0.6, 0.0) ==
        Approx(1.5405625).epsilon(1e-15));
  CHECK(void_ratio_function(VoidRatioFunction::hardin_richart_angular, 0.6, 0.0) ==
        Approx(3.5105625).epsilon(1e-15));
  CHECK(void_ratio_function(VoidRatioFunction::hardin_1978, 0.6, 0.0) ==
        Approx(1.0 / 0.552).epsilon(1e-15));
  CHECK(void_ratio_function(VoidRatioFunction::power_law, 0.6, 3.9) ==
        Approx(std::exp(3.9 * 0.51082562376599068)).epsilon(1e-14));
  // The power law is the paper's Eq. (11) without A, and G_m with it is Eq. (10) written out.
  CHECK(void_ratio_function(VoidRatioFunction::power_law, 0.6, 3.9) ==
        void_ratio_function(0.6, 3.9));
  const Parameters<double> p{140.0, 3.9, 0.37, 2.8, 0.74, 100e3};
  CHECK(matrix_shear_modulus(VoidRatioFunction::power_law, p, 0.6, 200e3, 0.9) ==
        Approx(140.0 * 100e3 * std::pow(0.6, -3.9) * std::pow(0.9 * 2.0, 0.37)).epsilon(1e-14));
}

TEST_CASE("Hardin & Richart (1963): G = 2630 (2.17 - e)^2 / (1 + e) sqrt(sigma) in psi",
          "[models][void-ratio][published]") {
  // Their round-grained Ottawa sand: G [psi] = 2630 F(e) sigma0 [psi]^0.5 (angular: 1230 with
  // 2.97). In Eq. (10) form, G = A sigma_r F (sigma/sigma_r)^0.5 with
  // A sigma_r^0.5 = 2630 psi^0.5, i.e. A = 2630 sqrt(psi / sigma_r).
  const double psi = 6894.757293168;  // Pa
  for (const auto& [f, coefficient] :
       {std::pair{VoidRatioFunction::hardin_richart_round, 2630.0},
        std::pair{VoidRatioFunction::hardin_richart_angular, 1230.0}}) {
    Parameters<double> p{coefficient * std::sqrt(psi / 100e3), 0.0, 0.5, 0.0, 0.74, 100e3};
    for (double e : {0.5, 0.65, 0.8}) {
      for (double sigma_psi : {5.0, 14.5, 40.0}) {
        const double published =
            coefficient * void_ratio_function(f, e, 0.0) * std::sqrt(sigma_psi) * psi;  // psi -> Pa
        CAPTURE(to_string(f), e, sigma_psi);
        CHECK(matrix_shear_modulus(f, p, e, sigma_psi * psi, 1.0) ==
              Approx(published).epsilon(1e-12));
      }
    }
  }
  // Ottawa sand at e = 0.6 and 100 kPa: about 106 MPa, the classical order of magnitude.
  Parameters<double> p{2630.0 * std::sqrt(psi / 100e3), 0.0, 0.5, 0.0, 0.74, 100e3};
  CHECK(matrix_shear_modulus(VoidRatioFunction::hardin_richart_round, p, 0.6, 100e3, 1.0) ==
        Approx(106e6).epsilon(0.01));
}

TEST_CASE("Void-ratio functions refuse e outside their range", "[models][void-ratio][errors]") {
  CHECK_THROWS_WITH(void_ratio_function(VoidRatioFunction::hardin_richart_round, 2.2, 0.0),
                    Catch::Contains("e = 2.2 is out of range; allowed: (0, 2.17)"));
  CHECK_THROWS_WITH(void_ratio_function(VoidRatioFunction::hardin_richart_angular, 3.0, 0.0),
                    Catch::Contains("(0, 2.97)"));
  CHECK_THROWS_AS(void_ratio_function(VoidRatioFunction::hardin_1978, -0.1, 0.0), invalid_state);
  CHECK_THROWS_AS(void_ratio_function(VoidRatioFunction::power_law, 0.5, -1.0), invalid_state);
  CHECK(void_ratio_limit(VoidRatioFunction::hardin_richart_round) == 2.17);
  // Every function decreases with e in its range.
  for (auto f : {VoidRatioFunction::power_law, VoidRatioFunction::hardin_richart_round,
                 VoidRatioFunction::hardin_richart_angular, VoidRatioFunction::hardin_1978}) {
    double previous = HUGE_VAL;
    for (double e = 0.2; e < 2.1; e += 0.05) {
      const double v = void_ratio_function(f, e, 3.9);
      CAPTURE(to_string(f), e);
      REQUIRE(v < previous);
      previous = v;
    }
  }
}

TEST_CASE("Equivalent void ratio: b = 0 is the matrix void ratio, b = 1 the overall one",
          "[models][equivalent-void-ratio]") {
  for (double psi : {0.0, 0.1, 0.3, 0.5}) {
    for (double e : {0.4, 0.6}) {
      CHECK(equivalent_void_ratio(e, psi, 0.0) ==
            Approx(matrix_void_ratio(e, psi, 2650.0, 2650.0)).epsilon(1e-15));
      CHECK(equivalent_void_ratio(e, psi, 1.0) == e);
      // Thevanayagam's printed form e / (f_c + (1 - f_c) / R_d^m) with b = 1 / R_d^m.
      const double b = 0.35, fc = 1.0 - psi;
      CHECK(equivalent_void_ratio(e, psi, b) == Approx(e / (fc + (1.0 - fc) * b)).epsilon(1e-15));
    }
  }
  CHECK_THROWS_WITH(equivalent_void_ratio(0.5, 0.2, 1.5), Catch::Contains("b = 1.5"));
}
