/// @file
/// What a fit returns: each constant's estimate with its status (estimated, at a bound, fixed,
/// given, unidentifiable, not applicable), standard error and interval; the covariance and
/// correlation of theta; a report per stage (Ceres's termination, iterations, residual variance);
/// the per-row residuals and the goodness of fit; the warnings.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/parameters.hpp"
#include "gapstiff/units.hpp"

namespace gapstiff::calibration {

/// How a constant got its value.
enum class EstimateStatus {
  estimated,             ///< fitted, with an interval
  at_bound,              ///< fitted but at a physical bound: no interval
  fixed_by_user,         ///< --fix
  fixed_given,           ///< phi_tilde from the e_min_a column or a preset, not fitted
  fixed_unidentifiable,  ///< the data cannot identify it: held at the preset / given value
  not_applicable         ///< not needed by these data (eta, phi_tilde without mixture rows)
};

inline const char* to_string(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::estimated:
      return "estimated";
    case EstimateStatus::at_bound:
      return "at-bound";
    case EstimateStatus::fixed_by_user:
      return "fixed";
    case EstimateStatus::fixed_given:
      return "given";
    case EstimateStatus::fixed_unidentifiable:
      return "unidentifiable";
    case EstimateStatus::not_applicable:
      return "not-applicable";
  }
  return "?";
}

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();  ///< A in SI
  EstimateStatus status = EstimateStatus::estimated;
  std::string note{};  ///< why it is fixed, where its value comes from
  double se = std::numeric_limits<double>::quiet_NaN();     ///< standard error (A: delta method)
  double lower = std::numeric_limits<double>::quiet_NaN();  ///< confidence interval
  double upper = std::numeric_limits<double>::quiet_NaN();
  double dof = std::numeric_limits<double>::quiet_NaN();  ///< degrees of freedom of the interval
  [[nodiscard]] bool has_interval() const { return std::isfinite(lower) && std::isfinite(upper); }
};

struct StageReport {
  std::string name;  ///< "matrix", "structure", "joint"
  std::size_t rows = 0;
  std::vector<int> free;  ///< indices of the constants estimated in this stage
  bool converged = false;
  std::string termination;  ///< Ceres's termination type and message
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;                                     ///< 1/2 sum rho(r^2) at the solution
  int dof = 0;                                           ///< rows - free
  double s2 = std::numeric_limits<double>::quiet_NaN();  ///< residual variance 2 cost / dof
  double t_quantile = std::numeric_limits<double>::quiet_NaN();

  /// Whether this stage estimated constant k.
  [[nodiscard]] bool estimates(int k) const {
    for (const int f : free) {
      if (f == k) return true;
    }
    return false;
  }
};

struct RowResult {
  double G_model = 0.0;         ///< Pa
  double residual_ln = 0.0;     ///< ln G_measured - ln G_model
  double relative_error = 0.0;  ///< G_model / G_measured - 1
  std::string used_in;          ///< "matrix", "structure", "joint"
  std::size_t line = 0;         ///< the row's line in the source file (Measurement::line)
  double leverage = 0.0;        ///< h_ii of its stage's hat matrix (residual_statistics.hpp)
  /// residual_ln / (s sqrt(1 - h_ii)), s^2 the residual variance; NaN without degrees of freedom
  double studentized = std::numeric_limits<double>::quiet_NaN();
};

struct Goodness {
  std::size_t N = 0;
  double rmse_ln = 0.0;             ///< RMS of ln G_measured - ln G_model
  double r2_G = 0.0;                ///< coefficient of determination of G (not ln G)
  double max_relative_error = 0.0;  ///< max |G_model / G_measured - 1|
  std::size_t max_relative_row = 0;
};

/// A 5 x 5 matrix over theta.
using ThetaMatrix = Eigen::Matrix<double, parameter_count, parameter_count>;

struct FitResult {
  bool converged = false;
  std::string failure{};  ///< when !converged: which stage and Ceres's termination reason
  Stage stage = Stage::two_stage;
  LossKind loss = LossKind::none;
  std::array<Estimate, parameter_count> parameters{};
  /// Covariance of theta = (ln A, alpha, n, eta, phi_tilde) (zero rows/columns for constants
  /// without an interval) and the matching correlation matrix (NaN where undefined).
  ThetaMatrix covariance = ThetaMatrix::Zero();
  ThetaMatrix correlation = ThetaMatrix::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<StageReport> stages;
  Goodness goodness{};
  std::vector<RowResult> rows;
  std::vector<std::string> warnings;
  double confidence = 0.95;
  double sigma_r = units::reference_stress;  ///< the reference stress of Eq. (10), Pa
  /// The residual variance of ln G over every row with the final constants, RSS / (N - p), and
  /// its degrees of freedom N - p (p: the constants estimated from these rows); what a
  /// prediction interval adds to the model's own uncertainty (residual_statistics.hpp).
  double residual_variance = std::numeric_limits<double>::quiet_NaN();
  int residual_dof = 0;

  /// The fitted constants as the core's Parameters (eta = 0, phi_tilde = 0.999 if not applicable).
  [[nodiscard]] Parameters<double> model() const { return model(sigma_r); }
  /// The same with another reference stress.
  [[nodiscard]] Parameters<double> model(double reference_stress) const {
    const std::array<double, parameter_count> fallback{1.0, 0.0, 0.0, 0.0, 0.999};
    std::array<double, parameter_count> v{};
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = std::isfinite(parameters[k].value) ? parameters[k].value : fallback[k];
    }
    return parameters_of_values(v, reference_stress);
  }
};

}  // namespace gapstiff::calibration
