/// @file
/// Calibration of the model constants (ln A, alpha, n, eta, phi_tilde) on a Dataset with Ceres:
/// - stage 1, matrix: ln A, alpha, n from the rows with no coarse fraction;
/// - stage 2, structure: eta (and phi_tilde when asked) from the mixture rows, matrix fixed;
/// - joint: every free constant on every row.
/// Residuals are r_i = ln G_model - ln G_i (relative error), built with AutoDiffCostFunction over
/// the core's log_shear_modulus_unchecked (the same code FE users call). Starts are closed-form
/// (linear_start.hpp). Constants the data cannot identify are fixed at their given or preset
/// value and reported as such. Standard errors come from ceres::Covariance scaled by the residual
/// variance s^2 = 2 cost / (N - p); 95 % intervals use Student's t with N - p degrees of freedom.
/// In the two-stage fit the stage-2 covariance includes the propagated stage-1 uncertainty
/// (two-step estimator: V = T V1 T' + V2, T = I + d theta2 / d theta1).
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/homogenized.hpp"
#include "gapstiff/parameters.hpp"

namespace gapstiff::calibration {

inline constexpr std::array<const char*, parameter_count> parameter_names{"A", "alpha", "n", "eta",
                                                                          "phi_tilde"};

/// Index of a parameter name ("A", "alpha", "n", "eta", "phi_tilde"), or -1.
inline int parameter_index(const std::string& name) {
  for (int k = 0; k < parameter_count; ++k) {
    if (name == parameter_names[static_cast<std::size_t>(k)]) return k;
  }
  return -1;
}

enum class Stage { two_stage, joint };
enum class LossKind { none, huber, cauchy };

inline const char* to_string(Stage s) { return s == Stage::joint ? "joint" : "two-stage"; }
inline const char* to_string(LossKind l) {
  return l == LossKind::huber ? "huber" : l == LossKind::cauchy ? "cauchy" : "none";
}

/// Values are in the reported units: A in SI (dimensionless, = 1000 x Table 2's printed A).
using Values = std::array<std::optional<double>, parameter_count>;

struct FitOptions {
  Stage stage = Stage::two_stage;
  LossKind loss = LossKind::none;
  double loss_scale = 0.1;       ///< residual (ln G) where the robust loss starts down-weighting
  Values fixed{};                ///< held at these values (--fix name=value)
  Values reference{};            ///< fallback for unidentifiable constants (a preset), else none
  std::string reference_name{};  ///< e.g. "preset dem-spherical"
  bool fit_phi_tilde = false;    ///< estimate phi_tilde (only if identifiable)
  int max_iterations = 200;
  double confidence = 0.95;
  double sigma_r = units::reference_stress;
};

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
};

struct RowResult {
  double G_model = 0.0;         ///< Pa
  double residual_ln = 0.0;     ///< ln G_measured - ln G_model
  double relative_error = 0.0;  ///< G_model / G_measured - 1
  std::string used_in;          ///< "matrix", "structure", "joint"
};

struct Goodness {
  std::size_t N = 0;
  double rmse_ln = 0.0;             ///< RMS of ln G_measured - ln G_model
  double r2_G = 0.0;                ///< coefficient of determination of G (not ln G)
  double max_relative_error = 0.0;  ///< max |G_model / G_measured - 1|
  std::size_t max_relative_row = 0;
};

struct FitResult {
  bool converged = false;
  std::string failure{};  ///< when !converged: which stage and Ceres's termination reason
  Stage stage = Stage::two_stage;
  LossKind loss = LossKind::none;
  std::array<Estimate, parameter_count> parameters{};
  /// Covariance of theta = (ln A, alpha, n, eta, phi_tilde) (zero rows/columns for constants
  /// without an interval) and the matching correlation matrix (NaN where undefined).
  Eigen::Matrix<double, 5, 5> covariance = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 5> correlation =
      Eigen::Matrix<double, 5, 5>::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<StageReport> stages;
  Goodness goodness{};
  std::vector<RowResult> rows;
  std::vector<std::string> warnings;
  double confidence = 0.95;

  /// The fitted constants as the core's Parameters (eta = 0, phi_tilde = 0.999 if not applicable).
  [[nodiscard]] Parameters<double> model(double sigma_r = units::reference_stress) const {
    auto v = [&](int k, double dflt) {
      const double x = parameters[static_cast<std::size_t>(k)].value;
      return std::isfinite(x) ? x : dflt;
    };
    return Parameters<double>{v(0, 1.0), v(1, 0.0), v(2, 0.0), v(3, 0.0), v(4, 0.999), sigma_r};
  }
};

