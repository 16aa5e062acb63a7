/// @file
/// The homogenized small-strain shear modulus of a gap-graded soil, Eq. (12) + Eq. (17):
///     G   = xi(phi_a) G_m(e_m, sigma3)
///     G_m = A sigma_r e_m^-alpha (mu_sigma sigma3 / sigma_r)^n   (Eqs. 10-12)
///     xi  = (phi_tilde / (phi_tilde - phi_a))^eta                (Eq. 16)
///     e_m = e / (1 - s),  phi_a = s / (1 + e)                     (Eqs. 2-3)
/// with s = psi_a rho_f / (psi_a rho_f + (1 - psi_a) rho_a) the aggregates' share of the solids.
/// Dynamic arrays of double states go through a packet kernel (ShearModulusPackets: the three
/// logarithms from one division, detail/packet_log.hpp); other types through the same formula
/// with std::log / Eigen's log.
///
/// Three ways to call it:
/// - `shear_modulus(p, m, state)`: checked; throws gapstiff::invalid_state naming the quantity.
/// - `try_shear_modulus(p, m, state)`: noexcept; returns Outcome{value, diagnostic}.
/// - `shear_modulus_unchecked(p, m, state)`: the branch-free kernel (for callers that validated
///   the state already, and for ceres::Jet residuals).
/// Every one works with T = float, double, long double, ceres::Jet or an Eigen array of states;
/// arrays that the caller owns are read in place as a StateView and evaluated into an ArrayView
/// (`shear_modulus(p, m, view, out)`, no allocation).
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "gapstiff/detail/packet_log.hpp"
#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/hardin.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/phase.hpp"
#include "gapstiff/structure.hpp"

