/// @file
/// Closed-form starting values. In logs the model is linear in four of its five constants:
///     ln G - ln sigma_r = ln A - alpha ln e_m + n ln(mu_sigma sigma3 / sigma_r) + eta L(phi_a),
///     L(phi_a) = -log1p(-phi_a / phi_tilde)                       (Eqs. 10-12, 16-17)
/// so for a fixed phi_tilde the least-squares problem in ln G is linear in (ln A, alpha, n, eta)
/// and is solved exactly (Eigen, column-pivoting QR). A free phi_tilde is started by profiling:
/// the linear problem is solved on a grid of phi_tilde and the best grid point is kept.
/// No user guesses are needed; Ceres then refines (bounds, robust loss, free phi_tilde).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// The regressors of one row for a given phi_tilde: x = (1, -ln e_m, ln(mu sigma3/sigma_r), L).
struct LinearRow {
  std::array<double, 4> x;
  double y;  ///< ln G - ln sigma_r
};

inline LinearRow linear_row(const Measurement& m, double phi_tilde,
                            double sigma_r = units::reference_stress) {
  LinearRow r{};
  r.x[0] = 1.0;
  r.x[1] = -std::log(m.e_m());
  r.x[2] = std::log(m.mu_sigma * m.sigma3 / sigma_r);
  const double phi = m.phi_a();
  r.x[3] = phi > 0.0 ? -std::log1p(-phi / phi_tilde) : 0.0;
  r.y = std::log(m.G) - std::log(sigma_r);
  return r;
}

struct LinearSolution {
  Theta theta{};     ///< the free linear coefficients solved, the others as given
  double rss = 0.0;  ///< residual sum of squares in ln G
  int rank = 0;      ///< numerical rank of the design for the free columns
};

/// Least squares over the free ones among (ln A, alpha, n, eta) (mask entries 0..3) on the rows'
/// regressors, the fixed ones held at their theta values. Exact (column-pivoting QR).
inline LinearSolution linear_least_squares(const std::vector<LinearRow>& rows, const Theta& theta,
                                           const Mask& free) {
  std::vector<int> cols;
  for (int k = 0; k < 4; ++k) {
    if (free[static_cast<std::size_t>(k)]) cols.push_back(k);
  }
  const auto N = static_cast<Eigen::Index>(rows.size());
  const auto p = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd X(N, p);
  Eigen::VectorXd y(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    const LinearRow& r = rows[static_cast<std::size_t>(i)];
    double rhs = r.y;
    for (std::size_t k = 0; k < 4; ++k) {
      if (!free[k]) rhs -= r.x[k] * theta[k];
    }
    for (Eigen::Index j = 0; j < p; ++j) {
      X(i, j) = r.x[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])];
    }
    y(i) = rhs;
  }
  LinearSolution s;
  s.theta = theta;
  if (p == 0) {
    s.rss = y.squaredNorm();
    return s;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  s.rank = static_cast<int>(qr.rank());
  const Eigen::VectorXd b = qr.solve(y);
  for (Eigen::Index j = 0; j < p; ++j) {
    s.theta[static_cast<std::size_t>(cols[static_cast<std::size_t>(j)])] = b(j);
  }
  s.rss = (y - X * b).squaredNorm();
  return s;
}

/// The same on measurements, with the phi_tilde in theta[4] (linear_row).
inline LinearSolution linear_least_squares(const std::vector<Measurement>& rows, const Theta& theta,
                                           const Mask& free,
                                           double sigma_r = units::reference_stress) {
  std::vector<LinearRow> lin;
  lin.reserve(rows.size());
  for (const Measurement& m : rows) lin.push_back(linear_row(m, theta[phi_tilde_index], sigma_r));
  return linear_least_squares(lin, theta, free);
}

/// Profiles a free phi_tilde: solves the linear problem on a grid of phi_tilde in
/// (max phi_a, upper) (denser near the pole) and returns the best grid point's solution.
inline LinearSolution profile_phi_tilde(const std::vector<Measurement>& rows, const Theta& theta,
                                        const Mask& free, double lower, double upper, int grid = 60,
                                        double sigma_r = units::reference_stress) {
  LinearSolution best;
  best.rss = std::numeric_limits<double>::infinity();
  for (int g = 0; g < grid; ++g) {
    // Geometric spacing of the gap phi_tilde - lower, from 1e-3 (upper - lower) to (upper - lower).
    const double t = static_cast<double>(g) / static_cast<double>(grid - 1);
    const double gap = (upper - lower) * std::pow(1e-3, 1.0 - t);
    Theta th = theta;
    th[phi_tilde_index] = lower + gap;
    LinearSolution s = linear_least_squares(rows, th, free, sigma_r);
    if (s.rss < best.rss) best = s;
  }
  return best;
}

}  // namespace gapstiff::calibration