// ---------------------------------------------------------------------------------------------
// The residual.

/// r = ln G_model(theta; row) - ln G_row, theta = (ln A, alpha, n, eta, phi_tilde).
/// Returns false (Ceres rejects the step) where the model is undefined: phi_a >= phi_tilde.
struct LogResidual {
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
    using std::exp;
    if (!(T(phi_a_) < theta[4])) return false;
    const Parameters<T> p{exp(theta[0]), theta[1], theta[2], theta[3], theta[4], T(sigma_r_)};
    const State<T> s{T(e_), T(sigma3_), T(mu_)};
    residual[0] = log_shear_modulus_unchecked(p, mixture_, s) - T(log_G_);
    return true;
  }

  /// The residual and its gradient with respect to theta (forward-mode Jet).
  [[nodiscard]] Eigen::Matrix<double, 1, 5> gradient(const Theta& theta, double* value) const {
    using J = ceres::Jet<double, 5>;
    J th[5];
    for (int k = 0; k < 5; ++k) th[k] = J(theta[static_cast<std::size_t>(k)], k);
    J r;
    Eigen::Matrix<double, 1, 5> g =
        Eigen::Matrix<double, 1, 5>::Constant(std::numeric_limits<double>::quiet_NaN());
    if (!(*this)(th, &r)) return g;
    if (value) *value = r.a;
    for (int k = 0; k < 5; ++k) g(0, k) = r.v[k];
    return g;
  }

 private:
  double e_, sigma3_, mu_, phi_a_, log_G_, sigma_r_;
  Mixture mixture_;
};

namespace detail {

struct Bounds {
  Theta lower;
  Theta upper;
};

/// Physical bounds: A in [1e-6, 1e12] (SI), alpha in [0, 20], n in [0, 1], eta in [0, 100],
/// phi_tilde in (max phi_a of the rows, 0.999].
inline Bounds physical_bounds(const std::vector<Measurement>& rows) {
  double max_phi = 0.0;
  for (const auto& m : rows) max_phi = std::max(max_phi, m.phi_a());
  Bounds b;
  b.lower = {std::log(1e-6), 0.0, 0.0, 0.0, max_phi + 1e-9 * (1.0 + max_phi)};
  b.upper = {std::log(1e12), 20.0, 1.0, 100.0, 0.999};
  return b;
}

inline std::size_t distinct_count(std::vector<double> v, double rel_tol = 1e-9) {
  std::sort(v.begin(), v.end());
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i == 0 || std::abs(v[i] - v[i - 1]) > rel_tol * std::max(std::abs(v[i]), 1e-300)) ++n;
  }
  return n;
}

inline std::string fmt(double x, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << x;
  return os.str();
}

struct Problem {
  std::unique_ptr<ceres::LossFunction> loss;
  std::unique_ptr<ceres::Problem> problem;
};

inline Problem build_problem(const std::vector<Measurement>& rows, double* theta, const Mask& free,
                             const Bounds& bounds, const FitOptions& o) {
  Problem p;
  if (o.loss == LossKind::huber) p.loss = std::make_unique<ceres::HuberLoss>(o.loss_scale);
  if (o.loss == LossKind::cauchy) p.loss = std::make_unique<ceres::CauchyLoss>(o.loss_scale);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  p.problem = std::make_unique<ceres::Problem>(po);
  for (const auto& m : rows) {
    p.problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<LogResidual, 1, 5>(new LogResidual(m, o.sigma_r)),
        p.loss.get(), theta);
  }
  std::vector<int> constant;
  for (int k = 0; k < parameter_count; ++k) {
    if (!free[static_cast<std::size_t>(k)]) constant.push_back(k);
  }
  if (constant.size() == static_cast<std::size_t>(parameter_count)) {
    p.problem->SetParameterBlockConstant(theta);
  } else if (!constant.empty()) {
    p.problem->SetManifold(theta, new ceres::SubsetManifold(parameter_count, constant));
  }
  for (int k = 0; k < parameter_count; ++k) {
    if (!free[static_cast<std::size_t>(k)]) continue;
    p.problem->SetParameterLowerBound(theta, k, bounds.lower[static_cast<std::size_t>(k)]);
    p.problem->SetParameterUpperBound(theta, k, bounds.upper[static_cast<std::size_t>(k)]);
  }
  return p;
}

