/// @file
/// Isotropic elasticity with the paper's shear modulus, for FE and constitutive-model codes:
/// the elastic tangent as an Eigen 6x6, its derivative with respect to the state, and a
/// small-strain hypoelastic update of one Gauss point over one strain increment.
///
/// Conventions (Abaqus/Standard, and the UMAT in examples/adapters/abaqus):
/// - Voigt order 11, 22, 33, 12, 13, 23. Strains carry **engineering** shear (gamma = 2 eps), so
///   the isotropic tangent has D(3,3) = D(4,4) = D(5,5) = G. OpenSees orders 11,22,33,12,23,31:
///   swap 0-based entries 4 and 5. MFront/Mandel: multiply the shear strains by 1/sqrt(2).
/// - Stress and strain are **tension-positive** (continuum mechanics, Abaqus). The soil's mean
///   effective stress is p' = -(s11 + s22 + s33) / 3 (> 0 in compression) and the volumetric
///   strain of Eq. (4) is eps_v = -(eps11 + eps22 + eps33) (> 0 in compression).
/// - The confining stress of the model, sigma3 in Eqs. (10)-(12), is taken as **p'**. Reasons:
///   (1) the paper's DEM moduli are measured by small probes from isotropic states, where
///   sigma3 = p', and its lab data carry one confining stress per test, so the paper does not
///   distinguish the two; (2) a modulus
///   that depends on the stress only through an invariant keeps the elastic law isotropic and
///   objective (a rotated strain increment gives the rotated stress increment, tested); (3) p' is
///   a smooth function of the stress, so the consistent tangent exists everywhere, whereas the
///   minor principal stress has a kink wherever two principal stresses cross (every isotropic
///   state, i.e. where FE analyses of soils start). The price: along a drained triaxial probe at
///   constant cell pressure sigma3 stays constant while p' rises by q/3, so this G rises by
///   about n q / (3 p') relative to one that used the cell pressure. For Table 2's DEM
///   parameters, a probe to 1e-4 axial strain at 50 kPa ends with a tangent G 4.8 % and a
///   secant q / (3 eps_s) 2.4 % above the closed form at the cell pressure (1.6 % at 100 kPa,
///   1.0 % at 200 kPa; gapstiff-umat-driver prints these). A caller who wants the minor
///   principal stress instead can evaluate shear_modulus with it; the update does not offer it.
/// - mu_sigma = 1 (the lab convention of the paper's §7.2: matrix stress effects are in eta).
///
/// Bulk modulus: K = k_over_g G with a constant ratio, given either by a constant Poisson's
/// ratio nu (K/G = 2(1 + nu) / (3(1 - 2 nu))) or by G/K directly. Then the whole tangent scales
/// with G: D = G * D_hat, D_hat = (k - 2/3) m m^T + diag(2, 2, 2, 1, 1, 1), m = (1,1,1,0,0,0).
///
/// The hypoelastic update integrates  d sigma = D(e, p') d eps  over one increment with a
/// generalised midpoint rule: G is evaluated at the theta-point
///     p_theta = (1 - theta) p'_0 + theta p'_1,   e_theta = Eq.(4)(e_0, eps_v0 + theta d eps_v),
/// sigma_1 = sigma_0 + G(e_theta, p_theta) D_hat d eps, and p'_1 = -tr(sigma_1)/3 is found by a
/// scalar Newton iteration (tr(D_hat d eps) = 3 k tr(d eps), so only p' couples back; 3
/// iterations to 4 ulp at |d eps| = 1e-5, 4 at 1e-4; at most 50; an iterate that would be
/// negative is halved instead).
/// - theta = 0, forward Euler: explicit, local error O(d eps^2), global error O(d eps). The
///   relative error of one stress increment is about (1/2) |d ln G / d eps| |d eps|
///   ~ (1/2) n k G |tr d eps| / p' (e.g. 0.3 % for |tr d eps| = 1e-5 at 100 kPa).
/// - theta = 1/2, implicit midpoint (the default): local error O(d eps^3), global O(d eps^2).
/// - theta = 1, backward Euler: first order, like forward Euler, but it never fails in
///   extension (a root of its equation always exists in (0, p'_0), and is found), where forward
///   Euler and the midpoint rule refuse increments that would take p' through zero.
/// tests/core/test_elasticity.cpp measures the orders against the closed-form solution p'(eps_v)
/// of a model with alpha = eta = 0.
/// The tangent returned is the **consistent** one, d sigma_1 / d(d eps), including the
/// dependence of G on the stress it produces and on e (Eq. 4):
///     DDSDDE = G_theta D_hat + (D_hat d eps) (c m)^T,
///     c = theta (dG/de (1 + e_theta) - k G_theta dG/dp) / (1 + theta k tr(d eps) dG/dp).
/// It is symmetric for theta = 0 and for a zero increment; for theta > 0 and a finite
/// increment it is not (use Abaqus' UNSYMM, or accept the symmetric part: the stress is still
/// exact, only Newton's convergence rate suffers, by O(n k G |tr d eps| / p')).
///
/// Known limit of hypoelasticity: the law d sigma = D(sigma) d eps is not the derivative of a
/// strain energy. A closed stress cycle generally leaves a strain residue, and the work over it,
/// integral sigma : d eps, is not zero (energy is created or dissipated by the elastic law
/// itself, even with exact integration). tests/core/test_elasticity.cpp measures it over a cycle;
/// the figure is small for strain amplitudes in the small-strain range but it accumulates over
/// many cycles, so do not use this law alone for cyclic ratcheting studies.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"

