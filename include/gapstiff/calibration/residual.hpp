/// @file
/// The residual of every fit: r_i = ln G_model(theta; row i) - ln G_i (a relative error, as G
/// spans decades), with theta = (ln A, alpha, n, eta, phi_tilde), over the core's
/// log_shear_modulus_unchecked (Eqs. 10-17: the same code FE users call). Generic in the scalar
/// for Ceres's AutoDiffCostFunction; its Jet gradient serves the rank test and the propagation of
/// the matrix stage's uncertainty.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// r = ln G_model(theta; row) - ln G_row. Returns false (Ceres rejects the step) where the model
/// is undefined: phi_a >= phi_tilde.
class LogResidual {
 public:
  explicit LogResidual(const Measurement& m, double sigma_r = units::reference_stress)
      : e_(m.e),
        sigma3_(m.sigma3),
        mu_(m.mu_sigma),
        phi_a_(m.phi_a()),
        log_G_(std::log(m.G)),
        sigma_r_(sigma_r),
        mixture_{m.psi_a, m.rho_f, m.rho_a, {}} {}

  template <class T>
  bool operator()(const T* const theta, T* residual) const {
    if (!(T(phi_a_) < theta[phi_tilde_index])) return false;
    const Parameters<T> p = parameters_of(theta, T(sigma_r_));
    const State<T> s{T(e_), T(sigma3_), T(mu_)};
    residual[0] = log_shear_modulus_unchecked(p, mixture_, s) - T(log_G_);
    return true;
  }

  /// The residual's gradient with respect to theta (forward-mode Jet), NaN where undefined; the
  /// residual itself in `*value` when `value` is not null.
  [[nodiscard]] Eigen::Matrix<double, 1, parameter_count> gradient(const Theta& theta,
                                                                   double* value = nullptr) const {
    using J = ceres::Jet<double, parameter_count>;
    J th[parameter_count];
    for (int k = 0; k < parameter_count; ++k) th[k] = J(theta[static_cast<std::size_t>(k)], k);
    J r;
    Eigen::Matrix<double, 1, parameter_count> g =
        Eigen::Matrix<double, 1, parameter_count>::Constant(
            std::numeric_limits<double>::quiet_NaN());
    if (!(*this)(th, &r)) return g;
    if (value != nullptr) *value = r.a;
    for (int k = 0; k < parameter_count; ++k) g(0, k) = r.v[k];
    return g;
  }

 private:
  double e_, sigma3_, mu_, phi_a_, log_G_, sigma_r_;
  Mixture mixture_;
};

/// The Jacobian of the residuals of `rows` at theta (one row per measurement).
inline Eigen::MatrixXd residual_jacobian(const std::vector<Measurement>& rows, const Theta& theta,
                                         double sigma_r) {
  Eigen::MatrixXd J(static_cast<Eigen::Index>(rows.size()), parameter_count);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    J.row(static_cast<Eigen::Index>(i)) = LogResidual(rows[i], sigma_r).gradient(theta);
  }
  return J;
}

}  // namespace gapstiff::calibration
