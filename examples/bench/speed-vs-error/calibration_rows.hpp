// Calibration rows of the speed-against-error report: the closed-form start alone, the two-stage
// Ceres fit and the joint Ceres fit, each with plain least squares and with a robust loss, on
// data synthesized from a Table 2 preset with known constants (seeded multiplicative noise; a
// second data set with one-sided outliers). The error is measured against the generating truth:
// max |estimate / truth - 1| over A, alpha, n, eta (phi_tilde is given by the data, not fitted).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <gapstiff/calibration/fit.hpp>
#include <gapstiff/calibration/linear_start.hpp>
#include <gapstiff/calibration/synthetic.hpp>
#include <gapstiff/io/format.hpp>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "report.hpp"

namespace speed_vs_error {

struct CalibrationRowSettings {
  std::vector<std::size_t> rows{30, 1000, 100000};  ///< data set sizes
  double noise = 0.01;          ///< log-normal noise on G (standard deviation of ln G)
  double outlier_share = 0.05;  ///< share of rows made outliers in the second data set
  double outlier_factor = 0.6;  ///< an outlier's G is multiplied by this
  gapstiff::calibration::LossKind robust = gapstiff::calibration::LossKind::huber;
  double loss_scale = 0.1;  ///< ln G residual where the robust loss starts down-weighting
  double max_seconds_per_method = 20.0;  ///< fewer repeats when one method-size would take longer
  std::uint64_t seed = 20261213;
};

/// N design points: every third row pure fines, the rest mixtures with psi_a in [0.05, 0.5];
/// matrix void ratio in [0.55, 0.9]; sigma3 log-uniform in [50, 400] kPa.
inline std::vector<gapstiff::calibration::DesignPoint> calibration_design(std::size_t N,
                                                                          std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const auto& P = gapstiff::presets::dem_spherical;
  std::vector<gapstiff::calibration::DesignPoint> d;
  d.reserve(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double psi = i % 3 == 0 ? 0.0 : 0.05 + 0.45 * u();
    const double e_m = 0.55 + 0.35 * u();
    const double s = gapstiff::aggregate_solid_share(psi, P.rho_f, P.rho_a);
    d.push_back({e_m * (1.0 - s), psi, 50e3 * std::pow(8.0, u()), ""});
  }
  return d;
}

/// Makes every row whose index is in the outlier set an outlier (G x factor): indices
/// floor((k + 0.5) / share) for k = 0, 1, ... (evenly spread, both matrix and mixture rows).
inline std::size_t add_outliers(gapstiff::calibration::Dataset& d, double share, double factor) {
  std::size_t count = 0;
  if (share <= 0.0) return 0;
  for (std::size_t k = 0;; ++k) {
    const auto i = static_cast<std::size_t>((static_cast<double>(k) + 0.5) / share);
    if (i >= d.rows.size()) break;
    d.rows[i].G *= factor;
    ++count;
  }
  return count;
}

/// max |estimate / truth - 1| over A, alpha, n, eta; NaN when any estimate is not finite.
inline double max_parameter_error(const double estimate[4], const gapstiff::Parameters<double>& t) {
  const double truth[4] = {t.A, t.alpha, t.n, t.eta};
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double r = std::abs(estimate[k] / truth[k] - 1.0);
    if (!std::isfinite(r)) return std::numeric_limits<double>::quiet_NaN();
    worst = std::max(worst, r);
  }
  return worst;
}

/// Median time of `f` with the repeat count adapted to its cost: one untimed warm-up run, one
/// timed run to learn the cost, then at least `repeats` runs (more, up to 1000, while they take
/// under 0.2 s together, so short fits get a stable median), fewer when `repeats` runs would take
/// longer than `budget` seconds (never fewer than one). `used` returns the count.
template <class F>
double adaptive_median_seconds(int repeats, double budget, int& used, F&& f) {
  f();  // warm-up: first-call costs (allocations, Ceres's logging set-up) are not the method's
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int n = std::max(repeats, std::min(1000, static_cast<int>(0.2 / std::max(one, 1e-9))));
  if (one * n > budget) n = std::max(1, static_cast<int>(budget / one));
  used = n;
  if (n == 1) return one;
  return median_seconds(n, f, /*warm_up=*/false);  // warmed up above
}

