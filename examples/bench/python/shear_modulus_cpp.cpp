// The C++ side of the Python benchmark: gapstiff::shear_modulus on n double states, the checked
// array path (State<Eigen::ArrayXd> -> Eigen::ArrayXd), timed as the Python benchmark times its
// call: the same states (e = 0.45 + 0.3 i/n, sigma3 = 50-200 kPa, mu_sigma = 1, psi_a = 0.289,
// dem-spherical), the median of `repeats` calls after one warm-up; and the checked scalar call
// on one state (e = 0.517, sigma3 = 100 kPa), the median of `repeats` loops of 10^6 calls. Built
// with the Python module's compile flags. Prints one JSON line:
//   {"n": ..., "repeats": ..., "seconds_per_call": ..., "ns_per_state": ...,
//    "scalar_ns_per_call": ..., "sum_G": ..., "checksum": ...}
// (sum_G: the sum of G over the states, for the Python side to check it timed the same states;
// checksum: what the timed calls computed, printed so that no call is optimised away)
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <gapstiff/gapstiff.hpp>
#include <vector>

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 21;
  if (n <= 0 || repeats <= 0) {
    std::fprintf(stderr, "usage: %s [states > 0] [repeats > 0]\n", argv[0]);
    return 2;
  }
  Eigen::ArrayXd e(n), sigma3(n);
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    e(i) = 0.45 + 0.3 * t;
    sigma3(i) = 50e3 + 150e3 * (1.0 - t);
  }
  const gapstiff::State<Eigen::ArrayXd> states{e, sigma3};
  const gapstiff::Preset& preset = gapstiff::presets::dem_spherical;
  const gapstiff::Mixture mixture{0.289, preset.rho_f, preset.rho_a};
  const double sum_G = gapstiff::shear_modulus(preset.parameters, mixture, states).sum();
  double checksum = 0.0;
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const Eigen::ArrayXd g = gapstiff::shear_modulus(preset.parameters, mixture, states);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    checksum += g(r % n);
  }
  const auto median_of = [&](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + repeats / 2, v.end());
    return v[static_cast<std::size_t>(repeats / 2)];
  };
  const double median = median_of(seconds);
  // the scalar call; the state is read through a volatile so that the loop is not folded
  constexpr long calls = 1000000;
  volatile double e_one = 0.517;
  std::vector<double> scalar;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < calls; ++k) {
      checksum += gapstiff::shear_modulus(preset.parameters, mixture,
                                          gapstiff::State<double>{e_one, 100e3});
    }
    scalar.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::printf(
      "{\"n\": %ld, \"repeats\": %d, \"seconds_per_call\": %.9g, \"ns_per_state\": %.6g, "
      "\"scalar_ns_per_call\": %.6g, \"sum_G\": %.17g, \"checksum\": %.17g}\n",
      n, repeats, median, median * 1e9 / static_cast<double>(n),
      median_of(scalar) * 1e9 / static_cast<double>(calls), sum_G, checksum);
  return 0;
}