namespace gapstiff {

/// A stress or strain in Voigt form (11, 22, 33, 12, 13, 23; engineering shear for strains).
template <class T>
using Voigt6 = Eigen::Matrix<T, 6, 1>;
/// A 6x6 tangent in the same order, DDSDDE(i, j) = d sigma_i / d eps_j. It is the library's one
/// name for a 6x6 matrix: where another order is used, the header using it says so and names the
/// conversion to this one.
template <class T>
using Tangent6 = Eigen::Matrix<T, 6, 6>;

/// The ratio K/G of an isotropic material with a constant Poisson's ratio or a constant G/K.
struct BulkShearRatio {
  double k_over_g = 4.0 / 3.0;  ///< K / G (nu = 0.2)

  /// K/G = 2 (1 + nu) / (3 (1 - 2 nu)). Precondition: -1 < nu < 1/2 (checked by check_bulk).
  static BulkShearRatio from_poisson(double nu) noexcept {
    return BulkShearRatio{2.0 * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu))};
  }
  /// K/G from a given G/K. Precondition: 0 < G/K < 3/2 (i.e. -1 < nu < 1/2).
  static BulkShearRatio from_g_over_k(double g_over_k) noexcept {
    return BulkShearRatio{1.0 / g_over_k};
  }
  /// The Poisson's ratio nu = (3K - 2G) / (2 (3K + G)).
  [[nodiscard]] double poisson() const noexcept {
    return (3.0 * k_over_g - 2.0) / (2.0 * (3.0 * k_over_g + 1.0));
  }
};

/// Checks K/G: finite and > 0 (equivalently -1 < nu < 1/2).
inline Diagnostic check_bulk(const BulkShearRatio& r) noexcept {
  return check_positive("K/G", r.k_over_g);
}

/// The soil's mean effective stress p' = -(s11 + s22 + s33) / 3 of a tension-positive stress.
template <class T>
T mean_effective_stress(const Voigt6<T>& s) {
  return T(-(s(0) + s(1) + s(2)) / T(3));
}

/// The compression-positive volumetric strain -(e11 + e22 + e33) of a tension-positive strain.
template <class T>
T compressive_volumetric_strain(const Voigt6<T>& eps) {
  return T(-(eps(0) + eps(1) + eps(2)));
}

/// The isotropic tangent from G and K (Pa): lambda m m^T + G diag(2,2,2,1,1,1),
/// lambda = K - 2G/3, in Abaqus order with engineering shear strain.
template <class T>
Tangent6<T> isotropic_tangent(const T& G, const T& K) {
  const T lambda = T(K - T(2) * G / T(3));
  Tangent6<T> D = Tangent6<T>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) D(i, j) = lambda;
    D(i, i) = T(lambda + T(2) * G);
    D(i + 3, i + 3) = G;
  }
  return D;
}

/// The tangent per unit G, D_hat = D / G, for a constant K/G.
inline Tangent6<double> unit_isotropic_tangent(const BulkShearRatio& r) {
  return isotropic_tangent(1.0, r.k_over_g);
}

/// The isotropic tangent for a shear modulus G and a constant K/G.
template <class T>
Tangent6<T> isotropic_tangent(const T& G, const BulkShearRatio& r) {
  return isotropic_tangent(G, T(G * T(r.k_over_g)));
}

