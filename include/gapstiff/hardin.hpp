/// @file
/// The small-strain shear modulus of the fine matrix: Hardin's relation in the paper's form,
/// Eqs. (10)-(12):  G_m = A sigma_r f(e_m) (sigma3_m / sigma_r)^n,  f(e_m) = e_m^-alpha,
/// sigma3_m = mu_sigma sigma3.
#pragma once

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"

#include <cmath>

namespace gapstiff {

/// Eq. (11) without A: the void-ratio function f(e_m) = e_m^-alpha. Precondition: e_m > 0.
template <class T, class S>
T void_ratio_function(const T& e_m, const S& alpha) {
  using std::pow;
  return T(pow(e_m, -alpha));
}

/// Eqs. (10)-(11): G_m = A sigma_r e_m^-alpha (mu_sigma sigma3 / sigma_r)^n, in the unit of
/// sigma_r (Pa). Unchecked; preconditions: e_m > 0, sigma3 > 0, mu_sigma > 0.
/// Each power is taken by pow (correctly rounded to within an ulp), so the result carries a few
/// ulps at most; a form through exp(log(...)) would lose |ln G| ulps.
template <class T, class S>
T matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3, const T& mu_sigma) {
  using std::pow;
  const T stress_term = pow(T(mu_sigma * sigma3 / p.sigma_r), p.n);
  return T((p.A * p.sigma_r) * (void_ratio_function(e_m, p.alpha) * stress_term));
}

/// Eqs. (10)-(11) with mu_sigma = 1 (the matrix carries the overall stress).
template <class T, class S>
T matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3) {
  using std::pow;
  const T stress_term = pow(T(sigma3 / p.sigma_r), p.n);
  return T((p.A * p.sigma_r) * (void_ratio_function(e_m, p.alpha) * stress_term));
}

/// ln G_m of Eqs. (10)-(11): ln(A sigma_r) - alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r).
template <class T, class S>
T log_matrix_shear_modulus(const Parameters<S>& p, const T& e_m, const T& sigma3,
                           const T& mu_sigma) {
  using std::log;
  return T(log(p.A * p.sigma_r) - p.alpha * log(e_m) + p.n * log(T(mu_sigma * sigma3 / p.sigma_r)));
}

}  // namespace gapstiff
