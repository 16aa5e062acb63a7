/// @file
/// The paper's model beside the models a user would pick instead, each fitted to the same data
/// with the same residual (ln G measured - ln G model) and scored by RMSE, max relative error,
/// AIC and BIC (so that more parameters are not rewarded blindly).
///
/// A model is a void-ratio function F (void_ratio_functions.hpp) combined with a mixture law:
///   ln G = ln A + ln sigma_r + ln F(x) + n ln(mu_sigma sigma3 / sigma_r) + ln R(phi_a),
/// - "structure variable": x = e_m, R = xi (Eq. 16, phi_tilde given), free eta — the paper's;
/// - "matrix only":         x = e_m, R = 1 (Hardin's law on the matrix, no structure effect);
/// - "Reuss", "Mori-Tanaka" (= Hashin-Shtrikman lower bound), "self-consistent": x = e_m, R the
///   rigid-inclusion ratio of mixture_laws.hpp with the matrix Poisson's ratio nu_m (no free
///   parameter; self-consistent only where every phi_a < 0.5);
/// - "equivalent void ratio": x = e* = e / (1 - (1 - b) psi_a), R = 1, free b in [0, 1]
///   (Thevanayagam's participation factor).
/// Free parameters: ln A and n always, alpha for the power law, and eta or b.
#pragma once

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/mixture_laws.hpp"
#include "gapstiff/structure.hpp"
#include "gapstiff/void_ratio_functions.hpp"

namespace gapstiff::calibration {

enum class MixtureModel {
  structure_variable,
  matrix_only,
  reuss,
  mori_tanaka,
  self_consistent,
  equivalent_void_ratio
};

inline const char* to_string(MixtureModel m) noexcept {
  switch (m) {
    case MixtureModel::structure_variable:
      return "structure variable xi (the paper)";
    case MixtureModel::matrix_only:
      return "matrix only (xi = 1)";
    case MixtureModel::reuss:
      return "Reuss (series bound)";
    case MixtureModel::mori_tanaka:
      return "Mori-Tanaka = HS lower bound";
    case MixtureModel::self_consistent:
      return "self-consistent";
    case MixtureModel::equivalent_void_ratio:
      return "equivalent void ratio (b)";
  }
  return "unknown";
}

struct ModelSpec {
  VoidRatioFunction f;
  MixtureModel mixture;
};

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

namespace detail {

/// One row's residual for a model: theta = {ln A, alpha, n, extra}.
struct CompareResidual {
  VoidRatioFunction f;
  MixtureModel mixture;
  double e, psi_a, e_m, phi_a, log_stress, log_ratio, log_G, log_sigma_r, phi_tilde;