namespace gapstiff {

// ---------------------------------------------------------------------------------------------
// Validity checks (noexcept; they read the scalar part of Jets and every element of arrays).

/// Checks a parameter set: A > 0, alpha >= 0, 0 <= n <= 1, eta >= 0, 0 < phi_tilde < 1,
/// sigma_r > 0, all finite.
template <class S>
Diagnostic check_parameters(const Parameters<S>& p) noexcept {
  using detail::inf;
  return first_failure(detail::check_matrix_parameters(p),
                       check_range("eta", p.eta, 0.0L, true, inf, false, "finite and >= 0"),
                       check_range("phi_tilde", p.phi_tilde, 0.0L, false, 1.0L, false, "(0, 1)"));
}

/// Checks a mixture: 0 <= psi_a < 1, rho_f > 0, rho_a > 0, e_max_a > 0 if given.
inline Diagnostic check_mixture(const Mixture& m) noexcept {
  return first_failure(check_range("psi_a", m.psi_a, 0.0L, true, 1.0L, false, "[0, 1)"),
                       check_positive("rho_f", m.rho_f), check_positive("rho_a", m.rho_a),
                       m.e_max_a ? check_positive("e_max_a", *m.e_max_a) : Diagnostic{});
}

/// Checks a state: e > 0, sigma3 > 0, mu_sigma > 0 (all finite).
template <class T>
Diagnostic check_state(const State<T>& s) noexcept {
  return first_failure(check_positive("e", s.e), check_positive("sigma3", s.sigma3),
                       check_positive("mu_sigma", s.mu_sigma));
}

/// Everything at once, as the checked entry points do it.
template <class T, class S>
Diagnostic check_inputs(const Parameters<S>& p, const Mixture& m, const State<T>& s) noexcept {
  if constexpr (!detail::is_eigen_array_v<T>) {
    // Fast path for one state: a single predicate (NaN fails every comparison); the detailed
    // checks below only run to name what is wrong.
    using W = detail::mixture_real_t<T>;
    using std::isfinite;
    const W A = detail::scalar_part(p.A), alpha = detail::scalar_part(p.alpha);
    const W n = detail::scalar_part(p.n), eta = detail::scalar_part(p.eta);
    const W pt = detail::scalar_part(p.phi_tilde), sr = detail::scalar_part(p.sigma_r);
    const W e = detail::scalar_part(s.e), s3 = detail::scalar_part(s.sigma3);
    const W mu = detail::scalar_part(s.mu_sigma);
    const W psi = W(m.psi_a), rf = W(m.rho_f), ra = W(m.rho_a);
    const bool finite = isfinite(A) && isfinite(alpha) && isfinite(eta) && isfinite(sr) &&
                        isfinite(e) && isfinite(s3) && isfinite(mu) && isfinite(rf) && isfinite(ra);
    const bool in_range = A > 0 && alpha >= 0 && n >= 0 && n <= 1 && eta >= 0 && pt > 0 && pt < 1 &&
                          sr > 0 && e > 0 && s3 > 0 && mu > 0 && psi >= 0 && psi < 1 && rf > 0 &&
                          ra > 0 && (!m.e_max_a || (*m.e_max_a > 0 && isfinite(*m.e_max_a)));
    if (finite && in_range) {
      const W mass_a = psi * rf;
      const W phi = mass_a / (mass_a + (W(1) - psi) * ra) / (W(1) + e);
      if (phi < pt) return Diagnostic{};
    }
  }
  if constexpr (detail::is_eigen_array_v<T>) {
    using Scalar = typename T::Scalar;
    if constexpr (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>) {
      // Fast path for arrays of double or float states: the parameters and the mixture once,
      // then one pass over the states without temporaries; phi_a is formed as
      // coarse_volume_fraction forms it (in the states' type) and compared as the checks below
      // compare it, so both paths accept the same states. Only a failure runs the checks below,
      // which name the first offending element.
      if (check_parameters(p).ok() && check_mixture(m).ok()) {
        const auto share = Scalar(aggregate_solid_share_unchecked(m.psi_a, m.rho_f, m.rho_a));
        const auto phi_tilde = static_cast<double>(detail::scalar_part(p.phi_tilde));
        const auto infinity = std::numeric_limits<Scalar>::infinity();
        const auto& e = s.e;
        const auto& s3 = s.sigma3;
        const auto& mu = s.mu_sigma;
        const bool valid =
            (e > Scalar(0) && e < infinity && s3 > Scalar(0) && s3 < infinity && mu > Scalar(0) &&
             mu < infinity && (share / (Scalar(1) + e)).template cast<double>() < phi_tilde)
                .all();
        if (valid) return Diagnostic{};
      }
    }
  }
  Diagnostic d = first_failure(check_parameters(p), check_mixture(m), check_state(s));
  if (!d.ok()) return d;
  using W = detail::mixture_real_t<T>;
  // states viewed in place (StateView) are read through their plain array type here
  using Plain = detail::plain_t<T>;
  const auto phi_a =
      coarse_volume_fraction_unchecked<Plain>(s.e, W(m.psi_a), W(m.rho_f), W(m.rho_a));
  return check_coarse_fraction(phi_a, p.phi_tilde);
}

// ---------------------------------------------------------------------------------------------
// The branch-free kernels.

namespace detail {
/// The two mixture factors of Eqs. (2)-(3), from the masses m_a = psi_a rho_f and
/// m_f = (1 - psi_a) rho_a (both scaled by rho_f rho_a): 1 + r = (m_a + m_f) / m_f multiplies e
/// into e_m, and s = m_a / (m_a + m_f), the aggregates' share of the solids, gives phi_a = s/(1+e).
/// No subtraction of nearly equal numbers at either end of psi_a.
template <class W>
struct MixtureTerms {
  W one_plus_r;
  W share;
  explicit MixtureTerms(const Mixture& m) {
    const W mass_f = (W(1) - W(m.psi_a)) * W(m.rho_a);
    const W mass_a = W(m.psi_a) * W(m.rho_f);
    const W total = mass_a + mass_f;
    one_plus_r = total / mass_f;
    share = mass_a / total;
  }
};
}  // namespace detail

namespace detail {
/// Eq. (12)+(17): the arithmetic of shear_modulus_unchecked, G in the unit of sigma_r (Pa), as
///     G = (A sigma_r) exp(-alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r) - eta ln(1 -
///     phi_a/phi_tilde)).
/// Three logarithms and one exponential (vectorised by Eigen for arrays) instead of three general
/// powers: about half the cost, and (A sigma_r) is kept out of the exponent so that the argument
/// stays small and its rounding costs |L| ulps, not |ln G| ~ 20. Measured against quad precision:
/// within 3 (1 + kappa + |L|) ulps, kappa the inputs' condition number and L = ln(G / (A sigma_r))
/// (|L| < 10 for soils; it grows only for extreme e_m such as psi_a -> 1).
template <class V, class S, class E, class Sigma, class Mu>
V shear_modulus_terms(const Parameters<S>& p, const Mixture& m, const E& e, const Sigma& sigma3,
                      const Mu& mu_sigma) {
  using std::exp;
  using std::log;
  using W = detail::mixture_real_t<V>;
  const detail::MixtureTerms<W> mix(m);
  const V e_m = V(e * mix.one_plus_r);        // Eq. (3)
  const V phi_a = V(mix.share / (W(1) + e));  // Eq. (2)
  // ln(1 - phi_a/phi_tilde) rather than log1p: the absolute error (what G's relative error
  // sees) is the same ulp, and Eigen vectorises log but not log1p (3x the cost for arrays).
  // One term per statement: for arrays a single fused expression of the three logarithms holds
  // too many live vector registers and spills (measured 15-20 % slower); the sums are the same.
  V exponent = V(-p.alpha * log(e_m));                      // Eqs. (10)-(12)
  exponent += p.n * log(V(mu_sigma * sigma3 / p.sigma_r));  // Eq. (11)
  exponent -= p.eta * log(V(W(1) - phi_a / p.phi_tilde));   // Eq. (16)
  return V((p.A * p.sigma_r) * exp(exponent));              // Eq. (17)
}

template <class T, class S>
T shear_modulus_kernel(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  return shear_modulus_terms<T>(p, m, s.e, s.sigma3, s.mu_sigma);
}
}  // namespace detail

/// The same G from three powers (pow is correctly rounded to within an ulp): slower, and within
/// 2 (1 + kappa) ulps whatever L. The reference form for the fast kernel in benchmarks.
template <class T, class S>
T shear_modulus_from_powers_unchecked(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  using W = detail::mixture_real_t<T>;
  const detail::MixtureTerms<W> mix(m);
  const T e_m = T(s.e * mix.one_plus_r);
  const T phi_a = T(mix.share / (W(1) + s.e));
  const T g_m = matrix_shear_modulus_from_powers_unchecked(p, e_m, s.sigma3, s.mu_sigma);
  return T(structure_variable_unchecked(phi_a, p.eta, p.phi_tilde) * g_m);
}

namespace detail {
/// ln G of Eq. (17): ln G_m - eta log1p(-phi_a / phi_tilde).
template <class T, class S>
T log_shear_modulus_kernel(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  using W = detail::mixture_real_t<T>;
  const detail::MixtureTerms<W> mix(m);
  const T e_m = T(s.e * mix.one_plus_r);        // Eq. (3)
  const T phi_a = T(mix.share / (W(1) + s.e));  // Eq. (2)
  return T(log_matrix_shear_modulus_unchecked(p, e_m, s.sigma3, s.mu_sigma) +
           log_structure_variable_unchecked(phi_a, p.eta, p.phi_tilde));
}
}  // namespace detail

namespace detail {
/// Block length for array evaluation: the kernel's temporaries (a few arrays of this length)
/// stay in L1 cache instead of streaming whole-array temporaries through memory.
inline constexpr Eigen::Index array_block = 256;

/// Applies kernel(e, sigma3, mu_sigma) -> Block over a dynamic-size Eigen array of states, in
/// blocks of fixed size (no allocation per block): a whole block's inputs are maps of the states
/// (read in place: copying them cost 13 % of the G kernel), the remainder is copied into arrays
/// padded with ones to whole packets. Every block is evaluated into aligned storage of whole
/// packets and then copied out: Eigen computes a misaligned head or a tail short of a packet with
/// scalar functions, whose rounding differs, and a state's value must not depend on its place in
/// the array or on the alignment of the memory. The kernel's first argument names its value
/// type: type_tag<Block>, or type_tag<Tail> for the remainder.
template <class V>
struct type_tag {
  using type = V;
};

/// The results go to o (s.e.size() values).
template <class T, class Kernel>
void blockwise(const State<T>& s, typename T::Scalar* o, Kernel&& kernel) {
  using Scalar = typename T::Scalar;
  using Block = Eigen::Array<Scalar, array_block, 1>;
  using Tail = Eigen::Array<Scalar, Eigen::Dynamic, 1, Eigen::ColMajor, array_block, 1>;
  using Values = Eigen::Array<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index n = s.e.size();
  const Scalar* e = s.e.data();
  const Scalar* s3 = s.sigma3.data();
  const Scalar* mu = s.mu_sigma.data();
  Eigen::Index i = 0;
  for (; i + array_block <= n; i += array_block) {
    using Map = Eigen::Map<const Block>;
    const Block g = kernel(type_tag<Block>{}, Map(e + i), Map(s3 + i), Map(mu + i));
    Eigen::Map<Block>(o + i) = g;
  }
  if (i < n) {
    constexpr Eigen::Index packet = Eigen::internal::packet_traits<Scalar>::size;
    const Eigen::Index r = n - i;
    const Eigen::Index padded = (r + packet - 1) / packet * packet;
    const auto pad = [&](const Scalar* x) {
      Tail t = Tail::Ones(padded);
      t.head(r) = Eigen::Map<const Values>(x + i, r);
      return t;
    };
    const Tail g = kernel(type_tag<Tail>{}, pad(e), pad(s3), pad(mu));
    Eigen::Map<Values>(o + i, r) = g.head(r);
  }
}

/// The same into a new array of the states' shape.
template <class T, class Kernel>
T blockwise(const State<T>& s, Kernel&& kernel) {
  T out(s.e.rows(), s.e.cols());
  blockwise(s, out.data(), std::forward<Kernel>(kernel));
  return out;
}

/// True where Eigen vectorises double (the packet kernel below needs it).
inline constexpr bool double_packets_v = Eigen::internal::packet_traits<double>::Vectorizable &&
                                         Eigen::internal::packet_traits<double>::size > 1;

/// The array kernel for double states, the arithmetic of shear_modulus_terms with its three
/// logarithms from packet::log3 (one division for the three) and no division by the constants
/// sigma_r and phi_tilde (their reciprocals are taken once): 1.4x the speed of the Eigen array
/// expression (measured by gapstiff-speed-vs-error with AVX-512; 1.2x with AVX2, 1.1x with SSE2),
/// within the same bound. A state whose logarithm arguments e_m, mu_sigma sigma3 /
/// sigma_r, 1 - phi_a / phi_tilde are not all positive and finite gives NaN (callers of the
/// unchecked kernel validated them; the checked ones refuse such states before).
/// (Templated on the scalar, double, not on the packet: a vector type as a template argument
/// draws GCC's -Wignored-attributes.)
template <class Scalar>
class ShearModulusPackets {
  static_assert(std::is_same_v<Scalar, double>, "the packet kernel's constants are for double");

