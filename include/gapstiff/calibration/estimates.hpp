/// @file
/// From a solved theta and its covariance to what a fit reports: each constant's value, standard
/// error (A by the delta method) and confidence interval (theta_k +- t sd, Student's t of the
/// stage that estimated it, or of the Welch-Satterthwaite degrees of freedom where a stage-2
/// variance has a stage-1 part; clipped to the physical range, and said so), the correlation
/// matrix, the per-row results with the checked model, and the goodness of fit.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/structure.hpp"

namespace gapstiff::calibration {

namespace detail {

/// The degrees of freedom and the t quantile of the last stage that estimated constant k (NaN
/// when none did).
inline std::pair<double, double> stage_dof_and_t(const std::vector<StageReport>& stages, int k) {
  double dof = std::numeric_limits<double>::quiet_NaN();
  double t = std::numeric_limits<double>::quiet_NaN();
  for (const auto& s : stages) {
    if (s.estimates(k)) {
      dof = s.dof;
      t = s.t_quantile;
    }
  }
  return {dof, t};
}

/// The interval of constant k (not A) clipped to its physical range: alpha, eta >= 0,
/// 0 <= n <= 1, max phi_a <= phi_tilde <= 1.
inline void clip_interval(Estimate& e, int k, double lo, double hi, double max_phi) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::array<double, parameter_count> lower{0.0, 0.0, 0.0, 0.0, max_phi};
  const std::array<double, parameter_count> upper{0.0, inf, 1.0, inf, 1.0};
  const auto uk = static_cast<std::size_t>(k);
  e.lower = std::max(lo, lower[uk]);
  e.upper = std::min(hi, upper[uk]);
  if (e.lower != lo || e.upper != hi) {
    e.note = "interval clipped to the physical range (Wald interval [" +
             io::format_significant(lo, 4) + ", " + io::format_significant(hi, 4) + "])";
  }
}

}  // namespace detail

/// Fills each estimate's value from theta and, for those with an interval, its standard error,
/// interval and degrees of freedom, from the covariance V of theta (see the file comment).
/// `effective_dof` is NaN where the stage's own degrees of freedom apply.
inline void fill_estimates(std::array<Estimate, parameter_count>& est, const Theta& theta,
                           const ThetaMatrix& V, const Mask& has_interval,
                           const std::array<double, parameter_count>& effective_dof,
                           const std::vector<StageReport>& stages, double confidence,
                           const std::vector<Measurement>& rows) {
  double max_phi = 0.0;
  for (const auto& m : rows) max_phi = std::max(max_phi, m.phi_a());
  for (int k = 0; k < parameter_count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    Estimate& e = est[uk];
    if (e.status == EstimateStatus::not_applicable) continue;
    e.value = from_theta(k, theta[uk]);
    if (!has_interval[uk]) continue;
    const auto [stage_dof, stage_t] = detail::stage_dof_and_t(stages, k);
    const bool welch = std::isfinite(effective_dof[uk]);
    const double t =
        welch ? student_t_quantile(0.5 + 0.5 * confidence, effective_dof[uk]) : stage_t;
    e.dof = welch ? effective_dof[uk] : std::isfinite(t) ? stage_dof : e.dof;
    const double sd = std::sqrt(std::max(V(k, k), 0.0));
    const double lo = theta[uk] - t * sd;
    const double hi = theta[uk] + t * sd;
    if (k == ln_A) {
      e.se = e.value * sd;
      e.lower = std::exp(lo);
      e.upper = std::exp(hi);
    } else {
      e.se = sd;
      detail::clip_interval(e, k, lo, hi, max_phi);
    }
  }
}

/// The correlation matrix of V over the constants with an interval (NaN elsewhere).
inline ThetaMatrix correlation_of(const ThetaMatrix& V, const Mask& has_interval) {
  ThetaMatrix c = ThetaMatrix::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < parameter_count; ++i) {
    for (int j = 0; j < parameter_count; ++j) {
      if (has_interval[static_cast<std::size_t>(i)] && has_interval[static_cast<std::size_t>(j)] &&
          V(i, i) > 0.0 && V(j, j) > 0.0) {
        c(i, j) = V(i, j) / std::sqrt(V(i, i) * V(j, j));
      }
    }
  }
  return c;
}

/// Each row's model G with the final constants (the checked model), its residuals, the stage
/// that used it, and the goodness of fit over all rows.
inline void fill_row_results(FitResult& result, const std::vector<Measurement>& rows,
                             const std::vector<std::string>& used_in, double sigma_r) {
  const Parameters<double> p = result.model(sigma_r);
  double ss_res = 0.0;
  double ss_ln = 0.0;
  double mean_G = 0.0;
  for (const auto& m : rows) mean_G += m.G;
  mean_G /= static_cast<double>(rows.size());
  double ss_tot = 0.0;
  result.rows.clear();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Measurement& m = rows[i];
    const Mixture mix{m.psi_a, m.rho_f, m.rho_a, m.e_max_a};
    RowResult r;
    r.G_model = shear_modulus(p, mix, State<double>(m.e, m.sigma3, m.mu_sigma));
    r.residual_ln = std::log(m.G) - std::log(r.G_model);
    r.relative_error = r.G_model / m.G - 1.0;
    r.used_in = used_in[i];
    ss_res += (m.G - r.G_model) * (m.G - r.G_model);
    ss_tot += (m.G - mean_G) * (m.G - mean_G);
    ss_ln += r.residual_ln * r.residual_ln;
    if (std::abs(r.relative_error) > result.goodness.max_relative_error) {
      result.goodness.max_relative_error = std::abs(r.relative_error);
      result.goodness.max_relative_row = i;
    }
    result.rows.push_back(r);
  }
  result.goodness.N = rows.size();
  result.goodness.rmse_ln = std::sqrt(ss_ln / static_cast<double>(rows.size()));
  result.goodness.r2_G =
      ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
}

/// The warning for rows past phi_hat = 1/(1 + e_max_a), if any.
inline std::optional<std::string> regime_warning(const std::vector<Measurement>& rows) {
  std::size_t transitional = 0;
  for (const auto& m : rows) {
    if (m.e_max_a && m.phi_a() > matrix_sustained_limit(*m.e_max_a)) ++transitional;
  }
  if (transitional == 0) return std::nullopt;
  return std::to_string(transitional) +
         " row(s) have phi_a > phi_hat = 1/(1 + e_max_a): transitional structure, outside the "
         "matrix-sustained regime the model is made for";
}

}  // namespace gapstiff::calibration
