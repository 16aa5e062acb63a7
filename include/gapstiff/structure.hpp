/// @file
/// The structure variable xi = G / G_m (Eq. 13) and its bounds (Eqs. 14-16).
///
/// Erratum adopted: the printed Eq. (16) reads xi = (phi_tilde / (phi_hat - phi_a))^eta and the
/// printed Eq. (17) ln(phi_tilde / (phi_a - phi_a)). Both denominators must be phi_tilde - phi_a:
/// it is the only reading that meets Eq. (15) (xi = 1 at phi_a = 0, xi -> inf at phi_tilde) and
/// Table 2, which lists phi_tilde alone. So
///     xi = (phi_tilde / (phi_tilde - phi_a))^eta,   ln xi = -eta log1p(-phi_a / phi_tilde).
///
/// `name(...)` checks and throws gapstiff::invalid_state; `name_unchecked(...)` is the kernel.
#pragma once

#include <cmath>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/phase.hpp"

namespace gapstiff {

/// Eq. (16), corrected: xi = (phi_tilde / (phi_tilde - phi_a))^eta. Unchecked; precondition:
/// 0 <= phi_a < phi_tilde. The difference phi_tilde - phi_a is exact for phi_a >= phi_tilde / 2
/// (Sterbenz), so xi stays accurate to a few ulps right up to the pole.
template <class T, class S>
T structure_variable_unchecked(const T& phi_a, const S& eta, const S& phi_tilde) {
  using std::pow;
  return T(pow(T(phi_tilde / (phi_tilde - phi_a)), eta));
}

/// ln xi = -eta log1p(-phi_a / phi_tilde): exact to an ulp for tiny phi_a (no 1 - x cancellation).
template <class T, class S>
T log_structure_variable_unchecked(const T& phi_a, const S& eta, const S& phi_tilde) {
  using std::log1p;
  return T(-eta * log1p(T(-phi_a / phi_tilde)));
}

/// Eq. (14a): phi_hat = 1 / (1 + e_max^a), the coarse volume fraction where the matrix-sustained
/// structure ends and aggregate contacts start to form a skeleton.
template <class T>
T matrix_sustained_limit_unchecked(const T& e_max_a) {
  return packing_fraction_unchecked(e_max_a);
}

/// Eq. (14b): phi_tilde = 1 / (1 + e_min^a), the densest packing of the aggregates (xi's pole).
template <class T>
T densest_packing_fraction_unchecked(const T& e_min_a) {
  return packing_fraction_unchecked(e_min_a);
}

/// Which structure a coarse volume fraction gives (paper §6.1).
enum class Regime {
  matrix_sustained,    ///< phi_a <= phi_hat (or phi_hat unknown): the model's domain
  transitional,        ///< phi_hat < phi_a < phi_tilde: aggregate skeleton forming; use with care
  aggregate_sustained  ///< phi_a >= phi_tilde: outside the model, refused
};

inline const char* to_string(Regime r) noexcept {
  switch (r) {
    case Regime::matrix_sustained:
      return "matrix-sustained";
    case Regime::transitional:
      return "transitional";
    case Regime::aggregate_sustained:
      return "aggregate-sustained";
  }
  return "unknown";
}

/// Classifies phi_a against phi_hat (pass a negative phi_hat when e_max^a is unknown) and
/// phi_tilde.
inline Regime classify_structure(double phi_a, double phi_hat, double phi_tilde) noexcept {
  if (!(phi_a < phi_tilde)) return Regime::aggregate_sustained;
  if (phi_hat >= 0.0 && phi_a > phi_hat) return Regime::transitional;
  return Regime::matrix_sustained;
}

// ---------------------------------------------------------------------------------------------
// Checked versions.

/// Checks that phi_a lies in the model's domain [0, phi_tilde) (Eq. 15).
template <class T, class S>
Diagnostic check_coarse_fraction(const T& phi_a, const S& phi_tilde) noexcept {
  const long double limit = detail::scalar_part(phi_tilde);
  return check_range("phi_a", phi_a, 0.0L, true, limit, false,
                     "[0, phi_tilde) (aggregate-sustained at and beyond phi_tilde)",
                     Status::aggregate_sustained, "phi_tilde", static_cast<double>(limit));
}

/// Checks phi_a in [0, phi_tilde), eta >= 0, phi_tilde in (0, 1).
template <class T, class S>
Diagnostic check_structure_inputs(const T& phi_a, const S& eta, const S& phi_tilde) noexcept {
  const Diagnostic d =
      first_failure(check_range("eta", eta, 0.0L, true, detail::inf, false, "finite and >= 0"),
                    check_range("phi_tilde", phi_tilde, 0.0L, false, 1.0L, false, "(0, 1)"));
  if (!d.ok()) return d;
  return check_coarse_fraction(phi_a, phi_tilde);
}

template <class T, class S>
T structure_variable(const T& phi_a, const S& eta, const S& phi_tilde) {
  throw_if_invalid(check_structure_inputs(phi_a, eta, phi_tilde));
  T xi = structure_variable_unchecked(phi_a, eta, phi_tilde);
  throw_if_invalid(detail::check_modulus("xi", xi));
  return xi;
}

template <class T, class S>
T log_structure_variable(const T& phi_a, const S& eta, const S& phi_tilde) {
  throw_if_invalid(check_structure_inputs(phi_a, eta, phi_tilde));
  return log_structure_variable_unchecked(phi_a, eta, phi_tilde);
}

template <class T, class S>
Outcome<T> try_structure_variable(const T& phi_a, const S& eta, const S& phi_tilde) noexcept {
  Diagnostic d = check_structure_inputs(phi_a, eta, phi_tilde);
  if (!d.ok()) return Outcome<T>{phi_a, d};
  T xi = structure_variable_unchecked(phi_a, eta, phi_tilde);
  d = detail::check_modulus("xi", xi);
  return Outcome<T>{std::move(xi), d};
}

template <class T>
T matrix_sustained_limit(const T& e_max_a) {
  throw_if_invalid(check_positive("e_max_a", e_max_a));
  return matrix_sustained_limit_unchecked(e_max_a);
}

template <class T>
T densest_packing_fraction(const T& e_min_a) {
  throw_if_invalid(check_positive("e_min_a", e_min_a));
  return densest_packing_fraction_unchecked(e_min_a);
}

}  // namespace gapstiff