/// The state of the constants while fitting.
struct Work {
  Theta theta{};
  std::array<Estimate, parameter_count> est{};
  Values fallback{};  ///< value to hold a constant at if it turns out unidentifiable
  std::string fallback_name;
  std::string source;  ///< the data's name, for refusals
  std::vector<std::string> warnings;
};

/// Fixes constant k as unidentifiable, or throws if there is no value to hold it at.
inline void fix_unidentifiable(Work& w, int k, const std::string& why) {
  const auto uk = static_cast<std::size_t>(k);
  if (!w.fallback[uk]) {
    throw input_error(w.source, std::string(parameter_names[uk]) +
                                    " cannot be identified from these data (" + why +
                                    "); give --fix " + parameter_names[uk] +
                                    "=VALUE or --preset KEY to hold it at a known value");
  }
  const double v = *w.fallback[uk];
  w.theta[uk] = k == ln_A ? std::log(v) : v;
  w.est[uk].value = v;
  w.est[uk].status = EstimateStatus::fixed_unidentifiable;
  w.est[uk].note = why + "; held at " + fmt(v) + " (" + w.fallback_name + ")";
  w.warnings.push_back("NOT IDENTIFIABLE: " + std::string(parameter_names[uk]) + " - " + why +
                       "; it is held at " + fmt(v) + " (" + w.fallback_name +
                       "), not estimated from these data");
}

/// Identifiability of the free constants of a stage on its rows: explicit checks (one void ratio,
/// one stress, one coarse fraction), then the rank of the Jacobian at `theta` (columns scaled
/// to unit length, greedy in the order ln A, n, eta, alpha, phi_tilde). Fixes what fails.
inline void check_identifiability(Work& w, Mask& free, const std::vector<Measurement>& rows,
                                  const std::string& stage, const FitOptions& o) {
  std::vector<double> em, st, ph;
  for (const auto& m : rows) {
    em.push_back(m.e_m());
    st.push_back(m.mu_sigma * m.sigma3);
    if (m.phi_a() > 0.0) ph.push_back(m.phi_a());
  }
  const std::string where =
      " among the " + std::to_string(rows.size()) + " rows of the " + stage + " fit";
  if (free[alpha_index] && distinct_count(em) < 2) {
    free[alpha_index] = false;
    fix_unidentifiable(w, alpha_index,
                       "only one matrix void ratio e_m = " + fmt(em.front()) + where);
  }
  if (free[n_index] && distinct_count(st) < 2) {
    free[n_index] = false;
    fix_unidentifiable(w, n_index,
                       "only one confining stress " + fmt(st.front() / 1e3) + " kPa" + where);
  }
  if (free[phi_tilde_index] && distinct_count(ph) < 2) {
    free[phi_tilde_index] = false;
    fix_unidentifiable(w, phi_tilde_index,
                       ph.empty() ? "no mixture rows" + where
                                  : "only one coarse fraction phi_a = " + fmt(ph.front()) + where);
  }
  // Rank of the Jacobian (greedy Gram-Schmidt on unit columns).
  const int order[5] = {ln_A, n_index, eta_index, alpha_index, phi_tilde_index};
  const Eigen::Index N = static_cast<Eigen::Index>(rows.size());
  Eigen::MatrixXd J(N, 5);
  for (Eigen::Index i = 0; i < N; ++i) {
    J.row(i) = LogResidual(rows[static_cast<std::size_t>(i)], o.sigma_r).gradient(w.theta, nullptr);
  }
  std::vector<Eigen::VectorXd> basis;
  std::vector<int> kept;
  for (int k : order) {
    if (!free[static_cast<std::size_t>(k)]) continue;
    Eigen::VectorXd c = J.col(k);
    const double norm = c.norm();
    if (!std::isfinite(norm)) continue;  // undefined (phi_a >= phi_tilde): let the solver report
    bool dependent = norm == 0.0;
    if (!dependent) {
      c /= norm;
      for (int pass = 0; pass < 2; ++pass) {
        for (const auto& b : basis) c -= b.dot(c) * b;
      }
      dependent = c.norm() < 1e-7;
    }
    if (dependent) {
      free[static_cast<std::size_t>(k)] = false;
      std::string with;
      for (int j : kept)
        with +=
            std::string(with.empty() ? "" : ", ") + parameter_names[static_cast<std::size_t>(j)];
      fix_unidentifiable(w, k,
                         "its effect on ln G cannot be separated from that of " +
                             (with.empty() ? std::string("nothing (zero sensitivity)") : with) +
                             where + " (rank-deficient Jacobian)");
      continue;
    }
    basis.push_back(c / c.norm());
    kept.push_back(k);
  }
}

