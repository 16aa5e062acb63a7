/// @file
/// Mixture laws for the overall shear modulus of a matrix (shear modulus G_m, Poisson's ratio
/// nu_m) holding stiff inclusions at volume fraction phi_a: alternatives to the paper's structure
/// variable xi (Eq. 16), all returning the ratio G / G_m. The paper's §6.1 names the series and
/// parallel bounds and the Eshelby / self-consistent / Mori-Tanaka family.
///
/// With K_m = G_m 2(1 + nu)/(3(1 - 2 nu)) and the Eshelby shear factor of a sphere
///     beta = 2 (4 - 5 nu) / (15 (1 - nu)),
/// and c = G_a / G_m the stiffness contrast (rigid aggregates: c -> infinity):
///
/// - matrix only:                        G/G_m = 1 (the aggregates float and add nothing).
/// - Voigt (parallel, uniform strain):   G/G_m = 1 - phi + phi c.            Rigid: infinite.
/// - Reuss (series, uniform stress):      G/G_m = 1 / (1 - phi + phi / c).    Rigid: 1 / (1 - phi).
/// - Hashin-Shtrikman lower bound (Hashin & Shtrikman 1963; the matrix is the softer phase):
///       G = G_m + phi / (1/(G_a - G_m) + 6 (1 - phi)(K_m + 2 G_m) / (5 G_m (3 K_m + 4 G_m))).
///   Rigid: the first term of the denominator vanishes and (3K+4G)/(K+2G) = 9(1-nu)/(4-5nu), so
///       G/G_m = 1 + phi / ((1 - phi) beta).
/// - Mori-Tanaka (1973), spherical inclusions, the standard Benveniste (1987) form:
///       G/G_m = 1 + phi (c - 1) / (1 + (1 - phi) beta (c - 1)).
///   Rigid: 1 + phi / ((1 - phi) beta): equal to the Hashin-Shtrikman lower bound, as known for
///   spherical inclusions in a softer matrix (the tests check both identities).
/// - Self-consistent (Hill 1965, Budiansky 1965) for rigid spheres: G* and K* solve
///       (1 - phi) / (K_m + 4/3 G*) = 1 / (K* + 4/3 G*),
///       (1 - phi) / (G_m + z*)    = 1 / (G* + z*),   z* = G* (9 K* + 8 G*) / (6 (K* + 2 G*)).
///   As G*, K* -> infinity the moduli of the matrix drop out: the first equation gives
///   K*/G* = 4 phi / (3 (1 - phi)), the second z*/G* = (1 - phi)/phi, and together they hold at
///   phi = 1/2 exactly (K*/G* = 4/3, z*/G* = 1). So the self-consistent estimate for rigid spheres
///   diverges at phi_a = 0.5 for every compressible matrix (nu_m < 1/2): its domain is [0, 0.5).
///   An incompressible matrix (K_m infinite) is the exception: then K* is infinite too,
///   z* = 3/2 G*, and the shear equation gives G*/G_m = 1 / (1 - 5 phi / 2), divergent at 0.4; for
///   nu_m near 1/2 the estimate follows that curve and climbs steeply past phi ~ 0.4 (the tests
///   check both limits).
///
/// All have G/G_m = 1 at phi = 0 and the dilute slope dG/dphi = G_m / beta (rigid, MT/HS/SC).
#pragma once

#include <cmath>
#include <limits>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"

