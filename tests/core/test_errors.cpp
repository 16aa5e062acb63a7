// Bad input is refused with a message naming the quantity, its value and the allowed range; the
// noexcept entry points return the same diagnostic instead of throwing.
#include <catch2/catch.hpp>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <limits>
#include <string>

using namespace gapstiff;

namespace {
const double not_a_number = std::numeric_limits<double>::quiet_NaN();
const double infinity = std::numeric_limits<double>::infinity();

struct BadCase {
  const char* what;
  Parameters<double> p;
  Mixture m;
  State<double> s;
  const char* expected;  // substring of the message
  Status status;
};

std::vector<BadCase> bad_cases() {
  const Parameters<double> good = presets::dem_spherical.parameters;
  const Mixture mix{0.2};
  const State<double> st{0.55, 100e3};
  auto with = [&](auto f) {
    BadCase c{"", good, mix, st, "", Status::out_of_range};
    f(c);
    return c;
  };
  return {
      with([](BadCase& c) {
        c = {"phi_a >= phi_tilde",
             c.p,
             Mixture{0.9},
             State<double>{0.2, 1e5},
             "phi_a = 0.75 is aggregate-sustained; allowed: [0, phi_tilde) (aggregate-sustained at "
             "and beyond phi_tilde) with phi_tilde = 0.74",
             Status::aggregate_sustained};
      }),
      with([](BadCase& c) {
        c.what = "e = 0";
        c.s.e = 0.0;
        c.expected = "e = 0 is out of range; allowed: finite and > 0";
      }),
      with([](BadCase& c) {
        c.what = "e < 0";
        c.s.e = -0.3;
        c.expected = "e = -0.3 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "sigma3 = 0";
        c.s.sigma3 = 0.0;
        c.expected = "sigma3 = 0 is out of range; allowed: finite and > 0";
      }),
      with([](BadCase& c) {
        c.what = "sigma3 < 0 (tension)";
        c.s.sigma3 = -5.0;
        c.expected = "sigma3 = -5 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "mu_sigma <= 0";
        c.s.mu_sigma = 0.0;
        c.expected = "mu_sigma = 0 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "psi_a < 0";
        c.m.psi_a = -0.01;
        c.expected = "psi_a = -0.01 is out of range; allowed: [0, 1)";
      }),
      with([](BadCase& c) {
        c.what = "psi_a = 1";
        c.m.psi_a = 1.0;
        c.expected = "psi_a = 1 is out of range; allowed: [0, 1)";
      }),
      with([](BadCase& c) {
        c.what = "rho_f <= 0";
        c.m.rho_f = 0.0;
        c.expected = "rho_f = 0 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "rho_a < 0";
        c.m.rho_a = -2650.0;
        c.expected = "rho_a = -2650 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "e_max_a <= 0";
        c.m.e_max_a = 0.0;
        c.expected = "e_max_a = 0 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "A <= 0";
        c.p.A = 0.0;
        c.expected = "A = 0 is out of range; allowed: finite and > 0";
      }),
      with([](BadCase& c) {
        c.what = "A < 0";
        c.p.A = -140.0;
        c.expected = "A = -140 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "alpha < 0";
        c.p.alpha = -1.0;
        c.expected = "alpha = -1 is out of range; allowed: finite and >= 0";
      }),
      with([](BadCase& c) {
        c.what = "n > 1";
        c.p.n = 1.5;
        c.expected = "n = 1.5 is out of range; allowed: [0, 1]";
      }),
      with([](BadCase& c) {
        c.what = "eta < 0";
        c.p.eta = -0.5;
        c.expected = "eta = -0.5 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "phi_tilde >= 1";
        c.p.phi_tilde = 1.0;
        c.expected = "phi_tilde = 1 is out of range; allowed: (0, 1)";
      }),
      with([](BadCase& c) {
        c.what = "sigma_r <= 0";
        c.p.sigma_r = 0.0;
        c.expected = "sigma_r = 0 is out of range";
      }),
      with([](BadCase& c) {
        c.what = "NaN e";
        c.s.e = not_a_number;
        c.expected = "e = nan is not finite";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN sigma3";
        c.s.sigma3 = not_a_number;
        c.expected = "sigma3 = nan is not finite";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "inf sigma3";
        c.s.sigma3 = infinity;
        c.expected = "sigma3 = inf is not finite";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN psi_a";
        c.m.psi_a = not_a_number;
        c.expected = "psi_a = nan is not finite";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN rho_f";
        c.m.rho_f = not_a_number;
        c.expected = "rho_f = nan";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN A";
        c.p.A = not_a_number;
        c.expected = "A = nan is not finite";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN alpha";
        c.p.alpha = not_a_number;
        c.expected = "alpha = nan";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN n";
        c.p.n = not_a_number;
        c.expected = "n = nan";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN eta";
        c.p.eta = not_a_number;
        c.expected = "eta = nan";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN phi_tilde";
        c.p.phi_tilde = not_a_number;
        c.expected = "phi_tilde = nan";
        c.status = Status::not_finite;
      }),
      with([](BadCase& c) {
        c.what = "NaN mu_sigma";
        c.s.mu_sigma = not_a_number;
        c.expected = "mu_sigma = nan";
        c.status = Status::not_finite;
      }),
  };
}
}  // namespace