/// The elastic tangent at a state and its derivatives with respect to the state (for consistent
/// tangents of models built on it). The stress enters only through p', so
/// d D / d sigma_k = dD_dp * (-1/3) for k = 11, 22, 33 and 0 for the shear components.
template <class T>
struct TangentWithDerivative {
  Tangent6<T> D;      ///< G(e, p') D_hat, Pa
  Tangent6<T> dD_de;  ///< dG/de D_hat, Pa
  Tangent6<T> dD_dp;  ///< dG/dp' D_hat, dimensionless
  T G;                ///< Pa
  T dG_de;            ///< Pa
  T dG_dp;            ///< dimensionless
};

/// The tangent of Eq. (17) with sigma3 = p', and its state derivatives (unchecked: validate with
/// check_inputs(p, m, State<T>{e, p_mean}) first).
template <class T, class S>
TangentWithDerivative<T> elastic_tangent_with_derivative(const Parameters<S>& p, const Mixture& m,
                                                         const BulkShearRatio& r, const T& e,
                                                         const T& p_mean) {
  const auto g = shear_modulus_gradient_unchecked(p, m, State<T>(e, p_mean));
  const Tangent6<T> Dh = unit_isotropic_tangent(r).template cast<T>();
  return TangentWithDerivative<T>{Tangent6<T>(Dh * g.G),
                                  Tangent6<T>(Dh * g.dG_de),
                                  Tangent6<T>(Dh * g.dG_dsigma3),
                                  g.G,
                                  g.dG_de,
                                  g.dG_dsigma3};
}

/// Time-integration rule of the hypoelastic update (the theta of the generalised midpoint rule).
enum class Integration { forward_euler, midpoint, backward_euler };

inline double integration_theta(Integration k) noexcept {
  switch (k) {
    case Integration::forward_euler:
      return 0.0;
    case Integration::midpoint:
      return 0.5;
    case Integration::backward_euler:
      return 1.0;
  }
  return 0.5;
}

inline const char* to_string(Integration k) noexcept {
  switch (k) {
    case Integration::forward_euler:
      return "forward-euler";
    case Integration::midpoint:
      return "midpoint";
    case Integration::backward_euler:
      return "backward-euler";
  }
  return "unknown";
}

/// The committed state of one Gauss point: the stress, and the void ratio as Eq. (4) gives it,
/// e = (1 + e_ref) exp(-eps_v) - 1. Track it either way:
/// - totally (the UMAT does this): e_ref = e0 of the reference configuration and eps_v the total
///   compressive volumetric strain since then; e is then exactly Eq. (4) at every increment;
/// - incrementally: e_ref = the current e and eps_v = 0 (from_void_ratio).
template <class T>
struct PointState {
  Voigt6<T> stress;  ///< Pa, tension-positive
  T e_ref;           ///< the void ratio at eps_v = 0
  T eps_v;           ///< compressive volumetric strain since e_ref (log strain, Eq. 4)

  static PointState from_void_ratio(const Voigt6<T>& stress, const T& e) {
    return PointState{stress, e, T(0)};
  }
  static PointState from_total_strain(const Voigt6<T>& stress, const T& e0, const T& eps_v) {
    return PointState{stress, e0, eps_v};
  }
  [[nodiscard]] T void_ratio() const {
    return void_ratio_after_volumetric_strain_unchecked(e_ref, eps_v);
  }
};

/// The result of one increment.
template <class T>
struct UpdateResult {
  Voigt6<T> stress;       ///< end-of-increment stress, Pa
  T e;                    ///< end-of-increment void ratio, Eq. (4)
  T eps_v;                ///< end-of-increment compressive volumetric strain (since e_ref)
  T phi_a;                ///< end-of-increment coarse volume fraction, Eq. (2) (psi_a conserved)
  T p_mean;               ///< end-of-increment p', Pa
  T G;                    ///< G(e, p') at the end of the increment, Pa
  T G_theta;              ///< the G the increment used (at the theta-point), Pa
  Tangent6<T> tangent;    ///< consistent tangent d sigma_1 / d(d eps) (DDSDDE), Pa
  int iterations = 0;     ///< Newton iterations for p'_1 (0 for forward Euler)
  Diagnostic diagnostic;  ///< not ok: the increment is refused (cut it); values unspecified
  [[nodiscard]] bool ok() const noexcept { return diagnostic.ok(); }
};

