// An independent high-precision evaluation of the model, written from the paper's printed
// equations (Eqs. 3, 10-12, 16 corrected) in quad precision (__float128, 113-bit mantissa), used
// as the reference for accuracy tests. It shares no code with the library.
#pragma once

#include <cmath>
#include <gapstiff/parameters.hpp>

#if defined(__SIZEOF_FLOAT128__) && !defined(__clang__)
#include <quadmath.h>
using ref_real = __float128;
inline ref_real ref_pow(ref_real x, ref_real y) { return powq(x, y); }
#else
using ref_real = long double;
inline ref_real ref_pow(ref_real x, ref_real y) { return std::pow(x, y); }
#endif

struct ReferenceState {
  double e, psi_a, rho_f, rho_a, sigma3, mu_sigma;
};

/// Eq. (3) as printed: r = psi rho_f / ((1 - psi) rho_a), e_m = (1 + r) e.
inline ref_real ref_matrix_void_ratio(const ReferenceState& s) {
  const ref_real r = ref_real(s.psi_a) * s.rho_f / ((1 - ref_real(s.psi_a)) * s.rho_a);
  return (1 + r) * ref_real(s.e);
}

/// Eq. (2) with e_m from Eq. (3), simplified exactly: phi = r / ((1 + r)(1 + e)).
inline ref_real ref_coarse_volume_fraction(const ReferenceState& s) {
  const ref_real r = ref_real(s.psi_a) * s.rho_f / ((1 - ref_real(s.psi_a)) * s.rho_a);
  return r / ((1 + r) * (1 + ref_real(s.e)));
}

/// G = A sigma_r e_m^-alpha (mu sigma3 / sigma_r)^n (phi_t / (phi_t - phi))^eta.
inline ref_real ref_shear_modulus(const gapstiff::Parameters<double>& p, const ReferenceState& s) {
  const ref_real e_m = ref_matrix_void_ratio(s);
  const ref_real phi = ref_coarse_volume_fraction(s);
  const ref_real g_m = ref_real(p.A) * p.sigma_r * ref_pow(e_m, -ref_real(p.alpha)) *
                       ref_pow(ref_real(s.mu_sigma) * s.sigma3 / p.sigma_r, ref_real(p.n));
  const ref_real xi =
      ref_pow(ref_real(p.phi_tilde) / (ref_real(p.phi_tilde) - phi), ref_real(p.eta));
  return g_m * xi;
}

/// The condition number of G with respect to its inputs (sum of |d ln G / d ln x| over e, psi_a,
/// sigma3): a correctly working double evaluation is within a few times (1 + cond) ulps.
/// With psi_exact, the psi_a term is left out: for an algorithm whose only use of psi_a is the
/// exact difference 1 - psi_a, ill-conditioning in psi_a costs nothing.
inline double condition_number(const gapstiff::Parameters<double>& p, const ReferenceState& s,
                               bool psi_exact = false) {
  const double r = s.psi_a * s.rho_f / ((1 - s.psi_a) * s.rho_a);
  const double phi = r / ((1 + r) * (1 + s.e));
  const double pole = p.eta * phi / (p.phi_tilde - phi);
  const double cond_e = p.alpha + pole * s.e / (1 + s.e);
  const double cond_psi = (p.alpha * r + pole) / ((1 + r) * (1 - s.psi_a));
  return 1.0 + cond_e + (psi_exact ? p.alpha + p.eta : cond_psi) + p.n;
}

inline double relative_error(double value, ref_real reference) {
  return static_cast<double>((ref_real(value) - reference) / reference);
}