 public:
  using Packet = typename Eigen::internal::packet_traits<Scalar>::type;
  static constexpr Eigen::Index size = Eigen::internal::packet_traits<Scalar>::size;

  ShearModulusPackets(const Parameters<Scalar>& p, const Mixture& m)
      : one_plus_r_(MixtureTerms<double>(m).one_plus_r),
        share_over_phi_tilde_(MixtureTerms<double>(m).share / p.phi_tilde),
        inverse_sigma_r_(1.0 / p.sigma_r),
        alpha_(p.alpha),
        n_(p.n),
        eta_(p.eta),
        scale_(p.A * p.sigma_r) {}

  /// False when a reciprocal of the parameters overflows (the caller then takes the general
  /// path, which divides).
  [[nodiscard]] bool usable() const noexcept {
    return std::isfinite(share_over_phi_tilde_) && std::isfinite(inverse_sigma_r_) &&
           std::isfinite(one_plus_r_);
  }

  /// out[i] = G(e[i], sigma3[i], mu_sigma[i]) for i < n; the last partial packet goes through a
  /// padded copy, so that a state's G does not depend on its place in the array.
  void operator()(const Scalar* e, const Scalar* sigma3, const Scalar* mu, Scalar* out,
                  Eigen::Index n) const {
    using Eigen::internal::ploadu;
    using Eigen::internal::pstoreu;
    Eigen::Index i = 0;
    for (; i + size <= n; i += size) {
      pstoreu(out + i,
              evaluate(ploadu<Packet>(e + i), ploadu<Packet>(sigma3 + i), ploadu<Packet>(mu + i)));
    }
    if (i < n) {
      constexpr auto lanes = static_cast<std::size_t>(size);
      double pad[3][lanes];
      double result[lanes];
      for (Eigen::Index j = 0; j < size; ++j) {
        const bool in = i + j < n;
        pad[0][j] = in ? e[i + j] : 1.0;
        pad[1][j] = in ? sigma3[i + j] : 1.0;
        pad[2][j] = in ? mu[i + j] : 1.0;
      }
      pstoreu(result,
              evaluate(ploadu<Packet>(pad[0]), ploadu<Packet>(pad[1]), ploadu<Packet>(pad[2])));
      for (Eigen::Index j = 0; i + j < n; ++j) out[i + j] = result[j];
    }
  }

