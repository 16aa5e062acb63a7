/// @file
/// The paper's model beside the models a user would pick instead, each fitted to the same data
/// with the same residual (ln G measured - ln G model) and scored by RMSE, max relative error,
/// AIC and BIC (so that more parameters are not rewarded blindly).
///
/// A model is a void-ratio function F (void_ratio_functions.hpp) of a void ratio x, and a mixture
/// law R (mixture_laws.hpp):
///   ln G = ln A + ln sigma_r + ln F(x) + n ln(mu_sigma sigma3 / sigma_r) + ln R(phi_a),
/// - "structure variable": x = e_m, R = xi (Eq. 16, phi_tilde given), free eta — the paper's;
/// - "matrix only":         x = e_m, R = 1 (Hardin's law on the matrix, no structure effect);
/// - "Reuss", "Mori-Tanaka" (= Hashin-Shtrikman lower bound), "self-consistent": x = e_m, R the
///   rigid-inclusion ratio with the matrix Poisson's ratio nu_m (no free parameter;
///   self-consistent only where every phi_a < 0.5);
/// - "equivalent void ratio": x = e* = e / (1 - (1 - b) psi_a), R = 1, free b in [0, 1]
///   (Thevanayagam's participation factor).
/// Free parameters: ln A and n always, alpha for the power law, and eta or b. Every model starts
/// from the closed form of the calibration (linear_start.hpp: ln G is linear in ln A, alpha, n
/// and eta once b is held at 0.5) and is solved like the calibration (least_squares.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/least_squares.hpp"
#include "gapstiff/calibration/linear_start.hpp"
#include "gapstiff/diagnostic.hpp"
#include "gapstiff/io/format.hpp"
#include "gapstiff/mixture_laws.hpp"
#include "gapstiff/structure.hpp"
#include "gapstiff/units.hpp"
#include "gapstiff/void_ratio_functions.hpp"

namespace gapstiff::calibration {

/// The void ratio F is a function of: the matrix's (Eq. 3), or Thevanayagam's equivalent
/// (inter-fine) void ratio with a free participation factor b.
enum class VoidRatioMeasure { matrix, equivalent };

/// One model of the comparison.
struct ModelSpec {
  VoidRatioFunction f;
  MixtureLaw law;
  VoidRatioMeasure void_ratio = VoidRatioMeasure::matrix;

  [[nodiscard]] bool operator==(const ModelSpec& o) const {
    return f == o.f && law == o.law && void_ratio == o.void_ratio;
  }
  /// Whether the model has a fourth free parameter: eta (structure variable) or b.
  [[nodiscard]] bool has_extra() const {
    return law == MixtureLaw::structure_variable || void_ratio == VoidRatioMeasure::equivalent;
  }
};

/// The mixture side of a model as the comparison table names it.
inline const char* mixture_label(const ModelSpec& m) noexcept {
  if (m.void_ratio == VoidRatioMeasure::equivalent) return "equivalent void ratio (b)";
  switch (m.law) {
    case MixtureLaw::structure_variable:
      return "structure variable xi (the paper)";
    case MixtureLaw::matrix_only:
      return "matrix only (xi = 1)";
    case MixtureLaw::reuss:
      return "Reuss (series bound)";
    case MixtureLaw::mori_tanaka:
      return "Mori-Tanaka = HS lower bound";
    case MixtureLaw::self_consistent:
      return "self-consistent";
    case MixtureLaw::voigt:
      return "Voigt (parallel bound)";
    case MixtureLaw::hashin_shtrikman_lower:
      return "Hashin-Shtrikman lower bound";
  }
  return "unknown";
}

struct CompareOptions {
  std::optional<double> phi_tilde{};  ///< needed by the structure variable
  double nu_m = 0.25;                 ///< matrix Poisson's ratio for Mori-Tanaka / self-consistent
  int max_iterations = 200;
};

struct ModelScore {
  ModelSpec spec;
  bool fitted = false;
  std::string note;                           ///< why not applicable, or the solver's message
  int k = 0;                                  ///< free parameters
  double A = 0, alpha = 0, n = 0, extra = 0;  ///< extra: eta or b (when free)
  double rmse_ln = 0, max_rel = 0, aic = 0, bic = 0;
  std::vector<double> predicted;  ///< per row, Pa
};

/// The parameter vector of a model: (ln A, alpha, n, extra), extra = eta or b.
using ModelTheta = std::array<double, 4>;

namespace detail {

/// One row's residual for a model: ln G - ln G_model(theta).
struct CompareResidual {
  ModelSpec spec;
  double e, psi_a, e_m, phi_a, log_stress, log_ratio, log_G, log_sigma_r, phi_tilde;