namespace gapstiff {

enum class MixtureLaw {
  structure_variable,  ///< the paper's xi, Eq. (16)
  voigt,               ///< parallel bound (needs a finite contrast c)
  reuss,               ///< series bound
  hashin_shtrikman_lower,
  mori_tanaka,
  self_consistent,  ///< rigid spheres only; diverges at phi_a = 0.5
  matrix_only  ///< G = G_m: the inclusions add nothing (xi = 1, the structure variable at eta = 0)
};

inline const char* to_string(MixtureLaw m) noexcept {
  switch (m) {
    case MixtureLaw::structure_variable:
      return "structure-variable";
    case MixtureLaw::voigt:
      return "voigt";
    case MixtureLaw::reuss:
      return "reuss";
    case MixtureLaw::hashin_shtrikman_lower:
      return "hashin-shtrikman-lower";
    case MixtureLaw::mori_tanaka:
      return "mori-tanaka";
    case MixtureLaw::self_consistent:
      return "self-consistent";
    case MixtureLaw::matrix_only:
      return "matrix-only";
  }
  return "unknown";
}

/// The Eshelby shear factor of a spherical inclusion, beta = 2 (4 - 5 nu) / (15 (1 - nu)).
template <class S>
S eshelby_shear_factor(const S& nu) {
  return S(S(2) * (S(4) - S(5) * nu) / (S(15) * (S(1) - nu)));
}

/// Bulk-to-shear ratio K/G of an isotropic solid, 2 (1 + nu) / (3 (1 - 2 nu)).
template <class S>
S bulk_to_shear_ratio(const S& nu) {
  return S(S(2) * (S(1) + nu) / (S(3) * (S(1) - S(2) * nu)));
}

/// Voigt (parallel) estimate G/G_m = 1 - phi + phi c for a finite contrast c = G_a/G_m.
template <class T, class S>
T voigt_ratio_unchecked(const T& phi, const S& contrast) {
  using E = detail::element_t<T>;
  return T(E(1) - phi + phi * contrast);
}

/// Reuss (series) estimate G/G_m = 1 / (1 - phi + phi / c); pass c = infinity for rigid inclusions.
template <class T, class S>
T reuss_ratio_unchecked(const T& phi, const S& contrast) {
  using E = detail::element_t<T>;
  return T(E(1) / (E(1) - phi + phi / contrast));
}

/// Hashin-Shtrikman lower bound G/G_m for inclusions of contrast c (infinity: rigid).
template <class T, class S>
T hashin_shtrikman_lower_ratio_unchecked(const T& phi, const S& nu, const S& contrast) {
  using E = detail::element_t<T>;
  const S k = bulk_to_shear_ratio(nu);  // K_m / G_m
  const S matrix_term = S(6) * (k + S(2)) / (S(5) * (S(3) * k + S(4)));
  const S inclusion_term = S(1) / (contrast - S(1));  // 0 for rigid inclusions
  return T(E(1) + phi / (inclusion_term + (E(1) - phi) * matrix_term));
}

/// Mori-Tanaka estimate G/G_m for spherical inclusions of contrast c (infinity: rigid).
template <class T, class S>
T mori_tanaka_ratio_unchecked(const T& phi, const S& nu, const S& contrast) {
  using E = detail::element_t<T>;
  const S beta = eshelby_shear_factor(nu);
  const S inv = S(1) / (contrast - S(1));  // 1 / (c - 1), 0 for rigid inclusions
  // phi (c - 1) / (1 + (1 - phi) beta (c - 1)) = phi / (1/(c-1) + (1 - phi) beta)
  return T(E(1) + phi / (inv + (E(1) - phi) * beta));
}

/// Self-consistent estimate G*/G_m for rigid spheres (double only: an iterative solve).
/// Precondition: 0 <= phi < 0.5, 0 <= nu < 0.5.
inline double self_consistent_rigid_ratio_unchecked(double phi, double nu) {
  if (phi == 0.0) return 1.0;
  const double k_m = bulk_to_shear_ratio(nu);
  // Residual of the shear equation in g = G*/G_m, with K*/G_m from the bulk equation.
  auto residual = [&](double g) {
    const double k = (k_m + 4.0 / 3.0 * g) / (1.0 - phi) - 4.0 / 3.0 * g;
    const double z = g * (9.0 * k + 8.0 * g) / (6.0 * (k + 2.0 * g));
    return (1.0 - phi) * (g + z) - (1.0 + z);
  };
  // residual(1) < 0 for phi > 0 (z > 0), and residual grows without bound for phi < 1/2:
  // bracket, then bisect to the last bit (robust near the divergence at 1/2).
  double lo = 1.0, hi = 2.0;
  while (residual(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
    if (!(hi < 1e300)) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (residual(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// The phi_a at which the self-consistent estimate for rigid spheres diverges (see above).
inline constexpr double self_consistent_rigid_limit = 0.5;

/// Checks the inputs of a mixture law: 0 <= phi < 1 (< 0.5 for self-consistent), 0 <= nu < 0.5,
/// contrast > 1 (Voigt: finite).
inline Diagnostic check_mixture_law(MixtureLaw law, double phi, double nu,
                                    double contrast) noexcept {
  const double phi_max = law == MixtureLaw::self_consistent ? self_consistent_rigid_limit : 1.0;
  const char* phi_range = law == MixtureLaw::self_consistent
                              ? "[0, 0.5) (the self-consistent estimate for rigid spheres diverges "
                                "at 0.5)"
                              : "[0, 1)";
  return first_failure(
      check_range("phi_a", phi, 0.0L, true, phi_max, false, phi_range),
      check_range("nu_m", nu, 0.0L, true, 0.5L, false, "[0, 0.5)"),
      law == MixtureLaw::voigt
          ? check_range("contrast G_a/G_m", contrast, 1.0L, false, detail::inf, false,
                        "finite and > 1 (the Voigt bound is infinite for rigid inclusions)")
          : (contrast > 1.0
                 ? Diagnostic{}
                 : Diagnostic{std::isnan(contrast) ? Status::not_finite : Status::out_of_range,
                              "contrast G_a/G_m", contrast, "> 1 (inf for rigid inclusions)"}));
}

/// G / G_m under one of the classical laws (not structure_variable, which needs eta and
/// phi_tilde: see structure.hpp). Checked; throws gapstiff::invalid_state.
inline double mixture_law_ratio(MixtureLaw law, double phi, double nu,
                                double contrast = std::numeric_limits<double>::infinity()) {
  if (law == MixtureLaw::structure_variable) {
    throw invalid_state(Diagnostic{Status::out_of_range, "mixture law", 0.0,
                                   "a classical law (the structure variable takes eta and "
                                   "phi_tilde: use structure_variable)"});
  }
  throw_if_invalid(check_mixture_law(law, phi, nu, contrast));
  double r = 1.0;
  switch (law) {
    case MixtureLaw::voigt:
      r = voigt_ratio_unchecked(phi, contrast);
      break;
    case MixtureLaw::reuss:
      r = reuss_ratio_unchecked(phi, contrast);
      break;
    case MixtureLaw::hashin_shtrikman_lower:
      r = hashin_shtrikman_lower_ratio_unchecked(phi, nu, contrast);
      break;
    case MixtureLaw::mori_tanaka:
      r = mori_tanaka_ratio_unchecked(phi, nu, contrast);
      break;
    case MixtureLaw::self_consistent:
      r = self_consistent_rigid_ratio_unchecked(phi, nu);
      break;
    case MixtureLaw::matrix_only:
    case MixtureLaw::structure_variable:
      break;
  }
  throw_if_invalid(detail::check_modulus("G/G_m", r));
  return r;
}

}  // namespace gapstiff
