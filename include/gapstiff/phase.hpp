/// @file
/// Phase relations of a gap-graded soil (Shi et al., the paper's Eqs. 1-4 and 14) and their
/// inverses. Notation: e overall void ratio, e_m void ratio of the fine matrix, psi_a mass fraction
/// and phi_a volume fraction of the coarse aggregates, rho_f and rho_a particle densities of fines
/// and aggregates (any consistent unit; only their ratio enters).
///
/// Every function is a template on the scalar: float, double, long double, ceres::Jet, or an Eigen
/// array (element-wise). Each comes twice: `name(...)` checks its preconditions and throws
/// gapstiff::invalid_state naming the quantity, its value and the allowed range;
/// `name_unchecked(...)` is the branch-free kernel for hot paths whose inputs are known valid.
/// The forms are chosen to avoid cancellation (see each comment).
#pragma once

#include <cmath>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"

namespace gapstiff {

/// Eq. (1): phi_a = V_a / (V_v + V_f + V_a) from the three partial volumes.
template <class T>
T coarse_volume_fraction_from_volumes_unchecked(const T& V_a, const T& V_f, const T& V_v) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass floating-point volumes");
  return T(V_a / (V_v + V_f + V_a));
}

/// The aggregates' share of the solid volume, s = V_a / (V_a + V_f)
///   = psi_a rho_f / (psi_a rho_f + (1 - psi_a) rho_a).
/// Written without the ratio r = V_a/V_f of Eq. (3) so that it stays finite as psi_a -> 1 and
/// exact as psi_a -> 0. Precondition: 0 <= psi_a < 1, rho_f, rho_a > 0.
template <class T, class S>
T aggregate_solid_share_unchecked(const T& psi_a, const S& rho_f, const S& rho_a) {
  static_assert(detail::no_integers_v<T, S>, "gapstiff: pass floating-point arguments");
  const T mass_f = (S(1) - psi_a) * rho_a;  // fines' mass share, scaled by rho_f rho_a
  const T mass_a = psi_a * rho_f;
  return T(mass_a / (mass_a + mass_f));
}

/// The solid-volume ratio r = V_a / V_f = psi_a rho_f / ((1 - psi_a) rho_a), the term of Eq. (3).
/// Precondition: 0 <= psi_a < 1.
template <class T, class S>
T solid_volume_ratio_unchecked(const T& psi_a, const S& rho_f, const S& rho_a) {
  static_assert(detail::no_integers_v<T, S>, "gapstiff: pass floating-point arguments");
  return T(psi_a * rho_f / ((S(1) - psi_a) * rho_a));
}

/// Eq. (3): e_m = (1 + psi_a rho_f / ((1 - psi_a) rho_a)) e, the void ratio of the fine matrix.
/// Computed as e (m_a + m_f) / m_f with m_a = psi_a rho_f, m_f = (1 - psi_a) rho_a: 1 - psi_a is
/// exact for psi_a >= 1/2, so there is no cancellation as psi_a -> 1 (1 - s would have one).
template <class T, class P, class S>
T matrix_void_ratio_unchecked(const T& e, const P& psi_a, const S& rho_f, const S& rho_a) {
  static_assert(detail::no_integers_v<T, P, S>, "gapstiff: pass floating-point arguments");
  const P mass_f = (S(1) - psi_a) * rho_a;
  const P mass_a = psi_a * rho_f;
  return T(e * ((mass_a + mass_f) / mass_f));
}

/// Eqs. (2)+(3): phi_a from e and the mixture, as phi_a = s / (1 + e) with s the aggregates' share
/// of the solid volume. Identical to Eq. (2) but with no cancellation of e_m - e at small psi_a.
template <class T, class P, class S>
T coarse_volume_fraction_unchecked(const T& e, const P& psi_a, const S& rho_f, const S& rho_a) {
  const P s = aggregate_solid_share_unchecked(psi_a, rho_f, rho_a);
  return T(s / (S(1) + e));
}

/// Eq. (2) as printed: phi_a = (e_m - e) / (e_m (1 + e)), from the two void ratios.
/// The difference e_m - e is exact in floating point whenever e <= e_m <= 2e (Sterbenz), so the
/// only error is that of the inputs. Precondition: 0 < e <= e_m.
template <class T>
T coarse_volume_fraction_from_void_ratios_unchecked(const T& e, const T& e_m) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass floating-point void ratios");
  using S = detail::element_t<T>;
  return T((e_m - e) / (e_m * (S(1) + e)));
}