inline Theta clamp(Theta t, const Bounds& b, const Mask& free) {
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (free[k]) t[k] = std::min(std::max(t[k], b.lower[k]), b.upper[k]);
  }
  return t;
}

inline std::string termination_text(const ceres::Solver::Summary& s) {
  return std::string(ceres::TerminationTypeToString(s.termination_type)) + ": " + s.message;
}

/// One stage: identifiability, closed-form start, Ceres, covariance (in w.theta's space).
/// Returns the stage report and the free x free covariance (scaled by s^2) in `cov`.
inline StageReport run_stage(Work& w, Mask free, const std::vector<Measurement>& rows,
                             const std::string& name, const FitOptions& o,
                             Eigen::Matrix<double, 5, 5>& cov, Mask& estimated) {
  StageReport rep;
  rep.name = name;
  rep.rows = rows.size();
  cov.setZero();
  estimated.fill(false);
  const Bounds bounds = physical_bounds(rows);
  if (free[phi_tilde_index] && !(w.theta[phi_tilde_index] > bounds.lower[phi_tilde_index])) {
    w.theta[phi_tilde_index] = std::min(0.999, 0.5 * (bounds.lower[phi_tilde_index] + 1.0));
  }
  auto start = [&](const Mask& f) {
    Mask lin = f;
    lin[phi_tilde_index] = false;
    const LinearSolution s =
        f[phi_tilde_index] ? profile_phi_tilde(rows, w.theta, lin, bounds.lower[phi_tilde_index],
                                               0.999, 60, o.sigma_r)
                           : linear_least_squares(rows, w.theta, lin, o.sigma_r);
    w.theta = clamp(s.theta, bounds, f);
  };
  int p_asked = 0;
  for (bool b : free) p_asked += b ? 1 : 0;
  if (rows.size() < static_cast<std::size_t>(p_asked)) {
    throw input_error(w.source, "the " + name + " fit has fewer rows (" +
                                    std::to_string(rows.size()) + ") than free parameters (" +
                                    std::to_string(p_asked) +
                                    "); add data or fix parameters with --fix name=value");
  }
  start(free);
  const Mask before = free;
  check_identifiability(w, free, rows, name, o);
  if (free != before) start(free);

  int p = 0;
  for (int k = 0; k < parameter_count; ++k) {
    if (free[static_cast<std::size_t>(k)]) {
      rep.free.push_back(k);
      ++p;
    }
  }
  if (p == 0) {
    rep.converged = true;
    rep.termination = "nothing to estimate";
    return rep;
  }
  if (rows.size() < static_cast<std::size_t>(p)) {
    throw input_error(w.source, "the " + name + " fit has fewer rows (" +
                                    std::to_string(rows.size()) + ") than free parameters (" +
                                    std::to_string(p) +
                                    "); add data or fix parameters with --fix name=value");
  }
  Theta theta = w.theta;
  Problem prob = build_problem(rows, theta.data(), free, bounds, o);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-15;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-13;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(so, prob.problem.get(), &summary);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep.iterations = static_cast<int>(summary.iterations.size()) - 1;
  rep.termination = termination_text(summary);
  rep.cost = summary.final_cost;
  rep.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!rep.converged) return rep;
  w.theta = theta;

  // Constants that ended on a bound get no interval.
  Mask cov_free = free;
  for (int k : rep.free) {
    const auto uk = static_cast<std::size_t>(k);
    const double span = bounds.upper[uk] - bounds.lower[uk];
    if (theta[uk] <= bounds.lower[uk] + 1e-9 * span ||
        theta[uk] >= bounds.upper[uk] - 1e-9 * span) {
      cov_free[uk] = false;
      w.est[uk].status = EstimateStatus::at_bound;
      const bool low = theta[uk] <= bounds.lower[uk] + 1e-9 * span;
      w.est[uk].note = std::string("at its ") + (low ? "lower" : "upper") + " bound " +
                       fmt(k == ln_A ? std::exp(theta[uk]) : theta[uk]) + ": no interval";
      w.warnings.push_back("AT BOUND: " + std::string(parameter_names[uk]) + " ended at its " +
                           (low ? "lower" : "upper") + " physical bound in the " + name +
                           " fit; the data push it out of the physical range (no interval)");
    } else {
      w.est[uk].status = EstimateStatus::estimated;
    }
  }
  rep.dof = static_cast<int>(rows.size()) - p;
  if (rep.dof > 0) {
    rep.s2 = 2.0 * summary.final_cost / rep.dof;
    rep.t_quantile = student_t_quantile(0.5 + 0.5 * o.confidence, rep.dof);
  } else {
    w.warnings.push_back("NO INTERVALS: the " + name +
                         " fit has as many rows as free parameters (" + std::to_string(p) +
                         "): the fit is exact and its uncertainty unknown");
  }
  int pc = 0;
  for (bool b : cov_free) pc += b ? 1 : 0;
  if (pc > 0 && rep.dof > 0) {
    Problem cp = build_problem(rows, theta.data(), cov_free, bounds, o);
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = 0;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks{{theta.data(), theta.data()}};
    if (covariance.Compute(blocks, cp.problem.get())) {
      double C[25];
      covariance.GetCovarianceBlock(theta.data(), theta.data(), C);
      for (int i = 0; i < 5; ++i) {
        for (int j = 0; j < 5; ++j) cov(i, j) = C[i * 5 + j] * rep.s2;
      }
      estimated = cov_free;
    } else {
      w.warnings.push_back("NO INTERVALS: the covariance of the " + name +
                           " fit could not be computed (Jacobian rank-deficient or "
                           "ill-conditioned at the solution)");
    }
  }
  return rep;
}

}  // namespace detail

