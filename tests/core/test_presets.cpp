// Table 2 of the paper, and what its numbers imply.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/gapstiff.hpp>

using namespace gapstiff;

TEST_CASE("Table 2: the presets hold the printed values", "[presets][paper]") {
  struct Printed {
    const char* key;
    double eta, A, alpha, n, phi_tilde;
  };
  const Printed table2[] = {{"dem-spherical", 2.80, 0.14, 3.9, 0.37, 0.74},
                            {"dem-natural", 2.45, 0.14, 3.9, 0.37, 0.63},
                            {"gonzalez-hurtado-newson", 0.64, 0.13, 3.7, 0.55, 0.74},
                            {"ruan-et-al", 1.35, 0.91, 1.3, 0.54, 0.60}};
  REQUIRE(presets::table2.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    const Printed& row = table2[i];
    const Preset& p = presets::table2[i];
    CAPTURE(row.key);
    CHECK(p.key == row.key);
    CHECK(presets::find(row.key) == &presets::table2[i]);
    CHECK(p.parameters.eta == row.eta);
    CHECK(p.A_printed == row.A);
    CHECK(p.parameters.A == Approx(1000.0 * row.A).epsilon(1e-15));  // MPa/kPa -> SI
    CHECK(p.parameters.alpha == row.alpha);
    CHECK(p.parameters.n == row.n);
    CHECK(p.parameters.phi_tilde == row.phi_tilde);
    CHECK(p.parameters.sigma_r == 100e3);
    CHECK(check_parameters(p.parameters).ok());
  }
  CHECK(presets::find("no-such-preset") == nullptr);
  // Densities from the text: §3.2 (DEM), §7.2 (laboratory).
  CHECK(presets::gonzalez_hurtado_newson.rho_f == 2660.0);
  CHECK(presets::gonzalez_hurtado_newson.rho_a == 2500.0);
  CHECK(presets::ruan_et_al.rho_f == 2720.0);
  CHECK(presets::ruan_et_al.rho_a == 2670.0);
}

TEST_CASE("Table 2: each preset gives G_m of tens of MPa at e_m 0.6-0.9 and 100 kPa",
          "[presets][paper][units]") {
  for (const Preset& p : presets::table2) {
    for (double e_m : {0.6, 0.7, 0.8, 0.9}) {
      CAPTURE(p.key, e_m);
      const double g_m = matrix_shear_modulus(p.parameters, e_m, 100e3);
      CHECK(g_m > 10e6);
      CHECK(g_m < 1000e6);
      // Read with the printed A as dimensionless, the same state would give kPa-level moduli:
      Parameters<double> printed_as_si = p.parameters;
      printed_as_si.A = p.A_printed;
      CHECK(matrix_shear_modulus(printed_as_si, e_m, 100e3) < 1e6);
    }
  }
  // The dense DEM fines (Table 1, e = 0.617 at 100 kPa): 0.14 * 100 * 0.617^-3.9 MPa.
  CHECK(matrix_shear_modulus(presets::dem_spherical.parameters, 0.617, 100e3) ==
        Approx(0.14 * 100.0 * std::pow(0.617, -3.9) * 1e6).epsilon(1e-14));
}

TEST_CASE("Table 2: xi(0) = 1 exactly, xi increases, and xi -> infinity at phi_tilde",
          "[presets][structure][paper]") {
  for (const Preset& p : presets::table2) {
    const double eta = p.parameters.eta;
    const double pt = p.parameters.phi_tilde;
    CAPTURE(p.key);
    CHECK(structure_variable(0.0, eta, pt) == 1.0);
    CHECK(log_structure_variable(0.0, eta, pt) == 0.0);
    double previous = 1.0;
    for (int i = 1; i < 1000; ++i) {
      const double phi = pt * i / 1000.0;
      const double xi = structure_variable(phi, eta, pt);
      REQUIRE(xi > previous);
      previous = xi;
    }
    // Near the pole xi grows like (1 - phi/phi_tilde)^-eta without bound.
    const double near = structure_variable(pt * (1.0 - 1e-12), eta, pt);
    CHECK(near == Approx(std::pow(1e12, eta)).epsilon(1e-3));
    CHECK_THROWS_AS(structure_variable(pt, eta, pt), invalid_state);
  }
}

TEST_CASE("Phase relations of the laboratory sets: Gonzalez-Hurtado's volume fractions",
          "[presets][phase][paper]") {
  // §7.2 lists mass fractions 0.236, 0.455, 0.637 and 'corresponding volume fractions' 0.168,
  // 0.353, 0.541. Those are the aggregates' shares of the solid volume (phi_a (1 + e)), which
  // Eqs. (2)-(3) give from the densities alone.
  const Preset& p = presets::gonzalez_hurtado_newson;
  const double psi[] = {0.236, 0.455, 0.637};
  const double printed[] = {0.168, 0.353, 0.541};
  for (int i = 0; i < 3; ++i) {
    const double share = aggregate_solid_share(psi[i], p.rho_f, p.rho_a);
    CAPTURE(psi[i], share, printed[i]);
    // The printed values are lower than the solid shares (0.248, 0.470, 0.651) by a factor of
    // about 1/(1 + e) with e ~ 0.5-0.2: they are phi_a of Eq. (2) at the specimens' void ratios.
    // The implied e = share / phi - 1 must be a sand-like void ratio.
    const double implied_e = share / printed[i] - 1.0;
    CHECK(implied_e > 0.15);
    CHECK(implied_e < 0.6);
  }
}
