/// @file
/// The residual statistics of a fit over every row with the final constants: the residual
/// variance s^2 = RSS / (N - p) of ln G with its degrees of freedom N - p (p: the constants the
/// stages estimated from these rows), and per row its leverage and internally studentized
/// residual r_i / (s sqrt(1 - h_ii)), the row keeping its line in the source file.
///
/// The leverage is d(ln G_model,i) / d(ln G_i) of the estimator that was run: each row's stage
/// (matrix, structure, joint) estimated its free constants from its own rows, so h_ii is the
/// diagonal of that stage's hat matrix J (J'J)^-1 J' = Q1 Q1' (J: the residuals' Jacobian over the stage's
/// rows and free constants, at the solution; plain least squares also under a robust loss). A
/// row of a matrix stage taken from an earlier fit has h_ii = 0.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/residual.hpp"

namespace gapstiff::calibration {

/// The leverage h_ii of each of `rows` in a least-squares fit of the constants `free` from those
/// rows alone, at theta (see the file comment).
inline std::vector<double> stage_leverages(const std::vector<Measurement>& rows,
                                           const std::vector<int>& free, const Theta& theta,
                                           double sigma_r) {
  std::vector<double> h(rows.size(), 0.0);
  if (rows.empty() || free.empty()) return h;
  const Eigen::MatrixXd J = residual_jacobian(rows, theta, sigma_r);
  Eigen::MatrixXd Js(J.rows(), static_cast<Eigen::Index>(free.size()));
  for (std::size_t j = 0; j < free.size(); ++j)
    Js.col(static_cast<Eigen::Index>(j)) = J.col(free[j]);
  // H = Q1 Q1' with Q1 the first rank(J) columns of J's pivoted QR: h_ii = |row i of Q1|^2
  // (without forming J'J, whose condition number is J's squared).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Js);
  const Eigen::MatrixXd Q = qr.householderQ();
  const Eigen::MatrixXd Q1 = Q.leftCols(qr.rank());
  for (Eigen::Index i = 0; i < Js.rows(); ++i) {
    h[static_cast<std::size_t>(i)] = Q1.row(i).squaredNorm();
  }
  return h;
}

/// Fills residual_variance, residual_dof and each row's line, leverage and studentized residual
/// of a converged fit whose rows hold their residuals (fill_row_results); `first_stage_given`:
/// the matrix stage was taken from an earlier fit, not estimated from these rows.
inline void fill_residual_statistics(FitResult& result, const std::vector<Measurement>& rows,
                                     const Theta& theta, double sigma_r, bool first_stage_given) {
  Mask estimated{};
  for (std::size_t s = first_stage_given ? 1 : 0; s < result.stages.size(); ++s) {
    for (const int k : result.stages[s].free) estimated[static_cast<std::size_t>(k)] = true;
  }
  int p = 0;
  for (const bool b : estimated) p += b ? 1 : 0;
  double rss = 0.0;
  for (const RowResult& row : result.rows) rss += row.residual_ln * row.residual_ln;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.residual_dof = static_cast<int>(result.rows.size()) - p;
  result.residual_variance = result.residual_dof > 0 ? rss / result.residual_dof : nan;

  for (std::size_t i = 0; i < rows.size(); ++i) {
    result.rows[i].line = rows[i].line;
    result.rows[i].leverage = 0.0;
  }
  for (std::size_t s = first_stage_given ? 1 : 0; s < result.stages.size(); ++s) {
    const StageReport& stage = result.stages[s];
    std::vector<Measurement> stage_rows;
    std::vector<std::size_t> index;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (result.rows[i].used_in == stage.name) {
        stage_rows.push_back(rows[i]);
        index.push_back(i);
      }
    }
    const std::vector<double> h = stage_leverages(stage_rows, stage.free, theta, sigma_r);
    for (std::size_t j = 0; j < index.size(); ++j) result.rows[index[j]].leverage = h[j];
  }
  const double s = std::sqrt(result.residual_variance);
  for (RowResult& row : result.rows) {
    const double room = 1.0 - row.leverage;
    row.studentized =
        std::isfinite(s) && s > 0.0 && room > 1e-12 ? row.residual_ln / (s * std::sqrt(room)) : nan;
  }
}

}  // namespace gapstiff::calibration
