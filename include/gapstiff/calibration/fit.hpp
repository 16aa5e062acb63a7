/// @file
/// Calibration of the model constants (ln A, alpha, n, eta, phi_tilde) on a Dataset with Ceres:
/// - stage 1, matrix: ln A, alpha, n from the rows with no coarse fraction;
/// - stage 2, structure: eta (and phi_tilde when asked) from the mixture rows, matrix fixed;
/// - joint: every free constant on every row.
/// Residuals are r_i = ln G_model - ln G_i (residual.hpp); starts are closed-form
/// (linear_start.hpp); constants the data cannot identify are held at their given or preset value
/// and reported as such (identifiability.hpp). Standard errors come from ceres::Covariance scaled
/// by the residual variance s^2 = 2 cost / (N - p); 95 % intervals use Student's t with N - p
/// degrees of freedom (stage.hpp, estimates.hpp). In the two-stage fit the stage-2 covariance
/// includes the propagated stage-1 uncertainty (two-step estimator: V = T V1 T' + V2,
/// T = I + d theta2 / d theta1).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/estimates.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/residual.hpp"
#include "gapstiff/calibration/residual_statistics.hpp"
#include "gapstiff/calibration/stage.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::calibration {

namespace detail {

/// The constants at the start: each fixed one held (--fix), the others at the reference's value
/// or a neutral one; the fallback of each is its fixed value, else the reference's.
inline FitState start_constants(const Dataset& data, const FitOptions& o, Mask& free) {
  FitState w;
  w.source = data.source;
  w.fallback = o.reference;
  w.fallback_name = o.reference_label();
  free.fill(true);
  const std::array<double, parameter_count> neutral{100.0, 1.0, 0.5, 1.0, 0.7};
  for (int k = 0; k < parameter_count; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (o.fixed[uk]) w.fallback[uk] = o.fixed[uk];
    double v = o.reference[uk] ? *o.reference[uk] : neutral[uk];
    if (o.fixed[uk]) {
      v = *o.fixed[uk];
      free[uk] = false;
      w.estimates[uk].status = EstimateStatus::fixed_by_user;
      w.estimates[uk].note = "fixed by --fix";
    }
    if (k == ln_A && !(v > 0.0)) {
      throw input_error("A", "must be > 0 (got " + io::format_significant(v, 4) +
                                 " as a fixed or reference value)");
    }
    w.theta[uk] = to_theta(k, v);
    w.estimates[uk].value = v;
  }
  return w;
}

/// eta and phi_tilde: not applicable without mixture rows; else phi_tilde given (the data's
/// e_min_a, else the reference) unless it is fixed or to be fitted. Throws input_error when the
/// mixture rows need a phi_tilde that nothing gives.
inline void settle_structure_constants(FitState& w, Mask& free, const Dataset& data,
                                       const FitOptions& o, bool mixture_rows) {
  if (!mixture_rows) {
    for (const std::size_t k : {std::size_t{eta_index}, std::size_t{phi_tilde_index}}) {
      if (!free[k]) continue;
      free[k] = false;
      w.estimates[k].status = EstimateStatus::not_applicable;
      w.estimates[k].value = std::numeric_limits<double>::quiet_NaN();
      w.estimates[k].note = "no mixture rows";
    }
    return;
  }
  if (!free[phi_tilde_index] || o.fit_phi_tilde) return;
  const std::optional<GivenPhiTilde> given = given_phi_tilde(data, o);
  if (!given) {
    throw input_error(
        data.source,
        "phi_tilde (densest packing of the aggregates) is needed for the mixture rows: add an "
        "e_min_a column, or give --fix phi_tilde=VALUE, --preset KEY or --fit-phi-tilde");
  }
  free[phi_tilde_index] = false;
  Estimate& e = w.estimates[phi_tilde_index];
  e.status = EstimateStatus::fixed_given;
  e.note = given->note;
  if (given->source == PhiTildeSource::data) {
    w.theta[phi_tilde_index] = given->value;
    e.value = given->value;
  }
}

/// Refuses a mixture row at or past a given phi_tilde: aggregate-sustained, outside the model.
inline void refuse_aggregate_sustained(const Dataset& data, const std::vector<Measurement>& mixture,
                                       double phi_tilde) {
  for (const auto& m : mixture) {
    if (!(m.phi_a() < phi_tilde)) {
      throw input_error(data.source, m.line, 0,
                        "phi_a = " + io::format_significant(m.phi_a(), 4) +
                            " >= phi_tilde = " + io::format_significant(phi_tilde, 4) +
                            ": aggregate-sustained, outside the model (matrix-sustained only)");
    }
  }
}

/// The matrix stage as an earlier fit left it: its constants, covariance and stage report.
inline StageReport take_matrix_stage(FitState& w, const FitResult& prior, StageCovariance& out) {
  out = StageCovariance{};
  for (int k = 0; k < 3; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const Estimate& pe = prior.parameters[uk];
    w.theta[uk] = to_theta(k, pe.value);
    w.estimates[uk] = pe;
    out.has_interval[uk] = pe.has_interval();
  }
  out.covariance.topLeftCorner<3, 3>() = prior.covariance.topLeftCorner<3, 3>();
  StageReport r;
  for (const auto& st : prior.stages) {
    if (st.estimates(ln_A) || st.estimates(alpha_index)) r = st;
  }
  r.name = "matrix (given)";
  r.seconds = 0.0;
  return r;
}

/// The two-step covariance of the structure stage's constants: V = T V1 T' + V2 with
/// T = I + d theta2 / d theta1, d theta2 / d theta1 = -(J2' J2)^-1 J2' J1 on the stage-2 rows;
/// and the Welch-Satterthwaite degrees of freedom of each stage-2 variance (a stage-1 part with
/// dof1, a stage-2 part with dof2).
inline ThetaMatrix propagate_matrix_uncertainty(const StageCovariance& s1, const StageReport& r1,
                                                const StageCovariance& s2, const StageReport& r2,
                                                const std::vector<Measurement>& mixture,
                                                const Theta& theta, double sigma_r,
                                                std::array<double, parameter_count>& dof) {
  std::vector<int> i1;
  std::vector<int> i2;
  for (int k = 0; k < parameter_count; ++k) {
    if (s1.has_interval[static_cast<std::size_t>(k)]) i1.push_back(k);
    if (s2.has_interval[static_cast<std::size_t>(k)]) i2.push_back(k);
  }
  ThetaMatrix T = ThetaMatrix::Identity();
  if (!i1.empty() && !i2.empty()) {
    const Eigen::MatrixXd J = residual_jacobian(mixture, theta, sigma_r);
    Eigen::MatrixXd J2(J.rows(), static_cast<Eigen::Index>(i2.size()));
    Eigen::MatrixXd J1(J.rows(), static_cast<Eigen::Index>(i1.size()));
    for (std::size_t j = 0; j < i2.size(); ++j) J2.col(static_cast<Eigen::Index>(j)) = J.col(i2[j]);
    for (std::size_t j = 0; j < i1.size(); ++j) J1.col(static_cast<Eigen::Index>(j)) = J.col(i1[j]);
    const Eigen::MatrixXd D = -(J2.transpose() * J2).ldlt().solve(J2.transpose() * J1);
    for (std::size_t a = 0; a < i2.size(); ++a) {
      for (std::size_t b = 0; b < i1.size(); ++b) {
        T(i2[a], i1[b]) = D(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      }
    }
  }
  ThetaMatrix V = T * s1.covariance * T.transpose() + s2.covariance;
  const ThetaMatrix V1p = T * s1.covariance * T.transpose();
  for (const int k : i2) {
    const double c1 = V1p(k, k);
    const double c2 = s2.covariance(k, k);
    const double d1 = r1.dof;
    const double d2 = r2.dof;
    if (d1 > 0 && d2 > 0 && c1 + c2 > 0.0) {
      dof[static_cast<std::size_t>(k)] = (c1 + c2) * (c1 + c2) / (c1 * c1 / d1 + c2 * c2 / d2);
    }
  }
  return V;
}

/// A fit that stopped at a stage that did not converge.
inline FitResult not_converged(FitResult result, const StageReport& rep, const FitState& w) {
  result.converged = false;
  result.failure = "the " + rep.name + " fit did not converge (" + rep.termination + ")";
  result.warnings = w.warnings;
  return result;
}

/// calibrate() with, optionally, the matrix stage taken from an earlier fit (fit_structure).
inline FitResult calibrate_impl(const Dataset& data, const FitOptions& o, const FitResult* prior) {
  FitResult result;
  result.stage = o.stage;
  result.loss = o.loss;
  result.confidence = o.confidence;
  result.sigma_r = o.sigma_r;
  if (data.rows.empty()) throw input_error(data.source, "no data rows");
  std::vector<Measurement> matrix;
  std::vector<Measurement> mixture;
  for (const auto& m : data.rows) (m.is_matrix() ? matrix : mixture).push_back(m);

  Mask free{};
  FitState w = start_constants(data, o, free);
  settle_structure_constants(w, free, data, o, !mixture.empty());
  if (!mixture.empty() && !free[phi_tilde_index]) {
    refuse_aggregate_sustained(data, mixture, w.theta[phi_tilde_index]);
  }
  result.stage = prior ? Stage::two_stage : o.stage;
  if (result.stage == Stage::two_stage && matrix.empty() && !prior) {
    result.stage = Stage::joint;
    w.warnings.emplace_back(
        "no rows without coarse fraction (psi_a = 0): the matrix stage is "
        "impossible, so every constant is fitted jointly on the mixture rows");
  }

  ThetaMatrix V = ThetaMatrix::Zero();
  Mask has_interval{};
  std::array<double, parameter_count> effective_dof{};
  effective_dof.fill(std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> used(data.rows.size());
  if (result.stage == Stage::joint) {
    StageCovariance c;
    const StageReport rep = run_stage(w, free, data.rows, "joint", o, c);
    result.stages.push_back(rep);
    if (!rep.converged) return not_converged(result, rep, w);
    V = c.covariance;
    has_interval = c.has_interval;
    std::fill(used.begin(), used.end(), "joint");
  } else {
    Mask f1 = free;
    f1[eta_index] = f1[phi_tilde_index] = false;
    StageCovariance c1;
    const StageReport r1 =
        prior ? take_matrix_stage(w, *prior, c1) : run_stage(w, f1, matrix, "matrix", o, c1);
    result.stages.push_back(r1);
    if (!r1.converged) return not_converged(result, r1, w);
    V = c1.covariance;
    has_interval = c1.has_interval;
    if (!mixture.empty()) {
      Mask f2 = free;
      f2[ln_A] = f2[alpha_index] = f2[n_index] = false;
      StageCovariance c2;
      const StageReport r2 = run_stage(w, f2, mixture, "structure", o, c2);
      result.stages.push_back(r2);
      if (!r2.converged) return not_converged(result, r2, w);
      V = propagate_matrix_uncertainty(c1, r1, c2, r2, mixture, w.theta, o.sigma_r, effective_dof);
      for (std::size_t k = 0; k < has_interval.size(); ++k) {
        has_interval[k] = c1.has_interval[k] || c2.has_interval[k];
      }
    }
    for (std::size_t i = 0; i < data.rows.size(); ++i) {
      used[i] = data.rows[i].is_matrix() ? "matrix" : "structure";
    }
  }

  result.converged = true;
  fill_estimates(w.estimates, w.theta, V, has_interval, effective_dof, result.stages, o.confidence,
                 data.rows);
  result.parameters = w.estimates;
  result.covariance = V;
  result.correlation = correlation_of(V, has_interval);
  fill_row_results(result, data.rows, used, o.sigma_r);
  fill_residual_statistics(result, data.rows, w.theta, o.sigma_r, prior != nullptr);
  if (const auto warning = regime_warning(data.rows)) w.warnings.push_back(*warning);
  result.warnings = w.warnings;
  return result;
}

}  // namespace detail

/// Calibrates the model on `data` (see the file comment): two-stage (matrix, then structure) or
/// joint, as options.stage says. Throws input_error naming the data when they cannot support the
/// fit (fewer rows than free parameters, an unidentifiable constant with no value to hold it at,
/// phi_tilde unknown, phi_a >= phi_tilde). A Ceres run that does not converge returns
/// converged = false with the reason in `failure` (require_converged turns it into a run_error);
/// no estimates are filled.
inline FitResult calibrate(const Dataset& data, const FitOptions& options = {}) {
  return detail::calibrate_impl(data, options, nullptr);
}

/// Throws run_error naming the data when the fit did not converge.
inline void require_converged(const FitResult& r, const std::string& source) {
  if (!r.converged) throw run_error(source + ": " + r.failure + "; no result is reported");
}

/// Stage 1 alone: A, alpha, n from the rows with no coarse fraction (the other rows are ignored).
inline FitResult fit_matrix(const Dataset& data, FitOptions options = {}) {
  Dataset m = data;
  m.rows.clear();
  for (const auto& r : data.rows) {
    if (r.is_matrix()) m.rows.push_back(r);
  }
  if (m.rows.empty()) {
    throw input_error(data.source,
                      "no rows without coarse fraction (psi_a = 0) for the matrix fit");
  }
  options.stage = Stage::two_stage;
  return calibrate(m, options);
}

/// Stage 2 alone: eta (and phi_tilde when asked) from the mixture rows of `data`, with A, alpha
/// and n held at the values of an earlier converged fit (`matrix`, e.g. fit_matrix on another
/// file); that fit's covariance is propagated into the intervals as in the two-stage fit.
inline FitResult fit_structure(const Dataset& data, const FitResult& matrix,
                               FitOptions options = {}) {
  if (!matrix.converged) {
    throw input_error("matrix fit", "did not converge (" + matrix.failure +
                                        "): it cannot hold A, alpha and n for the structure fit");
  }
  Dataset mix = data;
  mix.rows.clear();
  for (const auto& r : data.rows) {
    if (!r.is_matrix()) mix.rows.push_back(r);
  }
  if (mix.rows.empty()) {
    throw input_error(data.source, "no mixture rows (psi_a > 0) for the structure fit");
  }
  for (std::size_t k = 0; k < 3; ++k) options.fixed[k].reset();
  return detail::calibrate_impl(mix, options, &matrix);
}

/// Every free constant on every row at once.
inline FitResult fit_joint(const Dataset& data, FitOptions options = {}) {
  options.stage = Stage::joint;
  return calibrate(data, options);
}

}  // namespace gapstiff::calibration
