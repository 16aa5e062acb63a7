/// @file
/// The one nonlinear least-squares solve of the calibration and the model comparison: residual
/// functors over one parameter block theta, some of its entries held (a SubsetManifold), the free
/// ones inside a box, an optional robust loss; Ceres's Levenberg-Marquardt with a dense QR (the
/// method of choice for small problems) and tight tolerances; the covariance of the free entries
/// by a dense SVD.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/fit_options.hpp"

namespace gapstiff::calibration {

/// Bounds on the entries of theta; an infinite bound is no bound.
template <std::size_t N>
struct Box {
  std::array<double, N> lower;
  std::array<double, N> upper;
};

/// A Ceres problem and the loss it points to (the problem does not own the loss).
struct LeastSquaresProblem {
  std::unique_ptr<ceres::LossFunction> loss;
  std::unique_ptr<ceres::Problem> problem;
};

/// The robust loss of `kind` at residual `scale` (none: null, plain least squares).
inline std::unique_ptr<ceres::LossFunction> make_loss(LossKind kind, double scale) {
  if (kind == LossKind::huber) return std::make_unique<ceres::HuberLoss>(scale);
  if (kind == LossKind::cauchy) return std::make_unique<ceres::CauchyLoss>(scale);
  return nullptr;
}

/// The problem sum_i rho(r_i(theta)^2) / 2 over `residuals` (each a functor r(theta) of one
/// output, copied into the problem), with the entries not `free` held and the free ones in `box`.
template <std::size_t N, class Residual>
LeastSquaresProblem make_problem(const std::vector<Residual>& residuals, double* theta,
                                 const std::array<bool, N>& free, const Box<N>& box, LossKind loss,
                                 double loss_scale) {
  LeastSquaresProblem p;
  p.loss = make_loss(loss, loss_scale);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  p.problem = std::make_unique<ceres::Problem>(po);
  constexpr int n = static_cast<int>(N);
  for (const Residual& r : residuals) {
    p.problem->AddResidualBlock(new ceres::AutoDiffCostFunction<Residual, 1, n>(new Residual(r)),
                                p.loss.get(), theta);
  }
  std::vector<int> held;
  for (int k = 0; k < n; ++k) {
    if (!free[static_cast<std::size_t>(k)]) held.push_back(k);
  }
  if (held.size() == N) {
    p.problem->SetParameterBlockConstant(theta);
  } else if (!held.empty()) {
    p.problem->SetManifold(theta, new ceres::SubsetManifold(n, held));
  }
  for (int k = 0; k < n; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    if (!free[uk]) continue;
    if (std::isfinite(box.lower[uk])) p.problem->SetParameterLowerBound(theta, k, box.lower[uk]);
    if (std::isfinite(box.upper[uk])) p.problem->SetParameterUpperBound(theta, k, box.upper[uk]);
  }
  return p;
}

/// The solver settings of every fit: Levenberg-Marquardt, dense QR, one thread, silent.
inline ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-13;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  return so;
}

/// How a solve ended.
struct SolveReport {
  bool converged = false;   ///< Ceres's CONVERGENCE
  std::string termination;  ///< Ceres's termination type and message
  int iterations = 0;
  double seconds = 0.0;
  double cost = 0.0;  ///< 1/2 sum rho(r^2) at the solution
};

/// Solves the problem of make_problem from `theta`; on convergence theta holds the solution,
/// otherwise it is left as it was.
template <std::size_t N, class Residual>
SolveReport solve_least_squares(const std::vector<Residual>& residuals,
                                std::array<double, N>& theta, const std::array<bool, N>& free,
                                const Box<N>& box, LossKind loss, double loss_scale,
                                int max_iterations) {
  std::array<double, N> x = theta;
  LeastSquaresProblem p = make_problem<N>(residuals, x.data(), free, box, loss, loss_scale);
  ceres::Solver::Summary summary;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(solver_options(max_iterations), p.problem.get(), &summary);
  SolveReport r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.iterations = static_cast<int>(summary.iterations.size()) - 1;
  r.termination = std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                  summary.message;
  r.cost = summary.final_cost;
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  if (r.converged) theta = x;
  return r;
}

/// The covariance of theta at `theta` (rows and columns of the held entries zero), unscaled:
/// (J'J)^-1 of the free entries from a dense SVD of the Jacobian J (with the robust loss applied,
/// as in Ceres's covariance); false where it cannot be computed: an evaluation that fails, or a
/// Jacobian whose reciprocal condition number sigma_min^2 / sigma_max^2 is below 1e-14
/// (rank-deficient or ill-conditioned). Computed here rather than by ceres::Covariance, which
/// writes its refusals to stderr through glog.
template <std::size_t N, class Residual>
bool least_squares_covariance(
    const std::vector<Residual>& residuals, std::array<double, N> theta,
    const std::array<bool, N>& free, const Box<N>& box, LossKind loss, double loss_scale,
    Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)>& covariance) {
  constexpr double min_reciprocal_condition = 1e-14;
  covariance.setZero();
  std::vector<Eigen::Index> free_entries;
  for (std::size_t k = 0; k < N; ++k) {
    if (free[k]) free_entries.push_back(static_cast<Eigen::Index>(k));
  }
  if (free_entries.empty()) return true;
  LeastSquaresProblem p = make_problem<N>(residuals, theta.data(), free, box, loss, loss_scale);
  ceres::CRSMatrix crs;
  if (!p.problem->Evaluate(ceres::Problem::EvaluateOptions{}, nullptr, nullptr, nullptr, &crs)) {
    return false;
  }
  const auto k = static_cast<Eigen::Index>(free_entries.size());
  if (crs.num_cols != k || crs.num_rows < k) return false;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, k);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int at = crs.rows[static_cast<std::size_t>(row)];
         at < crs.rows[static_cast<std::size_t>(row) + 1]; ++at) {
      J(row, crs.cols[static_cast<std::size_t>(at)]) = crs.values[static_cast<std::size_t>(at)];
    }
  }
  if (!J.allFinite()) return false;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (!(s(k - 1) > 0.0) || s(k - 1) * s(k - 1) < min_reciprocal_condition * s(0) * s(0)) {
    return false;
  }
  const Eigen::MatrixXd& V = svd.matrixV();
  const Eigen::MatrixXd free_covariance =
      V * s.array().square().inverse().matrix().asDiagonal() * V.transpose();
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      covariance(free_entries[static_cast<std::size_t>(i)],
                 free_entries[static_cast<std::size_t>(j)]) = free_covariance(i, j);
    }
  }
  return true;
}

}  // namespace gapstiff::calibration
