// Benchmark (not a test): time of a full calibrate() call (identifiability, closed-form start,
// Ceres, covariance, per-row results) for 30, 1,000 and 100,000 rows, two-stage and joint, with
// phi_tilde given and fitted, and the worst relative parameter error against the generating
// truth (dem-spherical constants, 3 % log-normal noise).
//   gapstiff-bench-calibration            (median of repeated runs; a few seconds in Release)
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "gapstiff/calibration/fit.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/synthetic.hpp"

namespace cal = gapstiff::calibration;

namespace {

/// N rows: a third pure fines, the rest mixtures, e in [0.5, 0.9], sigma3 log-uniform in
/// [50, 400] kPa, psi_a in [0.05, 0.5].
std::vector<cal::DesignPoint> random_design(std::size_t N, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<cal::DesignPoint> d;
  for (std::size_t i = 0; i < N; ++i) {
    const double psi = i % 3 == 0 ? 0.0 : 0.05 + 0.45 * u(rng);
    const double e_m = 0.55 + 0.35 * u(rng);
    const double e = e_m * (1.0 - psi);  // equal densities: s = psi_a
    d.push_back({e, psi, 50e3 * std::pow(8.0, u(rng)), ""});
  }
  return d;
}

}  // namespace

int main() {
  const auto& P = gapstiff::presets::dem_spherical;
  const std::array<double, cal::parameter_count> truth = cal::values_of(P.parameters);
  std::printf("gapstiff calibration benchmark (dem-spherical truth, 3 %% noise, one thread)\n");
  std::printf("%8s  %-10s %-12s %6s %12s %12s %11s   %s\n", "rows", "stage", "phi_tilde", "reps",
              "median ms", "Ceres ms", "iterations",
              "worst |rel. error| (A, alpha, n, eta[, phi_tilde])");
  for (std::size_t N : {std::size_t{30}, std::size_t{1000}, std::size_t{100000}}) {
    const cal::Dataset d = cal::synthesize(P, random_design(N, 42), 0.03, 7);
    const int reps = N <= 30 ? 400 : N <= 1000 ? 40 : 3;
    for (cal::Stage stage : {cal::Stage::two_stage, cal::Stage::joint}) {
      for (bool fit_pt : {false, true}) {
        cal::FitOptions o;
        o.stage = stage;
        o.fit_phi_tilde = fit_pt;
        std::vector<double> wall, ceres_ms;
        cal::FitResult r;
        for (int k = 0; k < reps; ++k) {
          const auto t0 = std::chrono::steady_clock::now();
          r = cal::calibrate(d, o);
          wall.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count());
          double c = 0.0;
          for (const auto& s : r.stages) c += 1e3 * s.seconds;
          ceres_ms.push_back(c);
        }
        std::sort(wall.begin(), wall.end());
        std::sort(ceres_ms.begin(), ceres_ms.end());
        int iters = 0;
        for (const auto& s : r.stages) iters += s.iterations;
        double worst = 0.0;
        for (std::size_t k = 0; k < (fit_pt ? 5U : 4U); ++k) {
          worst = std::max(worst, std::abs(r.parameters[k].value / truth[k] - 1.0));
        }
        std::printf("%8zu  %-10s %-12s %6d %12.4f %12.4f %11d   %.2e%s\n", N, cal::to_string(stage),
                    fit_pt ? "fitted" : "given", reps, wall[wall.size() / 2],
                    ceres_ms[ceres_ms.size() / 2], iters, worst,
                    r.converged ? "" : "  (NOT CONVERGED)");
      }
    }
  }
  return 0;
}
