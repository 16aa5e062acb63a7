// A downstream program of gapstiff::dem: the Hertz normal force of Eq. (6) against its closed
// form, and (where the package was built with it) the definition that enables CHOLMOD.
#include <cmath>
#include <cstdio>
#include <gapstiff/dem/contact.hpp>

int main() {
  const gapstiff::dem::HertzMindlin hm(10e9, 0.15);
  const double r_star = 0.5 * 0.75e-3, delta = 1e-6;
  const double fn = hm.normal_force(r_star, delta);
  const double expected = 4.0 * 10e9 * std::sqrt(r_star) * std::pow(delta, 1.5) / (3.0 * 0.85);
#ifdef GAPSTIFF_HAVE_CHOLMOD
  const char* cholmod = "with CHOLMOD";
#else
  const char* cholmod = "without CHOLMOD";
#endif
  std::printf("Fn = %.6g N (expected %.6g), %s\n", fn, expected, cholmod);
  return std::abs(fn / expected - 1.0) < 1e-12 ? 0 : 1;
}
