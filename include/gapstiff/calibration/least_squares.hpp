/// @file
/// The one nonlinear least-squares solve of the calibration and the model comparison: residual
/// functors over one parameter block theta, some of its entries held (a SubsetManifold), the free
/// ones inside a box, an optional robust loss; Ceres's Levenberg-Marquardt with a dense QR (the
/// method of choice for small problems) and tight tolerances; the covariance of the free entries
/// by a dense SVD.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Core>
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
/// (J'J)^-1 of the free entries, by a dense SVD; false where it cannot be computed (a
/// rank-deficient or ill-conditioned Jacobian).
template <std::size_t N, class Residual>
bool least_squares_covariance(
    const std::vector<Residual>& residuals, std::array<double, N> theta,
    const std::array<bool, N>& free, const Box<N>& box, LossKind loss, double loss_scale,
    Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(N)>& covariance) {
  LeastSquaresProblem p = make_problem<N>(residuals, theta.data(), free, box, loss, loss_scale);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;
  ceres::Covariance c(co);
  const std::vector<std::pair<const double*, const double*>> blocks{{theta.data(), theta.data()}};
  if (!c.Compute(blocks, p.problem.get())) return false;
  std::array<double, N * N> C{};
  c.GetCovarianceBlock(theta.data(), theta.data(), C.data());
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j < N; ++j) {
      covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = C[i * N + j];
    }
  }
  return true;
}

}  // namespace gapstiff::calibration