  template <class T>
  bool operator()(const T* theta, T* r) const {
    using std::log;
    T x = T(e_m);
    T log_R = T(log_ratio);
    if (mixture == MixtureModel::equivalent_void_ratio) {
      x = equivalent_void_ratio_unchecked(T(e), T(psi_a), theta[3]);
    } else if (mixture == MixtureModel::structure_variable) {
      log_R = -theta[3] * log(T(1.0 - phi_a / phi_tilde));
    }
    if (!(x > T(0.0)) || !(x < T(void_ratio_limit(f)))) return false;
    const T F = void_ratio_function_unchecked(f, x, theta[1]);
    r[0] = T(log_G) - (theta[0] + T(log_sigma_r) + log(F) + theta[2] * T(log_stress) + log_R);
    return true;
  }
};

}  // namespace detail

/// Every applicable combination of the four void-ratio functions and six mixture laws.
inline std::vector<ModelSpec> all_models() {
  std::vector<ModelSpec> out;
  for (VoidRatioFunction f :
       {VoidRatioFunction::power_law, VoidRatioFunction::hardin_richart_round,
        VoidRatioFunction::hardin_richart_angular, VoidRatioFunction::hardin_1978}) {
    for (MixtureModel m : {MixtureModel::structure_variable, MixtureModel::matrix_only,
                           MixtureModel::reuss, MixtureModel::mori_tanaka,
                           MixtureModel::self_consistent, MixtureModel::equivalent_void_ratio}) {
      out.push_back(ModelSpec{f, m});
    }
  }
  return out;
}

/// Fits one model to the data. Never throws for a model that does not apply: the score says why.
inline ModelScore fit_model(const Dataset& data, const ModelSpec& spec, const CompareOptions& o) {
  ModelScore s;
  s.spec = spec;
  const double sigma_r = units::reference_stress;
  const bool has_alpha = gapstiff::has_alpha(spec.f);
  const bool has_extra = spec.mixture == MixtureModel::structure_variable ||
                         spec.mixture == MixtureModel::equivalent_void_ratio;
  if (spec.mixture == MixtureModel::structure_variable && !o.phi_tilde) {
    s.note = "needs phi_tilde (--fix phi_tilde=, --preset or an e_min_a column)";
    return s;
  }
  std::vector<detail::CompareResidual> rows;
  for (const Measurement& m : data.rows) {
    detail::CompareResidual r{spec.f,
                              spec.mixture,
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
      s.note = "e_m = " + Diagnostic::format_number(r.e_m) + " beyond the function's range (e < " +
               Diagnostic::format_number(limit) + ", line " + std::to_string(m.line) + ")";
      return s;
    }
    switch (spec.mixture) {
      case MixtureModel::reuss:
        r.log_ratio = std::log(mixture_law_ratio(MixtureLaw::reuss, r.phi_a, o.nu_m));
        break;
      case MixtureModel::mori_tanaka:
        r.log_ratio = std::log(mixture_law_ratio(MixtureLaw::mori_tanaka, r.phi_a, o.nu_m));
        break;
      case MixtureModel::self_consistent:
        if (!(r.phi_a < self_consistent_rigid_limit)) {
          s.note = "phi_a = " + Diagnostic::format_number(r.phi_a) +
                   " >= 0.5, where the self-consistent estimate diverges";
          return s;
        }
        r.log_ratio = std::log(mixture_law_ratio(MixtureLaw::self_consistent, r.phi_a, o.nu_m));
        break;
      case MixtureModel::structure_variable:
        if (!(r.phi_a < *o.phi_tilde)) {
          s.note = "phi_a >= phi_tilde on line " + std::to_string(m.line);
          return s;
        }
        break;
      default:
        break;
    }
    rows.push_back(r);
  }
  s.k = 2 + (has_alpha ? 1 : 0) + (has_extra ? 1 : 0);
  if (rows.size() <= static_cast<std::size_t>(s.k)) {
    s.note = "fewer rows than free parameters";
    return s;
  }
  // Closed-form start: with the extra parameter at a middle value, ln G is linear in
  // (ln A, alpha, n) for the power law and in (ln A, n) for the fixed void-ratio functions.
  double theta[4] = {0.0, has_alpha ? 1.0 : 0.0, 0.5,
                     spec.mixture == MixtureModel::equivalent_void_ratio ? 0.5 : 1.0};
  {
    const int cols = has_alpha ? 3 : 2;
    Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), cols);
    Eigen::VectorXd y(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      const auto k = static_cast<Eigen::Index>(i);
      double x = r.e_m, log_R = r.log_ratio;
      if (spec.mixture == MixtureModel::equivalent_void_ratio) {
        x = equivalent_void_ratio_unchecked(r.e, r.psi_a, theta[3]);
      } else if (spec.mixture == MixtureModel::structure_variable) {
        log_R = -theta[3] * std::log(1.0 - r.phi_a / r.phi_tilde);
      }
      y(k) = r.log_G - r.log_sigma_r - log_R;
      X(k, 0) = 1.0;
      if (has_alpha) {
        X(k, 1) = -std::log(x);
        X(k, 2) = r.log_stress;
      } else {
        y(k) -= std::log(void_ratio_function_unchecked(spec.f, x, 0.0));
        X(k, 1) = r.log_stress;
      }
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
    if (qr.rank() < cols) {
      s.note = "not identifiable from these data (one void ratio or one stress level)";
      return s;
    }
    const Eigen::VectorXd b = qr.solve(y);
    theta[0] = b(0);
    if (has_alpha) {
      theta[1] = std::clamp(b(1), 0.0, 20.0);
      theta[2] = std::clamp(b(2), 0.0, 1.0);
    } else {
      theta[2] = std::clamp(b(1), 0.0, 1.0);
    }
  }
  ceres::Problem problem;
  for (const auto& r : rows) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<detail::CompareResidual, 1, 4>(
                                 new detail::CompareResidual(r)),
                             nullptr, theta);
  }
  std::vector<int> fixed;
  if (!has_alpha) fixed.push_back(1);
  if (!has_extra) fixed.push_back(3);
  if (!fixed.empty()) problem.SetManifold(theta, new ceres::SubsetManifold(4, fixed));
  problem.SetParameterLowerBound(theta, 1, 0.0);
  problem.SetParameterUpperBound(theta, 1, 20.0);
  problem.SetParameterLowerBound(theta, 2, 0.0);
  problem.SetParameterUpperBound(theta, 2, 1.0);
  problem.SetParameterLowerBound(theta, 3, 0.0);
  problem.SetParameterUpperBound(theta, 3,
                                 spec.mixture == MixtureModel::equivalent_void_ratio ? 1.0 : 20.0);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable() || summary.termination_type == ceres::NO_CONVERGENCE) {
    s.note = "did not converge: " + summary.message;
    return s;
  }
  // Scores.
  double rss = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    double r = 0.0;
    rows[i](theta, &r);
    rss += r * r;
    const double g = std::exp(rows[i].log_G - r);
    s.predicted.push_back(g);
    s.max_rel = std::max(s.max_rel, std::abs(std::exp(rows[i].log_G) / g - 1.0));
  }
  const double N = static_cast<double>(rows.size());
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