namespace detail {

/// max over elements of |x| / |y| (scalar: the plain ratio), in long double.
template <class T>
long double max_relative(const T& x, const T& y) {
  if constexpr (is_eigen_array_v<T>) {
    return static_cast<long double>((x.abs() / y.abs()).maxCoeff());
  } else {
    using std::abs;
    return scalar_part(T(abs(x))) / scalar_part(T(abs(y)));
  }
}

/// x where x > 0, else fallback (element-wise for arrays).
template <class T>
T positive_or(const T& x, const T& fallback) {
  if constexpr (is_eigen_array_v<T>) {
    return T((x > 0).select(x, fallback));
  } else {
    return x > T(0) ? x : fallback;
  }
}

/// The theta-point of one increment: solves p1 = p0 - k G(e_theta, p_theta) tr for p1.
template <class T>
struct ThetaPoint {
  T p1;       ///< p' at the end (from the Newton equation)
  T e_theta;  ///< e at the theta-point
  T G_theta;  ///< G at the theta-point
  T c;        ///< d G_theta / d(d eps_i) for i = 11, 22, 33 (zero for the shear components)
  int iterations;
  bool converged;
};

/// Solves the scalar equation of the generalised midpoint rule. T: scalar, Jet or Eigen array.
/// tr = eps11 + eps22 + eps33 of the increment (tension-positive).
template <class T, class S>
ThetaPoint<T> solve_theta_point(const Parameters<S>& p, const Mixture& m, double k, double theta,
                                const T& p0, const T& e_ref, const T& eps_v0, const T& tr) {
  using W = double;
  const T e_theta = void_ratio_after_volumetric_strain_unchecked(e_ref, T(eps_v0 - W(theta) * tr));
  const T kt = T(W(k) * tr);
  if (theta == 0.0) {
    const auto g = shear_modulus_gradient_unchecked(p, m, State<T>(e_theta, p0));
    return ThetaPoint<T>{T(p0 - kt * g.G), e_theta, g.G, T(W(0) * g.G), 0, true};
  }
  // Forward-Euler predictor, then Newton on r(p1) = p1 - p0 + k tr G(e_theta, p_theta).
  // At fixed e_theta, G(e_theta, p') = G(e_theta, p'_0) (p' / p'_0)^n: one pow per iteration.
  const T G_base = shear_modulus_unchecked(p, m, State<T>(e_theta, p0));
  T p1 = p0 - kt * G_base;
  p1 = positive_or(p1, T(W(0.5) * p0));
  // 4 ulp of the underlying floating-point type (float, double, the scalar of a Jet)
  constexpr long double tol = 4.0L * std::numeric_limits<base_scalar_t<T>>::epsilon();
  bool converged = false;
  int it = 0;
  for (; it < 50; ++it) {
    const T p_theta = T(W(1 - theta) * p0 + W(theta) * p1);
    using std::pow;
    const T G = T(G_base * pow(T(p_theta / p0), p.n));
    const T dG_dp = T(p.n * G / p_theta);
    const T r = T(p1 - p0 + kt * G);
    const T dr = T(W(1) + W(theta) * kt * dG_dp);
    const T delta = T(r / dr);
    const T next = positive_or(T(p1 - delta), T(W(0.5) * p1));
    const long double change = max_relative(T(next - p1), next);
    p1 = next;
    if (change != change) break;  // NaN: give up
    if (change <= tol) {
      converged = true;
      ++it;
      break;
    }
  }
  const T p_theta = T(W(1 - theta) * p0 + W(theta) * p1);
  const auto g = shear_modulus_gradient_unchecked(p, m, State<T>(e_theta, p_theta));
  const T c = T(W(theta) * (g.dG_de * (W(1) + e_theta) - W(k) * g.G * g.dG_dsigma3) /
                (W(1) + W(theta) * kt * g.dG_dsigma3));
  return ThetaPoint<T>{p1, e_theta, g.G, c, it, converged};
}

inline Diagnostic newton_failure(long double p1) noexcept {
  return Diagnostic{Status::out_of_range,
                    "p' at the end of the increment",
                    static_cast<double>(p1),
                    "a root of the midpoint equation; none found (tension or an increment too "
                    "large for the stress level: cut the increment)",
                    nullptr,
                    0.0,
                    -1};
}

inline Diagnostic with_quantity(Diagnostic d, const char* quantity) noexcept {
  if (!d.ok() && d.quantity != nullptr && std::strcmp(d.quantity, "sigma3") == 0) {
    d.quantity = quantity;
  }
  return d;
}

}  // namespace detail

