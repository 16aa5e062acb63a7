#include <catch2/catch.hpp>
#include <gapstiff/gapstiff.hpp>

TEST_CASE("phase: equal densities give phi_a = psi_a / (1 + e)", "[phase]") {
  CHECK(gapstiff::coarse_volume_fraction(0.588, 0.081, 2650.0, 2650.0) ==
        Approx(0.081 / 1.588).epsilon(1e-15));
}