TEST_CASE("Every invalid input is refused by name, value and range", "[errors]") {
  for (const BadCase& c : bad_cases()) {
    CAPTURE(c.what);
    // Throwing entry points: gapstiff::invalid_state, a std::domain_error.
    try {
      (void)shear_modulus(c.p, c.m, c.s);
      FAIL("accepted: " << c.what);
    } catch (const invalid_state& ex) {
      const std::string msg = ex.what();
      CAPTURE(msg);
      CHECK(msg.find(c.expected) != std::string::npos);
      CHECK(msg.rfind("gapstiff: ", 0) == 0);
      CHECK(ex.diagnostic().status == c.status);
    }
    CHECK_THROWS_AS(log_shear_modulus(c.p, c.m, c.s), std::domain_error);
    CHECK_THROWS_AS(shear_modulus_gradient(c.p, c.m, c.s), invalid_state);
    CHECK_THROWS_AS(evaluate(c.p, c.m, c.s), invalid_state);
    // Non-throwing: the same diagnostic.
    const Outcome<double> o = try_shear_modulus(c.p, c.m, c.s);
    CHECK_FALSE(o.ok());
    CHECK(o.diagnostic.message().find(c.expected) != std::string::npos);
    CHECK_FALSE(try_log_shear_modulus(c.p, c.m, c.s).ok());
  }
}

TEST_CASE("The non-throwing entry points are noexcept and succeed on valid input", "[errors]") {
  const Parameters<double> p = presets::ruan_et_al.parameters;
  const Mixture m{0.3, 2720.0, 2670.0};
  const State<double> s{0.7, 200e3};
  STATIC_REQUIRE(noexcept(try_shear_modulus(p, m, s)));
  STATIC_REQUIRE(noexcept(try_log_shear_modulus(p, m, s)));
  STATIC_REQUIRE(noexcept(check_inputs(p, m, s)));
  const Outcome<double> o = try_shear_modulus(p, m, s);
  REQUIRE(o.ok());
  CHECK(o.value == shear_modulus(p, m, s));
  CHECK(o.diagnostic.message() == "gapstiff: ok");
}

TEST_CASE("Valid inputs whose result overflows are refused, never returned as inf",
          "[errors][hard]") {
  Parameters<double> p = presets::dem_spherical.parameters;
  // e = 1e-90: e^-3.9 = 1e351 overflows double.
  const Outcome<double> o = try_shear_modulus(p, Mixture{0.0}, State<double>{1e-90, 100e3});
  CHECK(o.diagnostic.status == Status::overflow);
  CHECK(o.diagnostic.message().find("G = inf is not representable") != std::string::npos);
  CHECK_THROWS_AS(shear_modulus(p, Mixture{0.0}, State<double>{1e-90, 100e3}), invalid_state);
}

