/// @file
/// The model's inputs, grouped by what they describe: `Parameters` (the constants of Eqs. 10-17,
/// fitted once per soil), `Mixture` (what the soil is made of) and `State` (where it is now).
#pragma once

#include <optional>

#include "gapstiff/detail/scalar.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff {

/// Constants of the homogenized model, Eqs. (10), (11), (16), in SI.
///
/// - A: Hardin's coefficient of Eq. (11), dimensionless in G_m / sigma_r. Note that Table 2 of the
///   paper prints A in MPa/kPa (A_SI = 1000 x the printed value; see presets.hpp).
/// - alpha: void-ratio exponent of Eq. (11), >= 0.
/// - n: stress exponent of Eq. (10), in [0, 1].
/// - eta: structure parameter of Eq. (16), >= 0.
/// - phi_tilde: densest packing fraction of the aggregates, Eq. (14b), in (0, 1).
/// - sigma_r: reference stress of Eq. (10), Pa (100 kPa).
///
/// S is the scalar: double for evaluation, ceres::Jet for fitting.
template <class S>
struct Parameters {
  S A;
  S alpha;
  S n;
  S eta;
  S phi_tilde;
  S sigma_r = S(units::reference_stress);

  /// The same parameters in another scalar type (e.g. double -> Jet, double -> float).
  template <class U>
  [[nodiscard]] Parameters<U> cast() const {
    return Parameters<U>{U(A), U(alpha), U(n), U(eta), U(phi_tilde), U(sigma_r)};
  }
};

/// What the soil is made of: the coarse mass fraction and the particle densities (kg/m^3), and
/// optionally the loosest void ratio of the aggregates alone, e_max^a, which sets phi_hat
/// (Eq. 14a), the end of the matrix-sustained regime.
struct Mixture {
  double psi_a = 0.0;
  double rho_f = units::quartz_density;
  double rho_a = units::quartz_density;
  std::optional<double> e_max_a{};
};

/// n values in caller memory, read or written in place (an FE code's arrays, a numpy buffer).
template <class Scalar>
using ArrayView = Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>>;
template <class Scalar>
using ConstArrayView = Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>>;

/// Where the soil is: overall void ratio e, overall effective confining stress sigma3 (Pa), and
/// the stress ratio mu_sigma = sigma3_m / sigma3 of the matrix (Eq. 12; 1 for lab data, where the
/// matrix stress is unknown and its effect is absorbed in eta).
/// T is a scalar, a Jet, or an Eigen array (one element per state).
template <class T>
struct State {
  T e;
  T sigma3;
  T mu_sigma;

  State(T e_, T sigma3_)
      : e(std::move(e_)), sigma3(std::move(sigma3_)), mu_sigma(detail::ones_like(e)) {}
  State(T e_, T sigma3_, T mu_sigma_)
      : e(std::move(e_)), sigma3(std::move(sigma3_)), mu_sigma(std::move(mu_sigma_)) {}
};

/// States read in place from caller memory: e, sigma3 and mu_sigma as views of the same length
/// (built with all three; the homogenized model evaluates them into an ArrayView without
/// allocating).
template <class Scalar>
using StateView = State<ConstArrayView<Scalar>>;

}  // namespace gapstiff