namespace detail {

/// calibrate() with, optionally, the matrix stage taken from an earlier fit (fit_structure).
inline FitResult calibrate_impl(const Dataset& data, const FitOptions& o, const FitResult* prior) {
  FitResult result;
  result.stage = o.stage;
  result.loss = o.loss;
  result.confidence = o.confidence;
  if (data.rows.empty()) throw input_error(data.source, "no data rows");
  std::vector<Measurement> matrix, mixture;
  for (const auto& m : data.rows) (m.is_matrix() ? matrix : mixture).push_back(m);

  Work w;
  w.source = data.source;
  w.fallback = o.reference;
  w.fallback_name = o.reference_name.empty() ? "reference" : o.reference_name;
  for (std::size_t k = 0; k < parameter_count; ++k) {
    if (o.fixed[k]) w.fallback[k] = o.fixed[k];
  }
  Mask free{};
  free.fill(true);
  // Starting/held values: fixed > (phi_tilde: data) > reference > neutral.
  const Theta neutral{std::log(100.0), 1.0, 0.5, 1.0, 0.7};
  for (std::size_t k = 0; k < parameter_count; ++k) {
    double v = k == ln_A ? 100.0 : neutral[k];
    if (o.reference[k]) v = *o.reference[k];
    if (o.fixed[k]) {
      v = *o.fixed[k];
      free[k] = false;
      w.est[k].status = EstimateStatus::fixed_by_user;
      w.est[k].note = "fixed by --fix";
    }
    if (k == ln_A && !(v > 0.0)) {
      throw input_error("A", "must be > 0 (got " + fmt(v) + " as a fixed or reference value)");
    }
    w.theta[k] = k == ln_A ? std::log(v) : v;
    w.est[k].value = v;
  }
  const bool need_structure = !mixture.empty();
  if (!need_structure) {
    for (std::size_t k : {std::size_t{eta_index}, std::size_t{phi_tilde_index}}) {
      if (free[k]) {
        free[k] = false;
        w.est[k].status = EstimateStatus::not_applicable;
        w.est[k].value = std::numeric_limits<double>::quiet_NaN();
        w.est[k].note = "no mixture rows";
      }
    }
  } else if (free[phi_tilde_index] && !o.fit_phi_tilde) {
    free[phi_tilde_index] = false;
    w.est[phi_tilde_index].status = EstimateStatus::fixed_given;
    if (data.e_min_a) {
      const double v = 1.0 / (1.0 + *data.e_min_a);
      w.theta[phi_tilde_index] = v;
      w.est[phi_tilde_index].value = v;
      w.est[phi_tilde_index].note =
          "1/(1 + e_min_a), e_min_a = " + fmt(*data.e_min_a) + " from the data";
    } else if (o.reference[phi_tilde_index]) {
      w.est[phi_tilde_index].note = "from " + w.fallback_name;
    } else {
      throw input_error(
          data.source,
          "phi_tilde (densest packing of the aggregates) is needed for the mixture rows: add an "
          "e_min_a column, or give --fix phi_tilde=VALUE, --preset KEY or --fit-phi-tilde");
    }
  }
  if (need_structure && !free[phi_tilde_index]) {
    const double pt = w.theta[phi_tilde_index];
    for (const auto& m : mixture) {
      if (!(m.phi_a() < pt)) {
        throw input_error(data.source, m.line, 0,
                          "phi_a = " + fmt(m.phi_a()) + " >= phi_tilde = " + fmt(pt) +
                              ": aggregate-sustained, outside the model (matrix-sustained only)");
      }
    }
  }

  Stage stage = prior ? Stage::two_stage : o.stage;
  if (stage == Stage::two_stage && matrix.empty() && !prior) {
    stage = Stage::joint;
    w.warnings.push_back(
        "no rows without coarse fraction (psi_a = 0): the matrix stage is "
        "impossible, so every constant is fitted jointly on the mixture rows");
  }
  result.stage = stage;

  Eigen::Matrix<double, 5, 5> V = Eigen::Matrix<double, 5, 5>::Zero();
  Mask has_interval{};
  std::array<double, parameter_count> effective_dof;
  effective_dof.fill(std::numeric_limits<double>::quiet_NaN());
  std::vector<std::string> used(data.rows.size());
  auto fail = [&](const StageReport& rep) {
    result.converged = false;
    result.failure = "the " + rep.name + " fit did not converge (" + rep.termination + ")";
    result.warnings = w.warnings;
    return result;
  };
  if (stage == Stage::joint) {
    Eigen::Matrix<double, 5, 5> C;
    Mask est;
    StageReport rep = run_stage(w, free, data.rows, "joint", o, C, est);
    result.stages.push_back(rep);
    if (!rep.converged) return fail(rep);
    V = C;
    has_interval = est;
    for (auto& u : used) u = "joint";
  } else {
    Mask f1 = free;
    f1[eta_index] = f1[phi_tilde_index] = false;
    Eigen::Matrix<double, 5, 5> V1 = Eigen::Matrix<double, 5, 5>::Zero();
    Mask e1{};
    StageReport r1;
    if (prior) {
      // The matrix constants, their covariance and degrees of freedom from the earlier fit.
      for (std::size_t k = 0; k < 3; ++k) {
        const Estimate& pe = prior->parameters[k];
        w.theta[k] = k == ln_A ? std::log(pe.value) : pe.value;
        w.est[k] = pe;
        e1[k] = pe.has_interval();
      }
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) V1(i, j) = prior->covariance(i, j);
      }
      for (const auto& st : prior->stages) {
        if (std::find(st.free.begin(), st.free.end(), static_cast<int>(ln_A)) != st.free.end() ||
            std::find(st.free.begin(), st.free.end(), static_cast<int>(alpha_index)) !=
                st.free.end()) {
          r1 = st;
        }
      }
      r1.name = "matrix (given)";
      r1.seconds = 0.0;
    } else {
      r1 = run_stage(w, f1, matrix, "matrix", o, V1, e1);
    }
    result.stages.push_back(r1);
    if (!r1.converged) return fail(r1);
    V = V1;
    has_interval = e1;
    if (need_structure) {
      Mask f2 = free;
      f2[ln_A] = f2[alpha_index] = f2[n_index] = false;
      Eigen::Matrix<double, 5, 5> V2;
      Mask e2;
      StageReport r2 = run_stage(w, f2, mixture, "structure", o, V2, e2);
      result.stages.push_back(r2);
      if (!r2.converged) return fail(r2);
      // Propagate the stage-1 uncertainty: theta2 = theta2(theta1), d theta2/d theta1 =
      // -(J2' J2)^-1 J2' J1 on the stage-2 rows.
      std::vector<int> s1, s2;
      for (int k = 0; k < 5; ++k) {
        if (e1[static_cast<std::size_t>(k)]) s1.push_back(k);
        if (e2[static_cast<std::size_t>(k)]) s2.push_back(k);
      }
      Eigen::Matrix<double, 5, 5> T = Eigen::Matrix<double, 5, 5>::Identity();
      if (!s1.empty() && !s2.empty()) {
        Eigen::MatrixXd J(static_cast<Eigen::Index>(mixture.size()), 5);
        for (std::size_t i = 0; i < mixture.size(); ++i) {
          J.row(static_cast<Eigen::Index>(i)) =
              LogResidual(mixture[i], o.sigma_r).gradient(w.theta, nullptr);
        }
        Eigen::MatrixXd J2(J.rows(), static_cast<Eigen::Index>(s2.size()));
        Eigen::MatrixXd J1(J.rows(), static_cast<Eigen::Index>(s1.size()));
        for (std::size_t j = 0; j < s2.size(); ++j)
          J2.col(static_cast<Eigen::Index>(j)) = J.col(s2[j]);
        for (std::size_t j = 0; j < s1.size(); ++j)
          J1.col(static_cast<Eigen::Index>(j)) = J.col(s1[j]);
        const Eigen::MatrixXd D = -(J2.transpose() * J2).ldlt().solve(J2.transpose() * J1);
        for (std::size_t a = 0; a < s2.size(); ++a) {
          for (std::size_t b = 0; b < s1.size(); ++b)
            T(s2[a], s1[b]) = D(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
        }
      }
      V = T * V1 * T.transpose() + V2;
      // Degrees of freedom of the stage-2 intervals (Welch-Satterthwaite): the variance has a
      // stage-1 part (dof1) and a stage-2 part (dof2).
      const Eigen::Matrix<double, 5, 5> V1p = T * V1 * T.transpose();
      for (int k : s2) {
        const double c1 = V1p(k, k), c2 = V2(k, k);
        const double d1 = r1.dof, d2 = r2.dof;
        if (d1 > 0 && d2 > 0 && c1 + c2 > 0.0) {
          effective_dof[static_cast<std::size_t>(k)] =
              (c1 + c2) * (c1 + c2) / (c1 * c1 / d1 + c2 * c2 / d2);
        }
      }
      for (std::size_t k = 0; k < 5; ++k) has_interval[k] = e1[k] || e2[k];
    }
    for (std::size_t i = 0; i < data.rows.size(); ++i)
      used[i] = data.rows[i].is_matrix() ? "matrix" : "structure";
  }