TEST_CASE("evaluate refuses a representable G whose factor xi or G_m is not representable",
          "[errors][hard]") {
  // G = G_m xi is formed from logarithms, so it stays finite when xi overflows and G_m is tiny:
  // xi = 10^400 (eta = 400, 1 - phi_a / phi_tilde = 0.1) and G_m = A sigma_r e_m^-alpha
  // (sigma3 / sigma_r)^n = 1 x 1 x (1e5 / 1e300)^0.9 = 10^-265.5 Pa (e_m = 1) give G = 10^134.5.
  const Mixture m{0.5, 2650.0, 2650.0};
  const State<double> s{0.5, 100e3};
  const double phi_a = coarse_volume_fraction(s.e, m.psi_a, m.rho_f, m.rho_a);
  const Parameters<double> p{1e-300, 3.9, 0.9, 400.0, phi_a / 0.9, 1e300};
  const double g = shear_modulus(p, m, s);
  CHECK(std::isfinite(g));
  CHECK(std::log10(g) == Approx(134.5).margin(1e-9));
  try {
    (void)evaluate(p, m, s);
    FAIL("evaluate returned xi = inf");
  } catch (const invalid_state& refusal) {
    CHECK(refusal.diagnostic().status == Status::overflow);
    CHECK(std::string(refusal.what()).find("xi = inf is not representable") != std::string::npos);
  }
}

TEST_CASE("Low-level functions check their own preconditions", "[errors]") {
  const auto& p = presets::dem_spherical.parameters;
  CHECK_THROWS_WITH(matrix_shear_modulus(p, -0.5, 100e3),
                    Catch::Contains("e_m = -0.5 is out of range; allowed: finite and > 0"));
  CHECK_THROWS_WITH(matrix_shear_modulus(p, 0.5, 0.0), Catch::Contains("sigma3 = 0"));
  CHECK_THROWS_WITH(structure_variable(0.8, 2.8, 0.74),
                    Catch::Contains("phi_a = 0.8 is aggregate-sustained"));
  CHECK_THROWS_WITH(structure_variable(-1e-3, 2.8, 0.74), Catch::Contains("phi_a = -0.001"));
  CHECK_THROWS_WITH(coarse_volume_fraction(0.5, 1.2, 2650.0, 2650.0),
                    Catch::Contains("psi_a = 1.2 is out of range; allowed: [0, 1)"));
  CHECK_THROWS_WITH(matrix_void_ratio(0.5, 0.2, 2650.0, -1.0), Catch::Contains("rho_a = -1"));
  CHECK_THROWS_WITH(coarse_volume_fraction_from_void_ratios(0.75, 0.5),
                    Catch::Contains("e_m - e = -0.25"));
  CHECK_THROWS_WITH(void_ratio_from_matrix(0.6, 1.0), Catch::Contains("phi_a = 1 is out of range"));
  CHECK_THROWS_WITH(coarse_mass_fraction(0.75, 0.5, 2650.0, 2650.0),
                    Catch::Contains("phi_a (1 + e) = 1.125"));
  CHECK_THROWS_WITH(packing_fraction(0.0), Catch::Contains("e_a = 0"));
  CHECK_THROWS_WITH(void_ratio_after_volumetric_strain(0.6, not_a_number),
                    Catch::Contains("eps_v = nan"));
  CHECK_FALSE(try_structure_variable(0.74, 2.8, 0.74).ok());
  CHECK(try_structure_variable(0.37, 2.8, 0.74).value == Approx(std::pow(2.0, 2.8)));
  CHECK_FALSE(try_matrix_shear_modulus(p, 0.5, 1e5, -1.0).ok());
}