 private:
  [[nodiscard]] Packet evaluate(const Packet& e, const Packet& sigma3, const Packet& mu) const {
    using namespace Eigen::internal;
    const Packet one = pset1<Packet>(1.0);
    const Packet e_m = pmul(e, pset1<Packet>(one_plus_r_));                         // Eq. (3)
    const Packet stress = pmul(pmul(mu, sigma3), pset1<Packet>(inverse_sigma_r_));  // Eq. (11)
    // 1 - phi_a / phi_tilde with phi_a = share / (1 + e), Eqs. (2), (16)
    const Packet pole = psub(one, pdiv(pset1<Packet>(share_over_phi_tilde_), padd(one, e)));
    Packet ln_e_m;
    Packet ln_stress;
    Packet ln_pole;
    packet::log3(e_m, stress, pole, ln_e_m, ln_stress, ln_pole);
    Packet exponent = pmul(pset1<Packet>(-alpha_), ln_e_m);  // Eqs. (10)-(12)
    exponent = pmadd(pset1<Packet>(n_), ln_stress, exponent);
    exponent = pmadd(pset1<Packet>(-eta_), ln_pole, exponent);     // Eq. (16)
    const Packet g = pmul(pset1<Packet>(scale_), pexp(exponent));  // Eq. (17)
    const Packet zero = pzero(one);
    const Packet infinity = pset1<Packet>(std::numeric_limits<double>::infinity());
    const auto inside = [&](const Packet& x) {
      return pand(pcmp_lt(zero, x), pcmp_lt(x, infinity));
    };
    const Packet valid = pand(pand(inside(e_m), inside(stress)), inside(pole));
    return pselect(valid, g, pset1<Packet>(std::numeric_limits<double>::quiet_NaN()));
  }