/// The comparison as a Markdown table.
inline std::string comparison_table(const std::vector<ModelScore>& scores) {
  std::string t =
      "| rank | void-ratio function | mixture law | k | RMSE ln G | max rel. error | AIC | BIC | "
      "dAIC | fitted constants |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const double best = scores.empty() || !scores.front().fitted ? 0.0 : scores.front().aic;
  char buf[512];
  int rank = 0;
  for (const ModelScore& s : scores) {
    if (!s.fitted) {
      std::snprintf(buf, sizeof buf,
                    "| - | %s | %s | - | - | - | - | - | - | not applicable: %s |\n",
                    to_string(s.spec.f), to_string(s.spec.mixture), s.note.c_str());
      t += buf;
      continue;
    }
    std::string constants = "A = " + Diagnostic::format_number(std::round(s.A * 100) / 100) +
                            ", n = " + Diagnostic::format_number(std::round(s.n * 1e4) / 1e4);
    if (has_alpha(s.spec.f)) {
      constants += ", alpha = " + Diagnostic::format_number(std::round(s.alpha * 1e3) / 1e3);
    }
    if (s.spec.mixture == MixtureModel::structure_variable) {
      constants += ", eta = " + Diagnostic::format_number(std::round(s.extra * 1e3) / 1e3);
    } else if (s.spec.mixture == MixtureModel::equivalent_void_ratio) {
      constants += ", b = " + Diagnostic::format_number(std::round(s.extra * 1e3) / 1e3);
    }
    std::snprintf(buf, sizeof buf,
                  "| %d | %s | %s | %d | %.4f | %.2f %% | %.1f | %.1f | %.1f | %s |\n", ++rank,
                  to_string(s.spec.f), to_string(s.spec.mixture), s.k, s.rmse_ln, 100.0 * s.max_rel,
                  s.aic, s.bic, s.aic - best, constants.c_str());
    t += buf;
  }
  return t;
}