/// Inverse of Eq. (2) for e_m ("ideal mixing": the matrix keeps its void ratio):
/// e = e_m (1 - phi_a) / (1 + e_m phi_a). Precondition: e_m > 0, 0 <= phi_a < 1.
template <class T>
T void_ratio_from_matrix_unchecked(const T& e_m, const T& phi_a) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass floating-point arguments");
  using S = detail::element_t<T>;
  return T(e_m * (S(1) - phi_a) / (S(1) + e_m * phi_a));
}

/// Inverse of Eq. (2) for e_m: e_m = e / (1 - phi_a (1 + e)). Precondition: phi_a (1 + e) < 1.
template <class T>
T matrix_void_ratio_from_fraction_unchecked(const T& e, const T& phi_a) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass floating-point arguments");
  using S = detail::element_t<T>;
  return T(e / (S(1) - phi_a * (S(1) + e)));
}

/// Inverse of Eqs. (2)+(3) for psi_a: with s = phi_a (1 + e) the aggregates' share of the solid
/// volume, psi_a = s rho_a / (s rho_a + (1 - s) rho_f). Precondition: 0 <= phi_a (1 + e) < 1.
template <class T, class S>
T coarse_mass_fraction_unchecked(const T& phi_a, const T& e, const S& rho_f, const S& rho_a) {
  static_assert(detail::no_integers_v<T, S>, "gapstiff: pass floating-point arguments");
  const T s = phi_a * (S(1) + e);
  const T mass_a = s * rho_a;
  return T(mass_a / (mass_a + (S(1) - s) * rho_f));
}

/// Eq. (4): e = (1 + e0) exp(-eps_v) - 1, the void ratio after a volumetric strain eps_v
/// (logarithmic, compression positive). Computed as e0 + (1 + e0) expm1(-eps_v): exact for
/// small strains where the printed form loses the digits of e0.
template <class T>
T void_ratio_after_volumetric_strain_unchecked(const T& e0, const T& eps_v) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass floating-point arguments");
  using std::expm1;
  using S = detail::element_t<T>;
  return T(e0 + (S(1) + e0) * expm1(-eps_v));
}

/// Eq. (14): the volume fraction of a packing of aggregates at void ratio e_a, 1 / (1 + e_a).
/// With e_a = e_max^a it is phi_hat (end of the matrix-sustained structure, Eq. 14a); with
/// e_a = e_min^a it is phi_tilde (densest packing, Eq. 14b).
template <class T>
T packing_fraction_unchecked(const T& e_a) {
  static_assert(detail::no_integers_v<T>, "gapstiff: pass a floating-point void ratio");
  using S = detail::element_t<T>;
  return T(S(1) / (S(1) + e_a));
}

// ---------------------------------------------------------------------------------------------
// Checked versions: validate, evaluate, and refuse a non-finite result.

namespace detail {
template <class T>
T checked_result(const char* quantity, T value) {
  throw_if_invalid(check_result(quantity, value));
  return value;
}
template <class T>
Diagnostic check_mass_fraction(const T& psi_a) noexcept {
  return check_range("psi_a", psi_a, 0.0L, true, 1.0L, false, "[0, 1)");
}
template <class T>
Diagnostic check_volume_fraction(const T& phi_a) noexcept {
  return check_range("phi_a", phi_a, 0.0L, true, 1.0L, false, "[0, 1)");
}
}  // namespace detail

template <class T>
T coarse_volume_fraction_from_volumes(const T& V_a, const T& V_f, const T& V_v) {
  throw_if_invalid(first_failure(check_non_negative("V_a", V_a), check_positive("V_f", V_f),
                                 check_non_negative("V_v", V_v)));
  return detail::checked_result("phi_a",
                                coarse_volume_fraction_from_volumes_unchecked(V_a, V_f, V_v));
}

template <class T, class S>
T aggregate_solid_share(const T& psi_a, const S& rho_f, const S& rho_a) {
  throw_if_invalid(first_failure(detail::check_mass_fraction(psi_a), check_positive("rho_f", rho_f),
                                 check_positive("rho_a", rho_a)));
  return aggregate_solid_share_unchecked(psi_a, rho_f, rho_a);
}

