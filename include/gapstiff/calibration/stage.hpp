/// @file
/// One stage of a fit (the matrix, the structure, or every constant jointly) on its rows: the
/// constants the rows cannot identify held (identifiability.hpp), the closed-form start
/// (linear_start.hpp), the Ceres solve inside the physical bounds (least_squares.hpp), the
/// constants that ended on a bound, and the covariance scaled by the residual variance
/// s^2 = 2 cost / (N - p) with Student's t quantile for the intervals.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/fit_options.hpp"
#include "gapstiff/calibration/fit_result.hpp"
#include "gapstiff/calibration/identifiability.hpp"
#include "gapstiff/calibration/least_squares.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/residual.hpp"
#include "gapstiff/calibration/student_t.hpp"
#include "gapstiff/errors.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::calibration {

/// The physical bounds of theta: A in [1e-6, 1e12] (SI), alpha in [0, 20], n in [0, 1],
/// eta in [0, 100], phi_tilde in (max phi_a of the rows, 0.999].
inline Box<parameter_count> physical_bounds(const std::vector<Measurement>& rows) {
  double max_phi = 0.0;
  for (const auto& m : rows) max_phi = std::max(max_phi, m.phi_a());
  Box<parameter_count> b{};
  b.lower = {std::log(1e-6), 0.0, 0.0, 0.0, max_phi + 1e-9 * (1.0 + max_phi)};
  b.upper = {std::log(1e12), 20.0, 1.0, 100.0, 0.999};
  return b;
}

/// The constants while a fit runs: theta, each estimate's status and note, the values to hold a
/// constant at when the data cannot identify it, and the warnings so far.
struct FitState {
  Theta theta{};
  std::array<Estimate, parameter_count> estimates{};
  Values fallback{};  ///< value to hold a constant at if it turns out unidentifiable
  std::string fallback_name;
  std::string source;  ///< the data's name, for refusals
  std::vector<std::string> warnings;

  /// Holds constant k at its fallback value because the data cannot identify it (`why`), or
  /// throws input_error naming the data when there is no value to hold it at.
  void hold_unidentifiable(int k, const std::string& why) {
    const auto uk = static_cast<std::size_t>(k);
    const std::string name = parameter_names[uk];
    if (!fallback[uk]) {
      throw input_error(source, name + " cannot be identified from these data (" + why +
                                    "); give --fix " + name +
                                    "=VALUE or --preset KEY to hold it at a known value");
    }
    const double v = *fallback[uk];
    const std::string held = io::format_significant(v, 4);
    theta[uk] = to_theta(k, v);
    estimates[uk].value = v;
    estimates[uk].status = EstimateStatus::fixed_unidentifiable;
    estimates[uk].note = why + "; held at " + held + " (" + fallback_name + ")";
    warnings.push_back("NOT IDENTIFIABLE: " + name + " - " + why + "; it is held at " + held +
                       " (" + fallback_name + "), not estimated from these data");
  }
};

/// What one stage returns beside its report: the covariance of theta (scaled by s^2; zero where
/// no interval) and which constants have an interval.
struct StageCovariance {
  ThetaMatrix covariance = ThetaMatrix::Zero();
  Mask has_interval{};
};

namespace detail {

inline Theta clamp(Theta t, const Box<parameter_count>& b, const Mask& free) {
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (free[k]) t[k] = std::min(std::max(t[k], b.lower[k]), b.upper[k]);
  }
  return t;
}

inline int count(const Mask& m) {
  int n = 0;
  for (const bool b : m) n += b ? 1 : 0;
  return n;
}

/// Refuses a stage with fewer rows than free constants.
inline void require_rows(const FitState& w, const std::string& name, std::size_t rows, int free) {
  if (rows < static_cast<std::size_t>(free)) {
    throw input_error(w.source, "the " + name + " fit has fewer rows (" + std::to_string(rows) +
                                    ") than free parameters (" + std::to_string(free) +
                                    "); add data or fix parameters with --fix name=value");
  }
}

/// The closed-form start of the free constants (a free phi_tilde by profiling), in the bounds.
inline void closed_form_start(FitState& w, const Mask& free, const std::vector<Measurement>& rows,
                              const Box<parameter_count>& bounds, double sigma_r) {
  Mask linear = free;
  linear[phi_tilde_index] = false;
  const LinearSolution s =
      free[phi_tilde_index] ? profile_phi_tilde(rows, w.theta, linear,
                                                bounds.lower[phi_tilde_index], 0.999, 60, sigma_r)
                            : linear_least_squares(rows, w.theta, linear, sigma_r);
  w.theta = clamp(s.theta, bounds, free);
}

/// Holds what the design and then the rank test find unidentifiable; returns the free mask left.
inline Mask hold_unidentifiable(FitState& w, Mask free, const std::vector<Measurement>& rows,
                                const std::string& name, double sigma_r) {
  for (const Unidentifiable& u : unidentifiable_by_design(rows, free, name)) {
    free[static_cast<std::size_t>(u.index)] = false;
    w.hold_unidentifiable(u.index, u.why);
  }
  for (const Unidentifiable& u : unidentifiable_by_rank(rows, free, w.theta, name, sigma_r)) {
    free[static_cast<std::size_t>(u.index)] = false;
    w.hold_unidentifiable(u.index, u.why);
  }
  return free;
}