/// One hypoelastic increment of one Gauss point (see the file comment for the rule, its error and
/// the tangent). Never throws: an invalid start or end state (p' <= 0, i.e. tension; e <= 0;
/// phi_a >= phi_tilde; invalid parameters, mixture or K/G; a Newton failure) is returned as a
/// diagnostic, and the caller cuts the increment.
/// T: double, float or ceres::Jet.
template <class T, class S>
UpdateResult<T> hypoelastic_update(const Parameters<S>& p, const Mixture& m,
                                   const BulkShearRatio& r, const PointState<T>& s0,
                                   const Voigt6<T>& dstrain,
                                   Integration rule = Integration::midpoint) noexcept {
  UpdateResult<T> out{s0.stress,           s0.e_ref, s0.eps_v,    T(0), T(0), T(0), T(0),
                      Tangent6<T>::Zero(), 0,        Diagnostic{}};
  // NaN or inf anywhere makes the sum non-finite (fast path); then name the component.
  if (!std::isfinite(
          static_cast<double>(detail::scalar_part(T(s0.stress.sum() + dstrain.sum()))))) {
    for (int i = 0; i < 6; ++i) {
      Diagnostic f = first_failure(check_finite("stress", s0.stress(i)),
                                   check_finite("strain increment", dstrain(i)));
      if (!f.ok()) {
        f.index = i;
        out.diagnostic = f;
        return out;
      }
    }
  }
  const T e0 = s0.void_ratio();
  const T p0 = mean_effective_stress(s0.stress);
  Diagnostic d =
      first_failure(check_bulk(r), detail::with_quantity(check_inputs(p, m, State<T>(e0, p0)),
                                                         "p' at the start of the increment"));
  if (!d.ok()) {
    out.diagnostic = d;
    return out;
  }
  const T tr = T(dstrain(0) + dstrain(1) + dstrain(2));
  const double theta = integration_theta(rule);
  const auto tp = detail::solve_theta_point(p, m, r.k_over_g, theta, p0, s0.e_ref, s0.eps_v, tr);
  if (!tp.converged) {
    out.diagnostic = detail::newton_failure(detail::scalar_part(tp.p1));
    return out;
  }
  // D_hat d eps
  const T vol = T(T(r.k_over_g - 2.0 / 3.0) * tr);
  Voigt6<T> Dde;
  for (int i = 0; i < 3; ++i) {
    Dde(i) = T(vol + T(2) * dstrain(i));
    Dde(i + 3) = dstrain(i + 3);
  }
  out.stress = s0.stress + tp.G_theta * Dde;
  out.tangent = unit_isotropic_tangent(r).template cast<T>() * tp.G_theta;
  for (int j = 0; j < 3; ++j) out.tangent.col(j) += tp.c * Dde;
  out.eps_v = T(s0.eps_v - tr);
  out.e = void_ratio_after_volumetric_strain_unchecked(s0.e_ref, out.eps_v);
  out.phi_a = coarse_volume_fraction_unchecked(out.e, m.psi_a, m.rho_f, m.rho_a);
  out.p_mean = mean_effective_stress(out.stress);
  out.G_theta = tp.G_theta;
  out.iterations = tp.iterations;
  // the parameters and the mixture were checked above; only the state can have left the domain
  d = first_failure(detail::with_quantity(check_state(State<T>(out.e, out.p_mean)),
                                          "p' at the end of the increment"),
                    check_coarse_fraction(out.phi_a, p.phi_tilde));
  if (!d.ok()) {
    out.diagnostic = d;
    return out;
  }
  out.G = shear_modulus_unchecked(p, m, State<T>(out.e, out.p_mean));
  // A finite state can still overflow in the update (a huge strain increment): refuse it.
  out.diagnostic = first_failure(
      detail::check_result("G", out.G), detail::check_result("G_theta", out.G_theta),
      detail::check_result("c", tp.c), detail::check_result("stress", out.stress.array()),
      detail::check_result("tangent", out.tangent.array()));
  return out;
}

