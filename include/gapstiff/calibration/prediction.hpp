/// @file
/// G with its uncertainty at states a fit was not made on, from the fit's covariance V of
/// theta = (ln A, alpha, n, eta, phi_tilde), its residual variance s^2 of ln G and its degrees of
/// freedom nu:
/// - the confidence interval of the fitted model's G (the delta method on ln G):
///     ln G +- t sqrt(g' V g),          g = d ln G / d theta at the state;
/// - the prediction interval of a new measurement there (the residual variance added):
///     ln G +- t sqrt(g' V g + s^2);
/// t is Student's quantile of nu degrees of freedom; both are exp'ed back to G. The sensitivity is
/// analytic, from ln G = ln(A sigma_r) - alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r)
/// + eta L(phi_a), L = -log1p(-phi_a / phi_tilde) (Eqs. 10-12, 16-17):
///     g = (1, -ln e_m, ln(mu_sigma sigma3 / sigma_r), L, -eta phi_a / (phi_tilde (phi_tilde - phi_a))).
/// Constants the fit did not estimate (fixed, given, held, not applicable) have zero rows and
/// columns in V: the intervals do not include their uncertainty. For scalars and Eigen arrays
/// (one element per state). Needs no Ceres: Eigen and the core (Ceres-free programs use it).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"

namespace gapstiff::calibration {

/// What the intervals need of a fit.
struct FitUncertainty {
  Parameters<double> constants{};
  ThetaMatrix covariance = ThetaMatrix::Zero();  ///< of theta (zero where not estimated)
  double residual_variance = std::numeric_limits<double>::quiet_NaN();  ///< s^2 of ln G
  double dof = std::numeric_limits<double>::quiet_NaN();                ///< N - p
  double confidence = 0.95;

  /// Student's quantile of the two-sided interval at `confidence` with `dof`; throws input_error
  /// when the fit has no degrees of freedom left (as many rows as constants: no uncertainty).
  [[nodiscard]] double t_quantile() const {
    if (!(dof > 0.0) || !(residual_variance >= 0.0)) {
      throw input_error("fit", "has no degrees of freedom left (dof = " + std::to_string(dof) +
                                   "): its uncertainty is unknown, so no interval can be given");
    }
    return student_t_quantile(0.5 + 0.5 * confidence, dof);
  }
};

/// The uncertainty of a converged fit: its constants, covariance, residual variance and
/// degrees of freedom (fit.hpp).
inline FitUncertainty uncertainty_of(const FitResult& r) {
  return FitUncertainty{r.model(r.sigma_r), r.covariance, r.residual_variance,
                        static_cast<double>(r.residual_dof), r.confidence};
}

/// G and its intervals at one state (T = double) or at every element (T = an Eigen array), Pa.
template <class T>
struct ShearModulusInterval {
  T G;
  T se_ln_G;  ///< sqrt(g' V g): the standard error of the fitted model's ln G
  T confidence_lower, confidence_upper;
  T prediction_lower, prediction_upper;
};

namespace detail {

inline double log_of(double x) { return std::log(x); }
template <class Derived>
auto log_of(const Eigen::ArrayBase<Derived>& x) {
  return x.log();
}
inline double log1p_of(double x) { return std::log1p(x); }
template <class Derived>
auto log1p_of(const Eigen::ArrayBase<Derived>& x) {
  return x.log1p();
}
inline double sqrt_of(double x) { return std::sqrt(x); }
template <class Derived>
auto sqrt_of(const Eigen::ArrayBase<Derived>& x) {
  return x.sqrt();
}
inline double exp_of(double x) { return std::exp(x); }
template <class Derived>
auto exp_of(const Eigen::ArrayBase<Derived>& x) {
  return x.exp();
}

}  // namespace detail

/// The sensitivity d ln G / d theta at the states (see the file comment): one T per entry of
/// theta. Valid states only (shear_modulus_interval checks them first).
template <class T>
std::array<T, parameter_count> log_shear_modulus_sensitivity(const Parameters<double>& p,
                                                             const Mixture& m, const State<T>& s) {
  using detail::log1p_of;
  using detail::log_of;
  const T e_m = matrix_void_ratio_unchecked(s.e, m.psi_a, m.rho_f, m.rho_a);
  const T phi_a = coarse_volume_fraction_unchecked(s.e, m.psi_a, m.rho_f, m.rho_a);
  const T ln_e_m = log_of(e_m);
  T ones = gapstiff::detail::ones_like(s.e);
  T d_alpha = -ln_e_m;
  T d_n = log_of(T(s.mu_sigma * s.sigma3 / p.sigma_r));
  T d_eta = -log1p_of(T(-phi_a / p.phi_tilde));
  T d_phi_tilde = -p.eta * phi_a / (p.phi_tilde * (p.phi_tilde - phi_a));
  return {std::move(ones), std::move(d_alpha), std::move(d_n), std::move(d_eta),
          std::move(d_phi_tilde)};
}

/// g' V g at the states, from the sensitivity g (one T per entry of theta).
template <class T>
T quadratic_form(const ThetaMatrix& V, const std::array<T, parameter_count>& g) {
  T q = g[0] * 0.0;
  for (int i = 0; i < parameter_count; ++i) {
    for (int j = 0; j < parameter_count; ++j) {
      const double v = V(i, j);
      if (v != 0.0) q = q + v * g[static_cast<std::size_t>(i)] * g[static_cast<std::size_t>(j)];
    }
  }
  return q;
}

/// G with its confidence and prediction intervals at the states (see the file comment). The
/// states are checked as shear_modulus checks them (invalid_state); a fit without degrees of
/// freedom is refused (input_error).
template <class T>
ShearModulusInterval<T> shear_modulus_interval(const FitUncertainty& u, const Mixture& m,
                                               const State<T>& s) {
  const double t = u.t_quantile();
  ShearModulusInterval<T> r{shear_modulus(u.constants, m, s), {}, {}, {}, {}, {}};
  const T var = quadratic_form(u.covariance, log_shear_modulus_sensitivity(u.constants, m, s));
  r.se_ln_G = detail::sqrt_of(T(var));
  const T half_ci = t * r.se_ln_G;
  const T half_pi = t * detail::sqrt_of(T(var + u.residual_variance));
  r.confidence_lower = r.G * detail::exp_of(T(-half_ci));
  r.confidence_upper = r.G * detail::exp_of(T(half_ci));
  r.prediction_lower = r.G * detail::exp_of(T(-half_pi));
  r.prediction_upper = r.G * detail::exp_of(T(half_pi));
  return r;
}

}  // namespace gapstiff::calibration