/// Marks the constants that ended on a bound (no interval) and the others estimated; returns
/// the mask of those with an interval.
inline Mask mark_bounds(FitState& w, const StageReport& rep, const Mask& free,
                        const Box<parameter_count>& bounds) {
  Mask with_interval = free;
  for (const int k : rep.free) {
    const auto uk = static_cast<std::size_t>(k);
    const double span = bounds.upper[uk] - bounds.lower[uk];
    const bool low = w.theta[uk] <= bounds.lower[uk] + 1e-9 * span;
    const bool high = w.theta[uk] >= bounds.upper[uk] - 1e-9 * span;
    if (!low && !high) {
      w.estimates[uk].status = EstimateStatus::estimated;
      continue;
    }
    with_interval[uk] = false;
    w.estimates[uk].status = EstimateStatus::at_bound;
    w.estimates[uk].note = std::string("at its ") + (low ? "lower" : "upper") + " bound " +
                           io::format_significant(from_theta(k, w.theta[uk]), 4) + ": no interval";
    w.warnings.push_back("AT BOUND: " + std::string(parameter_names[uk]) + " ended at its " +
                         (low ? "lower" : "upper") + " physical bound in the " + rep.name +
                         " fit; the data push it out of the physical range (no interval)");
  }
  return with_interval;
}

}  // namespace detail

/// Runs one stage (see the file comment) with the constants of `free` estimated on `rows`,
/// starting from and updating w.theta. Throws input_error for fewer rows than free constants or
/// an unidentifiable constant with no value to hold it at; a solve that does not converge is
/// reported (converged = false) with Ceres's reason.
inline StageReport run_stage(FitState& w, Mask free, const std::vector<Measurement>& rows,
                             const std::string& name, const FitOptions& o, StageCovariance& out) {
  StageReport rep;
  rep.name = name;
  rep.rows = rows.size();
  out = StageCovariance{};
  const Box<parameter_count> bounds = physical_bounds(rows);
  if (free[phi_tilde_index] && !(w.theta[phi_tilde_index] > bounds.lower[phi_tilde_index])) {
    w.theta[phi_tilde_index] = std::min(0.999, 0.5 * (bounds.lower[phi_tilde_index] + 1.0));
  }
  detail::require_rows(w, name, rows.size(), detail::count(free));
  detail::closed_form_start(w, free, rows, bounds, o.sigma_r);
  const Mask before = free;
  free = detail::hold_unidentifiable(w, free, rows, name, o.sigma_r);
  if (free != before) detail::closed_form_start(w, free, rows, bounds, o.sigma_r);

  for (int k = 0; k < parameter_count; ++k) {
    if (free[static_cast<std::size_t>(k)]) rep.free.push_back(k);
  }
  const int p = static_cast<int>(rep.free.size());
  if (p == 0) {
    rep.converged = true;
    rep.termination = "nothing to estimate";
    return rep;
  }
  detail::require_rows(w, name, rows.size(), p);
  std::vector<LogResidual> residuals;
  residuals.reserve(rows.size());
  for (const auto& m : rows) residuals.emplace_back(m, o.sigma_r);
  const SolveReport solved = solve_least_squares<parameter_count>(
      residuals, w.theta, free, bounds, o.loss, o.loss_scale, o.max_iterations);
  rep.seconds = solved.seconds;
  rep.iterations = solved.iterations;
  rep.termination = solved.termination;
  rep.cost = solved.cost;
  rep.converged = solved.converged;
  if (!rep.converged) return rep;

  const Mask with_interval = detail::mark_bounds(w, rep, free, bounds);
  rep.dof = static_cast<int>(rows.size()) - p;
  if (rep.dof > 0) {
    rep.s2 = 2.0 * solved.cost / rep.dof;
    rep.t_quantile = student_t_quantile(0.5 + 0.5 * o.confidence, rep.dof);
  } else {
    w.warnings.push_back("NO INTERVALS: the " + name +
                         " fit has as many rows as free parameters (" + std::to_string(p) +
                         "): the fit is exact and its uncertainty unknown");
  }
  if (detail::count(with_interval) > 0 && rep.dof > 0) {
    ThetaMatrix C;
    if (least_squares_covariance<parameter_count>(residuals, w.theta, with_interval, bounds, o.loss,
                                                  o.loss_scale, C)) {
      out.covariance = C * rep.s2;
      out.has_interval = with_interval;
    } else {
      w.warnings.push_back("NO INTERVALS: the covariance of the " + name +
                           " fit could not be computed (Jacobian rank-deficient or "
                           "ill-conditioned at the solution)");
    }
  }
  return rep;
}

}  // namespace gapstiff::calibration