  /// The void ratio F takes for `extra`.
  template <class T>
  [[nodiscard]] T void_ratio(const T& extra) const {
    return spec.void_ratio == VoidRatioMeasure::equivalent
               ? equivalent_void_ratio_unchecked(T(e), T(psi_a), extra)
               : T(e_m);
  }
  /// ln R for `extra`: ln xi (Eq. 16, the core's kernel) for the structure variable, the law's
  /// fixed ratio otherwise.
  template <class T>
  [[nodiscard]] T log_mixture_ratio(const T& extra) const {
    return spec.law == MixtureLaw::structure_variable
               ? log_structure_variable_unchecked(T(phi_a), extra, T(phi_tilde))
               : T(log_ratio);
  }

  template <class T>
  bool operator()(const T* theta, T* r) const {
    using std::log;
    const T x = void_ratio(theta[3]);
    if (!(x > T(0.0)) || !(x < T(void_ratio_limit(spec.f)))) return false;
    const T F = void_ratio_function_unchecked(spec.f, x, theta[1]);
    r[0] = T(log_G) - (theta[0] + T(log_sigma_r) + log(F) + theta[2] * T(log_stress) +
                       log_mixture_ratio(theta[3]));
    return true;
  }
};

/// The rows' residuals for a model, or the reason it does not apply to them.
inline std::vector<CompareResidual> compare_residuals(const Dataset& data, const ModelSpec& spec,
                                                      const CompareOptions& o, std::string& note) {
  const double sigma_r = units::reference_stress;
  std::vector<CompareResidual> rows;
  for (const Measurement& m : data.rows) {
    CompareResidual r{spec,
                      m.e,
                      m.psi_a,
                      m.e_m(),
                      m.phi_a(),
                      std::log(m.mu_sigma * m.sigma3 / sigma_r),
                      0.0,
                      std::log(m.G),
                      std::log(sigma_r),
                      o.phi_tilde.value_or(1.0)};
    const double limit = void_ratio_limit(spec.f);
    if (!(r.e_m < limit)) {
      note = "e_m = " + Diagnostic::format_number(r.e_m) + " beyond the function's range (e < " +
             Diagnostic::format_number(limit) + ", line " + std::to_string(m.line) + ")";
      return {};
    }
    if (spec.law == MixtureLaw::self_consistent && !(r.phi_a < self_consistent_rigid_limit)) {
      note = "phi_a = " + Diagnostic::format_number(r.phi_a) +
             " >= 0.5, where the self-consistent estimate diverges";
      return {};
    }
    if (spec.law == MixtureLaw::structure_variable && !(r.phi_a < *o.phi_tilde)) {
      note = "phi_a >= phi_tilde on line " + std::to_string(m.line);
      return {};
    }
    if (spec.law != MixtureLaw::structure_variable) {
      r.log_ratio = std::log(mixture_law_ratio(spec.law, r.phi_a, o.nu_m));
    }
    rows.push_back(r);
  }
  return rows;
}

/// The box of a model's parameters: ln A free, alpha in [0, 20], n in [0, 1], eta in [0, 20],
/// b in [0, 1].
inline Box<4> compare_box(const ModelSpec& spec) {
  const double inf = std::numeric_limits<double>::infinity();
  return Box<4>{{-inf, 0.0, 0.0, 0.0},
                {inf, 20.0, 1.0, spec.void_ratio == VoidRatioMeasure::equivalent ? 1.0 : 20.0}};
}

/// The closed-form start (linear_start.hpp) of a model: with b held at 0.5, ln G - ln sigma_r
/// minus the fixed parts (ln F of a fixed function, ln R of a fixed law) is linear in the free
/// ones among ln A, alpha, n and eta. Returns false where the design cannot identify them.
inline bool compare_start(const std::vector<CompareResidual>& rows, const ModelSpec& spec,
                          const std::array<bool, 4>& free, ModelTheta& theta) {
  std::vector<LinearRow> lin;
  lin.reserve(rows.size());
  for (const CompareResidual& r : rows) {
    const double x = r.void_ratio(theta[3]);
    LinearRow l{};
    l.x[0] = 1.0;
    l.x[1] = -std::log(x);
    l.x[2] = r.log_stress;
    l.x[3] = spec.law == MixtureLaw::structure_variable ? -std::log1p(-r.phi_a / r.phi_tilde) : 0.0;
    l.y =
        r.log_G - r.log_sigma_r - (spec.law == MixtureLaw::structure_variable ? 0.0 : r.log_ratio);
    if (!free[1]) l.y -= std::log(void_ratio_function_unchecked(spec.f, x, 0.0));
    lin.push_back(l);
  }
  Theta t{theta[0], theta[1], theta[2], theta[3], 1.0};
  Mask linear{free[0], free[1], free[2], free[3] && spec.law == MixtureLaw::structure_variable,
              false};
  const LinearSolution s = linear_least_squares(lin, t, linear);
  int asked = 0;
  for (const bool b : linear) asked += b ? 1 : 0;
  if (s.rank < asked) return false;
  const Box<4> box = compare_box(spec);
  for (std::size_t k = 0; k < 4; ++k) {
    theta[k] = free[k] ? std::min(std::max(s.theta[k], box.lower[k]), box.upper[k]) : theta[k];
  }
  return true;
}

}  // namespace detail

/// Every applicable combination of the four void-ratio functions and six mixture models.
inline std::vector<ModelSpec> all_models() {
  std::vector<ModelSpec> out;
  for (VoidRatioFunction f :
       {VoidRatioFunction::power_law, VoidRatioFunction::hardin_richart_round,
        VoidRatioFunction::hardin_richart_angular, VoidRatioFunction::hardin_1978}) {
    for (const MixtureLaw law :
         {MixtureLaw::structure_variable, MixtureLaw::matrix_only, MixtureLaw::reuss,
          MixtureLaw::mori_tanaka, MixtureLaw::self_consistent}) {
      out.push_back(ModelSpec{f, law, VoidRatioMeasure::matrix});
    }
    out.push_back(ModelSpec{f, MixtureLaw::matrix_only, VoidRatioMeasure::equivalent});
  }
  return out;
}

/// Fits one model to the data. Never throws for a model that does not apply: the score says why.
inline ModelScore fit_model(const Dataset& data, const ModelSpec& spec, const CompareOptions& o) {
  ModelScore s;
  s.spec = spec;
  const bool alpha_free = has_alpha(spec.f);
  if (spec.law == MixtureLaw::structure_variable && !o.phi_tilde) {
    s.note = "needs phi_tilde (--fix phi_tilde=, --preset or an e_min_a column)";
    return s;
  }
  const std::vector<detail::CompareResidual> rows =
      detail::compare_residuals(data, spec, o, s.note);
  if (rows.empty()) return s;
  s.k = 2 + (alpha_free ? 1 : 0) + (spec.has_extra() ? 1 : 0);
  if (rows.size() <= static_cast<std::size_t>(s.k)) {
    s.note = "fewer rows than free parameters";
    return s;
  }
  const std::array<bool, 4> free{true, alpha_free, true, spec.has_extra()};
  ModelTheta theta{0.0, alpha_free ? 1.0 : 0.0, 0.5,
                   spec.void_ratio == VoidRatioMeasure::equivalent ? 0.5 : 1.0};
  if (!detail::compare_start(rows, spec, free, theta)) {
    s.note = "not identifiable from these data (one void ratio or one stress level)";
    return s;
  }
  const SolveReport solved = solve_least_squares<4>(rows, theta, free, detail::compare_box(spec),
                                                    LossKind::none, 0.1, o.max_iterations);
  if (!solved.converged) {
    s.note = "did not converge: " + solved.termination;
    return s;
  }
  double rss = 0.0;
  for (const detail::CompareResidual& row : rows) {
    double r = 0.0;
    row(theta.data(), &r);
    rss += r * r;
    const double g = std::exp(row.log_G - r);
    s.predicted.push_back(g);
    s.max_rel = std::max(s.max_rel, std::abs(std::exp(row.log_G) / g - 1.0));
  }
  const auto N = static_cast<double>(rows.size());
  s.rmse_ln = std::sqrt(rss / N);
  // Gaussian log-likelihood with the residual variance estimated: k + 1 parameters.
  const double fit_term = N * std::log(std::max(rss / N, std::numeric_limits<double>::min()));
  s.aic = fit_term + 2.0 * (s.k + 1);
  s.bic = fit_term + (s.k + 1) * std::log(N);
  s.A = std::exp(theta[0]);
  s.alpha = theta[1];
  s.n = theta[2];
  s.extra = theta[3];
  s.fitted = true;
  return s;
}

/// Fits every model and sorts the fitted ones by AIC (best first), the others last.
inline std::vector<ModelScore> compare_models(const Dataset& data, const CompareOptions& o) {
  std::vector<ModelScore> out;
  for (const ModelSpec& spec : all_models()) out.push_back(fit_model(data, spec, o));
  std::stable_sort(out.begin(), out.end(), [](const ModelScore& a, const ModelScore& b) {
    if (a.fitted != b.fitted) return a.fitted;
    return a.fitted && a.aic < b.aic;
  });
  return out;
}

}  // namespace gapstiff::calibration