  // Estimates, intervals, correlation.
  result.converged = true;
  auto dof_of = [&](std::size_t k) {
    double d = std::numeric_limits<double>::quiet_NaN();
    for (const auto& s : result.stages) {
      if (std::find(s.free.begin(), s.free.end(), static_cast<int>(k)) != s.free.end()) d = s.dof;
    }
    return d;
  };
  for (std::size_t k = 0; k < parameter_count; ++k) {
    Estimate& e = w.est[k];
    if (e.status == EstimateStatus::not_applicable) continue;
    e.value = k == ln_A ? std::exp(w.theta[k]) : w.theta[k];
    if (!has_interval[k]) continue;
    // t quantile of the stage that estimated k.
    double t = std::numeric_limits<double>::quiet_NaN();
    for (const auto& s : result.stages) {
      if (std::find(s.free.begin(), s.free.end(), static_cast<int>(k)) != s.free.end())
        t = s.t_quantile;
    }
    if (std::isfinite(effective_dof[k]))
      t = student_t_quantile(0.5 + 0.5 * o.confidence, effective_dof[k]);
    e.dof = std::isfinite(effective_dof[k]) ? effective_dof[k]
            : std::isfinite(t)              ? dof_of(k)
                                            : e.dof;
    const double sd =
        std::sqrt(std::max(V(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)), 0.0));
    const double lo = w.theta[k] - t * sd;
    const double hi = w.theta[k] + t * sd;
    if (k == ln_A) {
      e.se = e.value * sd;
      e.lower = std::exp(lo);
      e.upper = std::exp(hi);
    } else {
      e.se = sd;
      // The truth is physical: clip the interval to the physical range (and say so).
      double max_phi = 0.0;
      for (const auto& m : data.rows) max_phi = std::max(max_phi, m.phi_a());
      const double pl[5] = {0.0, 0.0, 0.0, 0.0, max_phi};
      const double pu[5] = {0.0, std::numeric_limits<double>::infinity(), 1.0,
                            std::numeric_limits<double>::infinity(), 1.0};
      e.lower = std::max(lo, pl[k]);
      e.upper = std::min(hi, pu[k]);
      if (e.lower != lo || e.upper != hi) {
        e.note = "interval clipped to the physical range (Wald interval [" + fmt(lo) + ", " +
                 fmt(hi) + "])";
      }
    }
  }
  result.parameters = w.est;
  result.covariance = V;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      if (has_interval[static_cast<std::size_t>(i)] && has_interval[static_cast<std::size_t>(j)] &&
          V(i, i) > 0.0 && V(j, j) > 0.0) {
        result.correlation(i, j) = V(i, j) / std::sqrt(V(i, i) * V(j, j));
      }
    }
  }

  // Per-row results and goodness of fit, with the final constants (checked model).
  const Parameters<double> p = result.model(o.sigma_r);
  double ss_res = 0.0, ss_ln = 0.0, mean_G = 0.0;
  for (const auto& m : data.rows) mean_G += m.G;
  mean_G /= static_cast<double>(data.rows.size());
  double ss_tot = 0.0;
  for (std::size_t i = 0; i < data.rows.size(); ++i) {
    const Measurement& m = data.rows[i];
    const Mixture mix{m.psi_a, m.rho_f, m.rho_a, m.e_max_a};
    RowResult r;
    r.G_model = shear_modulus(p, mix, State<double>(m.e, m.sigma3, m.mu_sigma));
    r.residual_ln = std::log(m.G) - std::log(r.G_model);
    r.relative_error = r.G_model / m.G - 1.0;
    r.used_in = used[i];
    ss_res += (m.G - r.G_model) * (m.G - r.G_model);
    ss_tot += (m.G - mean_G) * (m.G - mean_G);
    ss_ln += r.residual_ln * r.residual_ln;
    if (std::abs(r.relative_error) > result.goodness.max_relative_error) {
      result.goodness.max_relative_error = std::abs(r.relative_error);
      result.goodness.max_relative_row = i;
    }
    result.rows.push_back(r);
  }
  result.goodness.N = data.rows.size();
  result.goodness.rmse_ln = std::sqrt(ss_ln / static_cast<double>(data.rows.size()));
  result.goodness.r2_G =
      ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : std::numeric_limits<double>::quiet_NaN();
  // Regime flags (phi_hat from e_max_a).
  std::size_t transitional = 0;
  for (const auto& m : data.rows) {
    if (m.e_max_a && m.phi_a() > matrix_sustained_limit(*m.e_max_a)) ++transitional;
  }
  if (transitional > 0) {
    w.warnings.push_back(std::to_string(transitional) +
                         " row(s) have phi_a > phi_hat = 1/(1 + e_max_a): transitional structure, "
                         "outside the matrix-sustained regime the model is made for");
  }
  result.warnings = w.warnings;
  return result;
}

}  // namespace detail