inline void calibration_rows(std::vector<Row>& rows, const CalibrationRowSettings& cs,
                             int repeats) {
  namespace cal = gapstiff::calibration;
  const auto& P = gapstiff::presets::dem_spherical;
  const char* kind = "max |p / p_true - 1|, p = A, alpha, n, eta";
  const std::string robust = std::string(cal::to_string(cs.robust)) + " loss (scale " +
                             gapstiff::io::format_significant(cs.loss_scale, 3) + " in ln G)";
  for (const std::size_t N : cs.rows) {
    cal::Dataset clean = cal::synthesize(P, calibration_design(N, cs.seed), cs.noise, cs.seed + 1);
    cal::Dataset dirty = clean;
    const std::size_t n_out = add_outliers(dirty, cs.outlier_share, cs.outlier_factor);
    char noise[160];
    std::snprintf(noise, sizeof noise, "%zu rows, %.3g %% noise", N, 100.0 * cs.noise);
    char outl[160];
    std::snprintf(outl, sizeof outl, "%zu rows, %.3g %% noise + %zu outliers (G x %.3g)", N,
                  100.0 * cs.noise, n_out, cs.outlier_factor);
    const double budget = cs.max_seconds_per_method;
    for (const cal::Dataset* d : {&clean, &dirty}) {
      const std::string data = d == &clean ? noise : outl;
      // Closed form: linear least squares in ln G on every row, phi_tilde given by the data.
      {
        const cal::Theta start{0.0, 0.0, 0.0, 0.0, 1.0 / (1.0 + d->e_min_a.value())};
        const cal::Mask free{true, true, true, true, false};
        cal::LinearSolution s{};
        int used = 0;
        const double t = adaptive_median_seconds(
            repeats, budget, used, [&] { s = cal::linear_least_squares(d->rows, start, free); });
        const double est[4] = {std::exp(s.theta[0]), s.theta[1], s.theta[2], s.theta[3]};
        rows.push_back(Row{"calibration", "closed-form start only (linear LS in ln G, QR)",
                           data + ", median of " + std::to_string(used), t, "fit",
                           max_parameter_error(est, P.parameters), kind});
      }
      for (const cal::Stage stage : {cal::Stage::two_stage, cal::Stage::joint}) {
        for (const cal::LossKind loss : {cal::LossKind::none, cs.robust}) {
          cal::FitOptions o;
          o.stage = stage;
          o.loss = loss;
          o.loss_scale = cs.loss_scale;
          cal::FitResult r;
          int used = 0;
          const double t =
              adaptive_median_seconds(repeats, budget, used, [&] { r = cal::calibrate(*d, o); });
          double err = std::numeric_limits<double>::quiet_NaN();
          int iterations = 0;
          for (const auto& st : r.stages) iterations += st.iterations;
          if (r.converged) {
            const double est[4] = {r.parameters[0].value, r.parameters[1].value,
                                   r.parameters[2].value, r.parameters[3].value};
            err = max_parameter_error(est, P.parameters);
          }
          const std::string method =
              std::string(stage == cal::Stage::joint ? "joint Ceres"
                                                     : "two-stage Ceres (matrix, structure)") +
              ", " + (loss == cal::LossKind::none ? "least squares" : robust);
          rows.push_back(Row{"calibration", method,
                             data + ", " + std::to_string(iterations) + " iterations, median of " +
                                 std::to_string(used) + (r.converged ? "" : ", NOT CONVERGED"),
                             t, "fit", err, kind});
        }
      }
    }
    std::fprintf(stderr, "gapstiff-speed-vs-error: calibration, %zu rows done\n", N);
  }
}

}  // namespace speed_vs_error