/// A gnuplot script overlaying the best `count` models on the data: (a) measured against
/// predicted G with the 1:1 line, one symbol per model; (b) G against phi_a per stress level,
/// the data as points and each model's predictions at the data's own states joined per level.
inline std::string comparison_gnuplot_script(const Dataset& d,
                                             const std::vector<ModelScore>& scores,
                                             const std::string& output, const std::string& title,
                                             std::size_t count = 3) {
  using detail::g;
  std::vector<int> level_of;
  const std::vector<double> levels = detail::stress_levels(d, level_of);
  std::vector<const ModelScore*> best;
  for (const ModelScore& m : scores) {
    if (m.fitted && m.predicted.size() == d.rows.size() && best.size() < count) best.push_back(&m);
  }
  const char* colors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00"};
  std::string s = "# gapstiff-calibrate --compare: " + title + "\n";
  s += plot_format(output) == PlotFormat::svg ? "set terminal svg size 1280,560 dynamic enhanced "
                                                "font 'Helvetica,15' background rgb 'white'\n"
                                              : "set terminal pngcairo size 1920,840 enhanced font "
                                                "'Helvetica,21' background rgb 'white'\n";
  s += "set output " + detail::gp_quote(output) + "\nset encoding utf8\nset tics out nomirror\n";
  s += "set grid lc rgb '#dddddd'\nset key bottom right reverse Left box lc rgb '#bbbbbb' opaque "
       "font ',11'\n";
  // Data blocks: per row phi_a, G measured, level, then each model's prediction (MPa).
  s += "$rows << EOD\n";
  std::vector<std::size_t> order(d.rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // One line per stress level and group (e.g. a relative density), along phi_a; a blank line
  // breaks a line within a level's block, two blank lines start the next level's block.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (level_of[a] != level_of[b]) return level_of[a] < level_of[b];
    if (d.rows[a].group != d.rows[b].group) return d.rows[a].group < d.rows[b].group;
    return d.rows[a].phi_a() < d.rows[b].phi_a();
  });
  int previous_level = -1;
  const std::string* previous_group = nullptr;
  for (std::size_t i : order) {
    if (level_of[i] != previous_level && previous_level >= 0) {
      s += "\n\n";  // next gnuplot index
    } else if (previous_group != nullptr && *previous_group != d.rows[i].group) {
      s += "\n";  // same level, next group: break the line
    }
    previous_level = level_of[i];
    previous_group = &d.rows[i].group;
    s += g(d.rows[i].phi_a()) + " " + g(d.rows[i].G / 1e6);
    for (const ModelScore* m : best) s += " " + g(m->predicted[i] / 1e6);
    s += "\n";
  }
  s += "EOD\n";
  s += "set multiplot layout 1,2 title " + detail::gp_quote(title) + "\n";
  s += "set title '(a) Measured against predicted'\nset logscale xy\nset xlabel 'G predicted "
       "(MPa)'\n"
       "set ylabel 'G measured (MPa)'\nset size ratio -1\n";
  s += "plot x w l lc rgb '#444444' title '1:1'";
  for (std::size_t k = 0; k < best.size(); ++k) {
    const std::string label = std::to_string(k + 1) + ". " + to_string(best[k]->spec.f) + " + " +
                              to_string(best[k]->spec.mixture);
    s += ", $rows u " + std::to_string(3 + k) + ":2 w p pt " +
         std::to_string(7 + 2 * static_cast<int>(k)) + " ps 0.8 lc rgb '" + colors[k] + "' title " +
         detail::gp_quote(label);
  }
  s += "\nunset logscale\nset size noratio\n";
  s += "set key top left reverse Left box lc rgb '#bbbbbb' opaque font ',11'\n";
  s += "set title '(b) G against {/Symbol f}_a per stress level: data, and models at the data "
       "states'\n";
  s += "set xlabel 'coarse volume fraction {/Symbol f}_a'\nset ylabel 'G (MPa)'\n";
  s += "plot ";
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::string idx = " index " + std::to_string(l);
    if (l > 0) s += ", ";
    s += "$rows" + idx + " u 1:2 w p pt 7 ps 0.9 lc rgb '#000000' title " +
         detail::gp_quote(g(levels[l] / 1e3, 3) + " kPa data");
    for (std::size_t k = 0; k < best.size(); ++k) {
      s += ", $rows" + idx + " u 1:" + std::to_string(3 + k) + " w l lw 2 dt " +
           std::to_string(1 + k) + " lc rgb '" + colors[k] + "' " +
           (l == 0 ? "title " + detail::gp_quote(std::to_string(k + 1) + ".") : "notitle");
    }
  }
  s += "\nunset multiplot\nunset output\n";
  return s;
}

}  // namespace gapstiff::calibration
