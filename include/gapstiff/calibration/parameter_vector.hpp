/// @file
/// The one parameter vector of the fits, theta = (ln A, alpha, n, eta, phi_tilde): the index
/// and name of each constant, and the two mappings every fit, report and command line uses:
/// theta <-> Parameters (the core's constants, Eqs. 10-17) and theta_k <-> the constant's value
/// (the logarithm of A keeps it positive without a bound and equalises the scales).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>

#include "gapstiff/parameters.hpp"

namespace gapstiff::calibration {

/// Index of each constant in the parameter vector theta = (ln A, alpha, n, eta, phi_tilde).
enum ParameterIndex : int {
  ln_A = 0,
  alpha_index = 1,
  n_index = 2,
  eta_index = 3,
  phi_tilde_index = 4
};
inline constexpr int parameter_count = 5;
using Theta = std::array<double, parameter_count>;
using Mask = std::array<bool, parameter_count>;
/// Values in the reported units (A in SI, dimensionless: 1000 x Table 2's printed A).
using Values = std::array<std::optional<double>, parameter_count>;

inline constexpr std::array<const char*, parameter_count> parameter_names{"A", "alpha", "n", "eta",
                                                                          "phi_tilde"};

/// Index of a parameter name ("A", "alpha", "n", "eta", "phi_tilde"), or -1.
inline int parameter_index(std::string_view name) {
  for (int k = 0; k < parameter_count; ++k) {
    if (name == parameter_names[static_cast<std::size_t>(k)]) return k;
  }
  return -1;
}

/// theta_k of a constant's value: ln A for A, the value itself for the others.
inline double to_theta(int k, double value) { return k == ln_A ? std::log(value) : value; }

/// A constant's value of theta_k: exp(theta_0) for A, theta_k itself for the others.
inline double from_theta(int k, double theta_k) { return k == ln_A ? std::exp(theta_k) : theta_k; }

/// The core's Parameters of theta (any scalar: double, Jet), with the reference stress sigma_r.
template <class T>
Parameters<T> parameters_of(const T* theta, const T& sigma_r) {
  using std::exp;
  return Parameters<T>{exp(theta[ln_A]), theta[alpha_index],     theta[n_index],
                       theta[eta_index], theta[phi_tilde_index], sigma_r};
}

/// The constants of `p` in theta's order, in their own units (A, not ln A).
inline std::array<double, parameter_count> values_of(const Parameters<double>& p) {
  return {p.A, p.alpha, p.n, p.eta, p.phi_tilde};
}

/// The core's Parameters of constants in theta's order (A, not ln A).
inline Parameters<double> parameters_of_values(const std::array<double, parameter_count>& v,
                                               double sigma_r) {
  return Parameters<double>{v[ln_A],      v[alpha_index],     v[n_index],
                            v[eta_index], v[phi_tilde_index], sigma_r};
}

/// The constants of `p` as Values (every one given), e.g. a preset as the fits' reference.
inline Values given_values(const Parameters<double>& p) {
  const auto v = values_of(p);
  return {v[0], v[1], v[2], v[3], v[4]};
}

}  // namespace gapstiff::calibration