/// Calibrates the model on `data` (see the file comment): two-stage (matrix, then structure) or
/// joint, as options.stage says. Throws input_error naming the data when they cannot support the
/// fit (fewer rows than free parameters, an unidentifiable constant with no value to hold it at,
/// phi_tilde unknown, phi_a >= phi_tilde). A Ceres run that does not converge returns
/// converged = false with the reason in `failure`; no estimates are filled.
inline FitResult calibrate(const Dataset& data, const FitOptions& options = {}) {
  return detail::calibrate_impl(data, options, nullptr);
}

/// Stage 1 alone: A, alpha, n from the rows with no coarse fraction (the other rows are ignored).
inline FitResult fit_matrix(const Dataset& data, FitOptions options = {}) {
  Dataset m = data;
  m.rows.clear();
  for (const auto& r : data.rows) {
    if (r.is_matrix()) m.rows.push_back(r);
  }
  if (m.rows.empty()) {
    throw input_error(data.source,
                      "no rows without coarse fraction (psi_a = 0) for the matrix fit");
  }
  options.stage = Stage::two_stage;
  return calibrate(m, options);
}

/// Stage 2 alone: eta (and phi_tilde when asked) from the mixture rows of `data`, with A, alpha
/// and n held at the values of an earlier converged fit (`matrix`, e.g. fit_matrix on another
/// file); that fit's covariance is propagated into the intervals as in the two-stage fit.
inline FitResult fit_structure(const Dataset& data, const FitResult& matrix,
                               FitOptions options = {}) {
  if (!matrix.converged) {
    throw input_error("matrix fit", "did not converge (" + matrix.failure +
                                        "): it cannot hold A, alpha and n for the structure fit");
  }
  Dataset mix = data;
  mix.rows.clear();
  for (const auto& r : data.rows) {
    if (!r.is_matrix()) mix.rows.push_back(r);
  }
  if (mix.rows.empty()) {
    throw input_error(data.source, "no mixture rows (psi_a > 0) for the structure fit");
  }
  for (std::size_t k = 0; k < 3; ++k) options.fixed[k].reset();
  return detail::calibrate_impl(mix, options, &matrix);
}

/// Every free constant on every row at once.
inline FitResult fit_joint(const Dataset& data, FitOptions options = {}) {
  options.stage = Stage::joint;
  return calibrate(data, options);
}

}  // namespace gapstiff::calibration
