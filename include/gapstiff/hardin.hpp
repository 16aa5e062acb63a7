/// @file
/// The small-strain shear modulus of the fine matrix: Hardin's relation in the paper's form,
/// Eqs. (10)-(12):  G_m = A sigma_r f(e_m) (sigma3_m / sigma_r)^n,  f(e_m) = e_m^-alpha,
/// sigma3_m = mu_sigma sigma3.
/// `name(...)` checks and throws gapstiff::invalid_state; `name_unchecked(...)` is the kernel.
#pragma once

#include <cmath>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"

namespace gapstiff {

/// Eq. (11) without A: the void-ratio function f(e_m) = e_m^-alpha. Precondition: e_m > 0.
template <class T, class S>
T void_ratio_function_unchecked(const T& e_m, const S& alpha) {
  using std::pow;
  return T(pow(e_m, -alpha));
}

/// Eqs. (10)-(11): G_m = A sigma_r e_m^-alpha (mu_sigma sigma3 / sigma_r)^n, in the unit of
/// sigma_r (Pa), as (A sigma_r) exp(-alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r)): two
/// logarithms and an exponential, the same arithmetic as shear_modulus_unchecked so that G = G_m
/// exactly at psi_a = 0. Unchecked; preconditions: e_m > 0, sigma3 > 0, mu_sigma > 0.
template <class T, class S>
T matrix_shear_modulus_unchecked(const Parameters<S>& p, const T& e_m, const T& sigma3,
                                 const T& mu_sigma) {
  using std::exp;
  using std::log;
  const T exponent = T(-p.alpha * log(e_m) + p.n * log(T(mu_sigma * sigma3 / p.sigma_r)));
  return T((p.A * p.sigma_r) * exp(exponent));
}

/// Eqs. (10)-(11) with mu_sigma = 1 (the matrix carries the overall stress).
template <class T, class S>
T matrix_shear_modulus_unchecked(const Parameters<S>& p, const T& e_m, const T& sigma3) {
  return matrix_shear_modulus_unchecked(p, e_m, sigma3, detail::ones_like(e_m));
}

/// Eq. (10) for a given value F of the void-ratio function (Eq. 11 or another, see
/// void_ratio_functions.hpp): G_m = A sigma_r F (mu_sigma sigma3 / sigma_r)^n. Unchecked.
template <class T, class S>
T matrix_shear_modulus_of_f_unchecked(const Parameters<S>& p, const T& F, const T& sigma3,
                                      const T& mu_sigma) {
  using std::pow;
  const T stress_term = pow(T(mu_sigma * sigma3 / p.sigma_r), p.n);
  return T((p.A * p.sigma_r) * (F * stress_term));
}

/// Eqs. (10)-(11) from two powers (the slower three-power reference form, see homogenized.hpp).
template <class T, class S>
T matrix_shear_modulus_from_powers_unchecked(const Parameters<S>& p, const T& e_m, const T& sigma3,
                                             const T& mu_sigma) {
  return matrix_shear_modulus_of_f_unchecked(p, void_ratio_function_unchecked(e_m, p.alpha), sigma3,
                                             mu_sigma);
}

/// ln G_m of Eqs. (10)-(11): ln(A sigma_r) - alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r).
template <class T, class S>
T log_matrix_shear_modulus_unchecked(const Parameters<S>& p, const T& e_m, const T& sigma3,
                                     const T& mu_sigma) {
  using std::log;
  return T(log(p.A * p.sigma_r) - p.alpha * log(e_m) + p.n * log(T(mu_sigma * sigma3 / p.sigma_r)));
}

// ---------------------------------------------------------------------------------------------
// Checked versions.

namespace detail {
/// alpha finite and >= 0 (the exponent of Eq. 11).
template <class S>
Diagnostic check_alpha(const S& alpha) noexcept {
  return check_range("alpha", alpha, 0.0L, true, inf, false, "finite and >= 0");
}

/// A > 0, alpha >= 0, 0 <= n <= 1, sigma_r > 0 (the parameters Eqs. 10-11 use).
template <class S>
Diagnostic check_matrix_parameters(const Parameters<S>& p) noexcept {
  return first_failure(check_positive("A", p.A), check_alpha(p.alpha),
                       check_range("n", p.n, 0.0L, true, 1.0L, true, "[0, 1]"),
                       check_positive("sigma_r", p.sigma_r));
}
}  // namespace detail

template <class T, class S>
T void_ratio_function(const T& e_m, const S& alpha) {
  throw_if_invalid(first_failure(check_positive("e_m", e_m), detail::check_alpha(alpha)));
  T f = void_ratio_function_unchecked(e_m, alpha);
  throw_if_invalid(detail::check_result("f(e_m)", f));
  return f;
}

/// Checks for the matrix modulus: parameters, e_m > 0, sigma3 > 0, mu_sigma > 0.
template <class T, class S>
Diagnostic check_matrix_inputs(const Parameters<S>& p, const T& e_m, const T& sigma3,
                               const T& mu_sigma) noexcept {
  return first_failure(detail::check_matrix_parameters(p), check_positive("e_m", e_m),
                       check_positive("sigma3", sigma3), check_positive("mu_sigma", mu_sigma));
}

template <class T, class S>
T matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3, const T& mu_sigma) {
  throw_if_invalid(check_matrix_inputs(p, e_m, sigma3, mu_sigma));
  T g = matrix_shear_modulus_unchecked(p, e_m, sigma3, mu_sigma);
  throw_if_invalid(detail::check_modulus("G_m", g));
  return g;
}

template <class T, class S>
T matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3) {
  return matrix_shear_modulus(p, e_m, sigma3, detail::ones_like(e_m));
}

template <class T, class S>
T log_matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3,
                           const T& mu_sigma) {
  throw_if_invalid(check_matrix_inputs(p, e_m, sigma3, mu_sigma));
  T lg = log_matrix_shear_modulus_unchecked(p, e_m, sigma3, mu_sigma);
  throw_if_invalid(detail::check_result("ln G_m", lg));
  return lg;
}

/// Non-throwing matrix modulus.
template <class T, class S>
Outcome<T> try_matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3,
                                    const T& mu_sigma) noexcept {
  Diagnostic d = check_matrix_inputs(p, e_m, sigma3, mu_sigma);
  if (!d.ok()) return Outcome<T>{e_m, d};
  T g = matrix_shear_modulus_unchecked(p, e_m, sigma3, mu_sigma);
  d = detail::check_modulus("G_m", g);
  return Outcome<T>{std::move(g), d};
}

}  // namespace gapstiff
