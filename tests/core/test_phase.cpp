// Phase relations (Eqs. 1-4) against the paper's Table 1 and against their own inverses.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/phase.hpp>
#include <random>

#include "table1.hpp"

using namespace gapstiff;

namespace {
constexpr double rho = 2650.0;  // Table 1: both phases are quartz
}

TEST_CASE("Table 1: phi_a from psi_a and e matches every printed mixture row", "[phase][paper]") {
  for (const Table1Row& row : table1_mixtures()) {
    CAPTURE(row.series, row.psi_percent, row.phi_percent);
    const double psi = row.psi_percent / 100.0;
    const double phi_printed = row.phi_percent / 100.0;
    for (double e : row.e) {
      CAPTURE(e);
      // At the printed precision: within 0.1 percentage point at every stress level.
      CHECK(std::abs(coarse_volume_fraction(e, psi, rho, rho) - phi_printed) < 1e-3);
    }
    // And consistent with rounding: some psi_a and e that print as in the table give a phi_a that
    // prints as in the table (psi_a, phi_a to 0.1 %, e to 0.001).
    double e_lo = row.e.front(), e_hi = row.e.front();
    for (double e : row.e) {
      e_lo = std::min(e_lo, e);
      e_hi = std::max(e_hi, e);
    }
    const double phi_min = coarse_volume_fraction(e_hi + 5e-4, psi - 5e-4, rho, rho);
    const double phi_max = coarse_volume_fraction(e_lo - 5e-4, psi + 5e-4, rho, rho);
    CHECK(phi_min <= phi_printed + 5e-4);
    CHECK(phi_max >= phi_printed - 5e-4);
  }
}

TEST_CASE("Table 1: psi_a from the particle counts (d = 6 mm vs 1.5 mm, volume ratio 64)",
          "[phase][paper]") {
  for (const Table1Row& row : table1_mixtures()) {
    CAPTURE(row.series, row.psi_percent);
    const double V_a = 64.0 * row.n_aggregates;  // in units of one fine's volume
    const double V_f = row.n_fines;
    // With equal densities psi_a is the aggregates' share of the solid volume; Eq. (1) with the
    // void volume from e gives phi_a, which must match the row too.
    const double psi = V_a / (V_a + V_f);
    CHECK(std::abs(psi - row.psi_percent / 100.0) < 6e-4);
    const double e = row.e.back();
    const double V_v = e * (V_a + V_f);
    CHECK(std::abs(coarse_volume_fraction_from_volumes(V_a, V_f, V_v) - row.phi_percent / 100.0) <
          1.5e-3);
  }
}

TEST_CASE("Eq. (2) and Eq. (2)+(3) agree, e_m follows Eq. (3)", "[phase]") {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double e = 0.2 + 1.5 * U(rng);
    const double psi = 0.95 * U(rng);
    const double rho_f = 2000.0 + 1000.0 * U(rng);
    const double rho_a = 2000.0 + 1000.0 * U(rng);
    const double r = psi * rho_f / ((1.0 - psi) * rho_a);  // the printed Eq. (3) term
    const double e_m = matrix_void_ratio(e, psi, rho_f, rho_a);
    REQUIRE(e_m == Approx((1.0 + r) * e).epsilon(1e-14));
    REQUIRE(coarse_volume_fraction(e, psi, rho_f, rho_a) ==
            Approx((e_m - e) / (e_m + e_m * e)).epsilon(1e-12));  // Eq. (2) as printed
    REQUIRE(coarse_volume_fraction_from_void_ratios(e, e_m) ==
            Approx(coarse_volume_fraction(e, psi, rho_f, rho_a)).epsilon(1e-12));
    REQUIRE(solid_volume_ratio(psi, rho_f, rho_a) == Approx(r).epsilon(1e-15));
  }
}

