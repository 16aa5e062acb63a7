/// @file
/// Void-ratio functions F(e) for Hardin's matrix modulus, Eq. (10):
///     G_m = A sigma_r F(e_m) (sigma3_m / sigma_r)^n.
/// The paper uses the power law F = e^-alpha (Eq. 11, Hardin & Black 1966 in its general form);
/// the others are the classical alternatives a user coming from the lab literature picks instead.
/// Each is templated like the core; the checked evaluator enforces each function's valid range.
///
/// | function               | F(e)                   | valid        | source                        |
/// |------------------------|------------------------|--------------|-------------------------------|
/// | power_law              | e^-alpha               | e > 0        | the paper, Eq. (11) (hardin)  |
/// | hardin_richart_round   | (2.17 - e)^2 / (1 + e) | 0 < e < 2.17 | Hardin & Richart (1963) [1]   |
/// | hardin_richart_angular | (2.97 - e)^2 / (1 + e) | 0 < e < 2.97 | Hardin & Richart (1963) [2]   |
/// | hardin_1978            | 1 / (0.3 + 0.7 e^2)    | e > 0        | Hardin (1978) [3]             |
///
/// [1] round-grained Ottawa sand; [2] angular crushed quartz; [3] "The nature of stress-strain
/// behavior of soils". The power law is hardin.hpp's F (void_ratio_function_unchecked(e, alpha)),
/// called here, not written again.
///
/// A is not comparable across functions (F differs in size: F(0.6) = 2.73, 1.54, 3.49, 1.81).
#pragma once

#include <cmath>
#include <string_view>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/hardin.hpp"
#include "gapstiff/parameters.hpp"

namespace gapstiff {

enum class VoidRatioFunction {
  power_law,
  hardin_richart_round,
  hardin_richart_angular,
  hardin_1978
};

inline const char* to_string(VoidRatioFunction f) noexcept {
  switch (f) {
    case VoidRatioFunction::power_law:
      return "power-law";
    case VoidRatioFunction::hardin_richart_round:
      return "hardin-richart-round";
    case VoidRatioFunction::hardin_richart_angular:
      return "hardin-richart-angular";
    case VoidRatioFunction::hardin_1978:
      return "hardin-1978";
  }
  return "unknown";
}

/// Whether F has the exponent alpha as a parameter (only the power law does).
inline bool has_alpha(VoidRatioFunction f) noexcept { return f == VoidRatioFunction::power_law; }

/// The upper limit of e for F (where the Hardin-Richart forms vanish), infinity for the others.
inline double void_ratio_limit(VoidRatioFunction f) noexcept {
  switch (f) {
    case VoidRatioFunction::hardin_richart_round:
      return 2.17;
    case VoidRatioFunction::hardin_richart_angular:
      return 2.97;
    default:
      return HUGE_VAL;
  }
}

/// F(e), unchecked (alpha is used by the power law only).
template <class T, class S>
T void_ratio_function_unchecked(VoidRatioFunction f, const T& e, const S& alpha) {
  using E = detail::element_t<T>;
  switch (f) {
    case VoidRatioFunction::hardin_richart_round: {
      const T d = T(E(2.17) - e);
      return T(d * d / (E(1) + e));
    }
    case VoidRatioFunction::hardin_richart_angular: {
      const T d = T(E(2.97) - e);
      return T(d * d / (E(1) + e));
    }
    case VoidRatioFunction::hardin_1978:
      return T(E(1) / (E(0.3) + E(0.7) * e * e));
    case VoidRatioFunction::power_law:
    default:
      return void_ratio_function_unchecked(e, alpha);  // Eq. (11), hardin.hpp
  }
}

/// Checks 0 < e < limit(F) (and alpha >= 0 for the power law).
template <class T, class S>
Diagnostic check_void_ratio_function(VoidRatioFunction f, const T& e, const S& alpha) noexcept {
  const Diagnostic d = has_alpha(f) ? detail::check_alpha(alpha) : Diagnostic{};
  if (!d.ok()) return d;
  switch (f) {
    case VoidRatioFunction::hardin_richart_round:
      return check_range("e", e, 0.0L, false, 2.17L, false,
                         "(0, 2.17) for Hardin & Richart's round-grained F(e)");
    case VoidRatioFunction::hardin_richart_angular:
      return check_range("e", e, 0.0L, false, 2.97L, false,
                         "(0, 2.97) for Hardin & Richart's angular-grained F(e)");
    default:
      return check_positive("e", e);
  }
}

/// F(e), checked: throws gapstiff::invalid_state outside the function's range.
template <class T, class S>
T void_ratio_function(VoidRatioFunction f, const T& e, const S& alpha) {
  throw_if_invalid(check_void_ratio_function(f, e, alpha));
  T value = void_ratio_function_unchecked(f, e, alpha);
  throw_if_invalid(detail::check_modulus("F(e)", value));
  return value;
}

/// Eq. (10) with the void-ratio function f: G_m = A sigma_r F(e_m) (mu_sigma sigma3 / sigma_r)^n
/// (p.alpha is used by the power law only). Unchecked.
template <class T, class S>
T matrix_shear_modulus_unchecked(VoidRatioFunction f, const Parameters<S>& p, const T& e_m,
                                 const T& sigma3, const T& mu_sigma) {
  return matrix_shear_modulus_of_f_unchecked(p, void_ratio_function_unchecked(f, e_m, p.alpha),
                                             sigma3, mu_sigma);
}

/// Eq. (10) with the void-ratio function f, checked.
template <class T, class S>
T matrix_shear_modulus(VoidRatioFunction f, const Parameters<S>& p, const T& e_m, const T& sigma3,
                       const T& mu_sigma) {
  throw_if_invalid(first_failure(check_matrix_inputs(p, e_m, sigma3, mu_sigma),
                                 check_void_ratio_function(f, e_m, p.alpha)));
  T g = matrix_shear_modulus_unchecked(f, p, e_m, sigma3, mu_sigma);
  throw_if_invalid(detail::check_modulus("G_m", g));
  return g;
}

/// Thevanayagam's equivalent (inter-fine) void ratio for a fines-dominated mixture with coarse
/// mass fraction psi_a and coarse participation factor b in [0, 1]:
///     e* = e / (1 - (1 - b) psi_a).
/// Thevanayagam (2007) writes e*_f = e / (f_c + (1 - f_c) / R_d^m); with f_c = 1 - psi_a and
/// b = 1 / R_d^m this is the form above. b = 0 (floating aggregates) gives e / (1 - psi_a), the
/// matrix void ratio of Eq. (3) for equal densities; b = 1 gives e (aggregates act as fines).
template <class T, class S>
T equivalent_void_ratio_unchecked(const T& e, const S& psi_a, const S& b) {
  using E = detail::element_t<T>;
  return T(e / (E(1) - (E(1) - b) * psi_a));
}

template <class T, class S>
T equivalent_void_ratio(const T& e, const S& psi_a, const S& b) {
  throw_if_invalid(first_failure(check_positive("e", e),
                                 check_range("psi_a", psi_a, 0.0L, true, 1.0L, false, "[0, 1)"),
                                 check_range("b", b, 0.0L, true, 1.0L, true, "[0, 1]")));
  return equivalent_void_ratio_unchecked(e, psi_a, b);
}

}  // namespace gapstiff