/// The plain linear-elastic update with a fixed tangent, for comparison (benchmarks): the
/// increment sigma_1 = sigma_0 + D d eps, DDSDDE = D.
template <class T>
void linear_elastic_update(const Tangent6<T>& D, Voigt6<T>& stress, const Voigt6<T>& dstrain,
                           Tangent6<T>& ddsdde) {
  stress.noalias() += D * dstrain;
  ddsdde = D;
}

// ---------------------------------------------------------------------------------------------
// Batched update over many Gauss points (structure of arrays; A = Eigen::ArrayXd or ArrayXf).

/// The consistent tangent of point i of a batch is G_theta[i] D_hat + Dde[i] (c[i] m)^T.
template <class A>
struct BatchUpdate {
  std::array<A, 6> stress;  ///< end-of-increment stress components, Pa
  A e;                      ///< end-of-increment void ratio
  A eps_v;                  ///< end-of-increment compressive volumetric strain
  A G_theta;                ///< the G of the increment, Pa
  A c;                      ///< the rank-one part of the tangent (see above), Pa
  std::array<A, 6> Dde;     ///< D_hat d eps per point
  int iterations = 0;       ///< Newton iterations (the maximum over points)
  Diagnostic diagnostic;    ///< the first invalid point (index in .index), or ok

  /// The full 6x6 tangent of point i.
  [[nodiscard]] Tangent6<typename A::Scalar> tangent(Eigen::Index i,
                                                     const BulkShearRatio& r) const {
    using E = typename A::Scalar;
    Tangent6<E> D = unit_isotropic_tangent(r).template cast<E>() * G_theta(i);
    Voigt6<E> v;
    for (std::size_t k = 0; k < 6; ++k) v(static_cast<Eigen::Index>(k)) = Dde[k](i);
    for (int j = 0; j < 3; ++j) D.col(j) += c(i) * v;
    return D;
  }
};

/// One increment for every point of a batch, element-wise identical to hypoelastic_update.
/// Validity is checked for the whole batch; the diagnostic names the first bad point.
template <class A, class S>
BatchUpdate<A> hypoelastic_update_batch(const Parameters<S>& p, const Mixture& m,
                                        const BulkShearRatio& r, const std::array<A, 6>& stress0,
                                        const A& e_ref, const A& eps_v0,
                                        const std::array<A, 6>& dstrain,
                                        Integration rule = Integration::midpoint) {
  using E = typename A::Scalar;
  BatchUpdate<A> out;
  const A p0 = -(stress0[0] + stress0[1] + stress0[2]) / E(3);
  const A e0 = void_ratio_after_volumetric_strain_unchecked(e_ref, eps_v0);
  out.diagnostic =
      first_failure(check_bulk(r), detail::with_quantity(check_inputs(p, m, State<A>(e0, p0)),
                                                         "p' at the start of the increment"));
  if (!out.diagnostic.ok()) return out;
  const A tr = dstrain[0] + dstrain[1] + dstrain[2];
  const auto tp =
      detail::solve_theta_point(p, m, r.k_over_g, integration_theta(rule), p0, e_ref, eps_v0, tr);
  out.iterations = tp.iterations;
  if (!tp.converged) {
    out.diagnostic = detail::newton_failure(0.0L);
    return out;
  }
  const A vol = E(r.k_over_g - 2.0 / 3.0) * tr;
  for (std::size_t i = 0; i < 3; ++i) {
    out.Dde[i] = vol + E(2) * dstrain[i];
    out.Dde[i + 3] = dstrain[i + 3];
  }
  for (std::size_t i = 0; i < 6; ++i) out.stress[i] = stress0[i] + tp.G_theta * out.Dde[i];
  out.eps_v = eps_v0 - tr;
  out.e = void_ratio_after_volumetric_strain_unchecked(e_ref, out.eps_v);
  out.G_theta = tp.G_theta;
  out.c = tp.c;
  const A p1 = -(out.stress[0] + out.stress[1] + out.stress[2]) / E(3);
  out.diagnostic = first_failure(
      detail::with_quantity(check_state(State<A>(out.e, p1)), "p' at the end of the increment"),
      check_coarse_fraction(A(coarse_volume_fraction_unchecked(out.e, m.psi_a, m.rho_f, m.rho_a)),
                            p.phi_tilde),
      detail::check_result("G_theta", out.G_theta), detail::check_result("stress", out.stress[3]),
      detail::check_result("stress", out.stress[4]), detail::check_result("stress", out.stress[5]));
  return out;
}

}  // namespace gapstiff