TEST_CASE("Inverse phase relations round-trip to 1e-12", "[phase]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const double e = 0.2 + 1.5 * U(rng);
    const double psi = 0.9 * U(rng);
    const double rho_f = 2500.0 + 300.0 * U(rng);
    const double rho_a = 2400.0 + 400.0 * U(rng);
    CAPTURE(e, psi, rho_f, rho_a);
    const double e_m = matrix_void_ratio(e, psi, rho_f, rho_a);
    const double phi = coarse_volume_fraction(e, psi, rho_f, rho_a);
    // e -> e_m -> phi_a -> psi_a -> e
    REQUIRE(void_ratio_from_matrix(e_m, phi) == Approx(e).epsilon(1e-12));
    REQUIRE(matrix_void_ratio_from_fraction(e, phi) == Approx(e_m).epsilon(1e-12));
    REQUIRE(coarse_mass_fraction(phi, e, rho_f, rho_a) ==
            Approx(psi).epsilon(1e-12).margin(1e-300));
  }
}

TEST_CASE("Tiny and extreme fractions stay exact: no cancellation", "[phase][hard]") {
  // psi_a = 1e-15: phi_a = psi_a / (1 + e) to the last digit (Eq. 2 as printed would give
  // (e_m - e) / ... with e_m - e ~ 1e-15 e, losing every digit but one).
  const double e = 0.6;
  const double phi = coarse_volume_fraction(e, 1e-15, rho, rho);
  CHECK(phi == Approx(1e-15 / 1.6).epsilon(4e-16));
  CHECK(coarse_mass_fraction(phi, e, rho, rho) == Approx(1e-15).epsilon(1e-15));
  // psi_a close to 1: finite, e_m = e / (1 - psi) with equal densities.
  const double psi = 1.0 - 1e-12;
  CHECK(std::isfinite(matrix_void_ratio(e, psi, rho, rho)));
  CHECK(matrix_void_ratio(e, psi, rho, rho) == Approx(e / (1.0 - psi)).epsilon(1e-12));
  CHECK(coarse_volume_fraction(e, psi, rho, rho) == Approx(psi / 1.6).epsilon(1e-15));
  // psi_a = 0: the mixture is the matrix.
  CHECK(matrix_void_ratio(e, 0.0, rho, rho) == e);
  CHECK(coarse_volume_fraction(e, 0.0, rho, rho) == 0.0);
}

TEST_CASE("Eq. (4): void ratio after a volumetric strain", "[phase]") {
  const double e0 = 0.65;
  // A closed form at a strain where the printed form is exact enough.
  CHECK(void_ratio_after_volumetric_strain(e0, 0.05) ==
        Approx((1.0 + e0) * std::exp(-0.05) - 1.0).epsilon(1e-14));
  // Zero strain returns e0 exactly; tiny strains keep every digit (the printed form does not).
  CHECK(void_ratio_after_volumetric_strain(e0, 0.0) == e0);
  const double eps = 1e-12;
  const long double exact = (1.0L + e0) * std::exp(-static_cast<long double>(eps)) - 1.0L;
  CHECK(std::abs(void_ratio_after_volumetric_strain(e0, eps) - static_cast<double>(exact)) <=
        2.0 * std::numeric_limits<double>::epsilon() * e0);
  // The volume of solids is conserved: (1 + e) exp(eps_v) = 1 + e0.
  CHECK((1.0 + void_ratio_after_volumetric_strain(e0, 0.01)) * std::exp(0.01) ==
        Approx(1.0 + e0).epsilon(1e-15));
  // Compression that would close every void is refused.
  CHECK_THROWS_AS(void_ratio_after_volumetric_strain(e0, std::log(1.0 + e0) + 0.1),
                  gapstiff::invalid_state);
}

TEST_CASE("Eq. (14): packing fractions", "[phase][structure]") {
  CHECK(packing_fraction(1.0) == 0.5);
  // Ruan et al.: e_min of the coarse fraction 0.662 gives phi_tilde = 0.602 (paper §7.2).
  CHECK(packing_fraction(0.662) == Approx(0.602).margin(5e-4));
}