  double one_plus_r_;
  double share_over_phi_tilde_;
  double inverse_sigma_r_;
  double alpha_;
  double n_;
  double eta_;
  double scale_;
};

template <class T>
inline constexpr bool is_dynamic_array_v = [] {
  if constexpr (is_eigen_array_v<T>) {
    return T::SizeAtCompileTime == Eigen::Dynamic;
  } else {
    return false;
  }
}();
}  // namespace detail

/// Eq. (12)+(17), unchecked, for states read in place, into caller memory: out(i) = G (Pa) of
/// state i, with no allocation (precondition: out and the three views have the same length).
/// Doubles go through the packet kernel, other scalars block by block.
template <class Scalar, class S>
void shear_modulus_unchecked(const Parameters<S>& p, const Mixture& m, const StateView<Scalar>& s,
                             ArrayView<Scalar> out) {
  eigen_assert(out.size() == s.e.size() && s.sigma3.size() == s.e.size() &&
               s.mu_sigma.size() == s.e.size());
  if constexpr (detail::double_packets_v && std::is_same_v<Scalar, double> &&
                std::is_floating_point_v<S>) {
    const detail::ShearModulusPackets<Scalar> kernel(p.template cast<double>(), m);
    if (kernel.usable()) {
      kernel(s.e.data(), s.sigma3.data(), s.mu_sigma.data(), out.data(), s.e.size());
      return;
    }
  }
  detail::blockwise(s, out.data(), [&](auto tag, const auto& e, const auto& s3, const auto& mu) {
    return detail::shear_modulus_terms<typename decltype(tag)::type>(p, m, e, s3, mu);
  });
}

/// Eq. (12)+(17), unchecked: G (Pa). See detail::shear_modulus_kernel for the arithmetic; arrays
/// of states are evaluated in place, as for a StateView.
template <class T, class S>
T shear_modulus_unchecked(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  if constexpr (detail::is_dynamic_array_v<T>) {
    using Scalar = typename T::Scalar;
    const Eigen::Index n = s.e.size();
    T out(s.e.rows(), s.e.cols());
    shear_modulus_unchecked(p, m,
                            StateView<Scalar>{ConstArrayView<Scalar>(s.e.data(), n),
                                              ConstArrayView<Scalar>(s.sigma3.data(), n),
                                              ConstArrayView<Scalar>(s.mu_sigma.data(), n)},
                            ArrayView<Scalar>(out.data(), n));
    return out;
  } else {
    return detail::shear_modulus_kernel(p, m, s);
  }
}

/// ln G of Eq. (17), unchecked: ln G_m - eta log1p(-phi_a / phi_tilde).
template <class T, class S>
T log_shear_modulus_unchecked(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  if constexpr (detail::is_dynamic_array_v<T>) {
    return detail::blockwise(s, [&](auto tag, const auto& e, const auto& s3, const auto& mu) {
      using V = typename decltype(tag)::type;
      return detail::log_shear_modulus_kernel(p, m, State<V>{V(e), V(s3), V(mu)});
    });
  } else {
    return detail::log_shear_modulus_kernel(p, m, s);
  }
}

/// G and its derivatives with respect to the state at fixed mixture (psi_a, hence e_m / e, fixed):
///   d ln G / d e = -alpha / e - eta phi_a / ((1 + e)(phi_tilde - phi_a)),
///   d ln G / d sigma3 = n / sigma3.
template <class T>
struct ShearModulusGradient {
  T G;           ///< Pa
  T dG_de;       ///< Pa
  T dG_dsigma3;  ///< dimensionless (Pa / Pa)
  T dlnG_de;
  T dlnG_dsigma3;  ///< 1/Pa
};

template <class T, class S>
ShearModulusGradient<T> shear_modulus_gradient_unchecked(const Parameters<S>& p, const Mixture& m,
                                                         const State<T>& s) {
  using W = detail::mixture_real_t<T>;
  const detail::MixtureTerms<W> mix(m);
  const T one_plus_e = T(W(1) + s.e);
  const T phi_a = T(mix.share / one_plus_e);
  const T g = shear_modulus_unchecked(p, m, s);
  const T dlnG_de = T(-p.alpha / s.e - p.eta * phi_a / (one_plus_e * (p.phi_tilde - phi_a)));
  const T dlnG_dsigma3 = T(p.n / s.sigma3);
  return ShearModulusGradient<T>{g, T(g * dlnG_de), T(g * dlnG_dsigma3), dlnG_de, dlnG_dsigma3};
}

// ---------------------------------------------------------------------------------------------
// Checked (throwing) entry points.

/// Eq. (12)+(17): G (Pa). Throws gapstiff::invalid_state for an invalid parameter set, mixture
/// or state, for phi_a >= phi_tilde, and for a result that overflows.
template <class T, class S>
T shear_modulus(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  throw_if_invalid(check_inputs(p, m, s));
  T g = shear_modulus_unchecked(p, m, s);
  throw_if_invalid(detail::check_modulus("G", g));
  return g;
}

/// Eq. (12)+(17) for states read in place, into caller memory (out of the states' length): the
/// checked array path without allocation, for arrays an FE code or numpy owns. Throws
/// gapstiff::invalid_state like shear_modulus, naming the element; out is unspecified then.
template <class Scalar, class S>
void shear_modulus(const Parameters<S>& p, const Mixture& m, const StateView<Scalar>& s,
                   ArrayView<Scalar> out) {
  throw_if_invalid(check_inputs(p, m, s));
  shear_modulus_unchecked(p, m, s, out);
  throw_if_invalid(detail::check_modulus("G", out));
}

/// ln G (ln Pa), checked like shear_modulus.
template <class T, class S>
T log_shear_modulus(const Parameters<S>& p, const Mixture& m, const State<T>& s) {
  throw_if_invalid(check_inputs(p, m, s));
  T lg = log_shear_modulus_unchecked(p, m, s);
  throw_if_invalid(detail::check_result("ln G", lg));
  return lg;
}

/// G and its analytic gradient, checked like shear_modulus.
template <class T, class S>
ShearModulusGradient<T> shear_modulus_gradient(const Parameters<S>& p, const Mixture& m,
                                               const State<T>& s) {
  throw_if_invalid(check_inputs(p, m, s));
  auto g = shear_modulus_gradient_unchecked(p, m, s);
  throw_if_invalid(first_failure(detail::check_modulus("G", g.G),
                                 detail::check_result("dG/de", g.dG_de),
                                 detail::check_result("dG/dsigma3", g.dG_dsigma3)));
  return g;
}

// ---------------------------------------------------------------------------------------------
// Non-throwing entry points, for FE codes that must not throw.

template <class T, class S>
Outcome<T> try_shear_modulus(const Parameters<S>& p, const Mixture& m, const State<T>& s) noexcept {
  Diagnostic d = check_inputs(p, m, s);
  if (!d.ok()) return Outcome<T>{s.e, d};
  T g = shear_modulus_unchecked(p, m, s);
  d = detail::check_modulus("G", g);
  return Outcome<T>{std::move(g), d};
}

/// The non-throwing form of shear_modulus(p, m, view, out): the diagnostic, out unspecified
/// unless it is ok.
template <class Scalar, class S>
Diagnostic try_shear_modulus(const Parameters<S>& p, const Mixture& m, const StateView<Scalar>& s,
                             ArrayView<Scalar> out) noexcept {
  const Diagnostic d = check_inputs(p, m, s);
  if (!d.ok()) return d;
  shear_modulus_unchecked(p, m, s, out);
  return detail::check_modulus("G", out);
}

template <class T, class S>
Outcome<T> try_log_shear_modulus(const Parameters<S>& p, const Mixture& m,
                                 const State<T>& s) noexcept {
  Diagnostic d = check_inputs(p, m, s);
  if (!d.ok()) return Outcome<T>{s.e, d};
  T lg = log_shear_modulus_unchecked(p, m, s);
  d = detail::check_result("ln G", lg);
  return Outcome<T>{std::move(lg), d};
}

// ---------------------------------------------------------------------------------------------
// The whole picture for one state (double), as the evaluate example prints it.

struct Evaluation {
  double e;        ///< overall void ratio
  double e_m;      ///< matrix void ratio, Eq. (3)
  double phi_a;    ///< coarse volume fraction, Eq. (2)
  double psi_a;    ///< coarse mass fraction
  double sigma3;   ///< Pa
  double G_m;      ///< matrix modulus, Eq. (12), Pa
  double xi;       ///< structure variable, Eq. (16)
  double G;        ///< overall modulus, Eq. (17), Pa
  double phi_hat;  ///< Eq. (14a), or -1 when e_max_a is unknown
  Regime regime;   ///< matrix-sustained or transitional (aggregate-sustained is refused)
};

/// Evaluates one state in full. Throws gapstiff::invalid_state like shear_modulus, and with
/// Status::overflow when G itself is representable but one of its factors G_m or xi is not
/// (G = G_m xi is computed from logarithms, so it can be finite while G_m underflows).
template <class S>
Evaluation evaluate(const Parameters<S>& p, const Mixture& m, const State<double>& s) {
  throw_if_invalid(check_inputs(p, m, s));
  const Parameters<double> pd = p.template cast<double>();
  Evaluation r{};
  r.e = s.e;
  r.e_m = matrix_void_ratio_unchecked(s.e, m.psi_a, m.rho_f, m.rho_a);
  r.phi_a = coarse_volume_fraction_unchecked(s.e, m.psi_a, m.rho_f, m.rho_a);
  r.psi_a = m.psi_a;
  r.sigma3 = s.sigma3;
  r.G_m = matrix_shear_modulus_unchecked(pd, r.e_m, s.sigma3, s.mu_sigma);
  r.xi = structure_variable_unchecked(r.phi_a, pd.eta, pd.phi_tilde);
  r.G = shear_modulus_unchecked(pd, m, s);
  r.phi_hat = m.e_max_a ? matrix_sustained_limit_unchecked(*m.e_max_a) : -1.0;
  r.regime = classify_structure(r.phi_a, r.phi_hat, pd.phi_tilde);
  throw_if_invalid(first_failure(detail::check_modulus("G_m", r.G_m),
                                 detail::check_modulus("xi", r.xi),
                                 detail::check_modulus("G", r.G)));
  return r;
}

}  // namespace gapstiff
