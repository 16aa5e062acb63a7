// A downstream program: includes the installed headers and evaluates Eq. (12)+(17).
#include <cmath>
#include <cstdio>
#include <gapstiff/gapstiff.hpp>

int main() {
  const gapstiff::Preset& p = gapstiff::presets::dem_spherical;
  const double g = gapstiff::shear_modulus(p.parameters, gapstiff::Mixture{0.289, 2650.0, 2650.0},
                                           gapstiff::State<double>{0.517, 100e3});
  // Closed form: A sigma_r e_m^-alpha (sigma3/sigma_r)^n (phi_t/(phi_t - phi))^eta.
  const double e_m = 0.517 / (1.0 - 0.289), phi = 0.289 / 1.517;
  const double expected = 140.0 * 100e3 * std::pow(e_m, -3.9) * std::pow(0.74 / (0.74 - phi), 2.8);
  std::printf("G = %.6g Pa (expected %.6g)\n", g, expected);
  return std::abs(g / expected - 1.0) < 1e-12 ? 0 : 1;
}