template <class T, class S>
T solid_volume_ratio(const T& psi_a, const S& rho_f, const S& rho_a) {
  throw_if_invalid(first_failure(detail::check_mass_fraction(psi_a), check_positive("rho_f", rho_f),
                                 check_positive("rho_a", rho_a)));
  return detail::checked_result("r", solid_volume_ratio_unchecked(psi_a, rho_f, rho_a));
}

template <class T, class P, class S>
T matrix_void_ratio(const T& e, const P& psi_a, const S& rho_f, const S& rho_a) {
  throw_if_invalid(first_failure(check_positive("e", e), detail::check_mass_fraction(psi_a),
                                 check_positive("rho_f", rho_f), check_positive("rho_a", rho_a)));
  return detail::checked_result("e_m", matrix_void_ratio_unchecked(e, psi_a, rho_f, rho_a));
}

template <class T, class P, class S>
T coarse_volume_fraction(const T& e, const P& psi_a, const S& rho_f, const S& rho_a) {
  throw_if_invalid(first_failure(check_positive("e", e), detail::check_mass_fraction(psi_a),
                                 check_positive("rho_f", rho_f), check_positive("rho_a", rho_a)));
  return coarse_volume_fraction_unchecked(e, psi_a, rho_f, rho_a);
}

template <class T>
T coarse_volume_fraction_from_void_ratios(const T& e, const T& e_m) {
  throw_if_invalid(first_failure(check_positive("e", e), check_positive("e_m", e_m)));
  bool ordered = true;
  Diagnostic d;
  const T diff = T(e_m - e);
  detail::all_elements(diff, [&](long i, auto v) {
    if (v >= 0) return true;
    ordered = false;
    d = Diagnostic{Status::out_of_range,
                   "e_m - e",
                   static_cast<double>(v),
                   ">= 0 (the matrix void ratio is never below the overall one)",
                   nullptr,
                   0.0,
                   i};
    return false;
  });
  if (!ordered) throw invalid_state(d);
  return coarse_volume_fraction_from_void_ratios_unchecked(e, e_m);
}

template <class T>
T void_ratio_from_matrix(const T& e_m, const T& phi_a) {
  throw_if_invalid(first_failure(check_positive("e_m", e_m), detail::check_volume_fraction(phi_a)));
  return detail::checked_result("e", void_ratio_from_matrix_unchecked(e_m, phi_a));
}

template <class T>
T matrix_void_ratio_from_fraction(const T& e, const T& phi_a) {
  throw_if_invalid(first_failure(check_positive("e", e), detail::check_volume_fraction(phi_a)));
  using S = detail::element_t<T>;
  const T solids_share = T(phi_a * (S(1) + e));
  throw_if_invalid(check_range("phi_a (1 + e)", solids_share, 0.0L, true, 1.0L, false,
                               "[0, 1) (the aggregates' share of the solid volume)"));
  return detail::checked_result("e_m", matrix_void_ratio_from_fraction_unchecked(e, phi_a));
}

template <class T, class S>
T coarse_mass_fraction(const T& phi_a, const T& e, const S& rho_f, const S& rho_a) {
  throw_if_invalid(first_failure(detail::check_volume_fraction(phi_a), check_positive("e", e),
                                 check_positive("rho_f", rho_f), check_positive("rho_a", rho_a)));
  const T solids_share = T(phi_a * (S(1) + e));
  throw_if_invalid(check_range("phi_a (1 + e)", solids_share, 0.0L, true, 1.0L, false,
                               "[0, 1) (the aggregates' share of the solid volume)"));
  return coarse_mass_fraction_unchecked(phi_a, e, rho_f, rho_a);
}

template <class T>
T void_ratio_after_volumetric_strain(const T& e0, const T& eps_v) {
  throw_if_invalid(first_failure(check_positive("e0", e0), check_finite("eps_v", eps_v)));
  T e = void_ratio_after_volumetric_strain_unchecked(e0, eps_v);
  throw_if_invalid(
      check_range("e", e, 0.0L, false, detail::inf, false,
                  "> 0 (the volumetric strain would close every void: eps_v < ln(1 + e0))"));
  return e;
}

template <class T>
T packing_fraction(const T& e_a) {
  throw_if_invalid(check_positive("e_a", e_a));
  return packing_fraction_unchecked(e_a);
}

}  // namespace gapstiff
