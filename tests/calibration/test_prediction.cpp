// G with its uncertainty (prediction.hpp): the delta-method confidence interval against a
// Monte-Carlo interval drawn from the fit's covariance, the prediction interval's coverage of a
// fresh noisy measurement over seeded synthetic data sets, arrays against scalars; the confidence
// band of the calibration picture's curves.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/calibration/calibration.hpp"
#include "gapstiff/calibration/plot.hpp"
#include "gapstiff/calibration/prediction.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

namespace cal = gapstiff::calibration;
using Catch::Matchers::WithinRel;

namespace {

const gapstiff::Preset& preset = gapstiff::presets::ruan_et_al;

cal::FitResult fit_of(std::uint64_t seed, bool fit_phi_tilde, double noise = 0.03) {
  cal::FitOptions o;
  o.fit_phi_tilde = fit_phi_tilde;
  const cal::FitResult r =
      cal::calibrate(cal::synthesize(preset, cal::paper_design(preset.key), noise, seed), o);
  REQUIRE(r.converged);
  return r;
}

const gapstiff::Mixture mixture{0.4, preset.rho_f, preset.rho_a, {}};
const gapstiff::State<double> state(0.62, 150e3);

}  // namespace

namespace {

/// The 2.5 and 97.5 % quantiles of G over 10^5 draws of theta ~ N(theta_hat, V), by the
/// eigenvectors of V (semi-definite: zero rows where not estimated), widened by t/z so that the
/// quantiles of ln G are the t interval's ends where ln G is linear in theta: of the model's G
/// (`linearised` false), or of the first-order expansion exp(ln G + g' d theta) with the
/// sensitivity g written out here (Eqs. 10-17).
std::pair<double, double> monte_carlo_interval(const cal::FitResult& r, bool linearised) {
  const cal::FitUncertainty u = cal::uncertainty_of(r);
  std::array<double, 5> theta{};
  for (int k = 0; k < 5; ++k) theta[k] = cal::to_theta(k, r.parameters[k].value);
  const gapstiff::Parameters<double> p = u.constants;
  const double e_m =
      gapstiff::matrix_void_ratio(state.e, mixture.psi_a, mixture.rho_f, mixture.rho_a);
  const double phi =
      gapstiff::coarse_volume_fraction(state.e, mixture.psi_a, mixture.rho_f, mixture.rho_a);
  const std::array<double, 5> g{1.0, -std::log(e_m), std::log(state.sigma3 / p.sigma_r),
                                std::log(p.phi_tilde / (p.phi_tilde - phi)),
                                -p.eta * phi / (p.phi_tilde * (p.phi_tilde - phi))};
  const double ln_G = std::log(gapstiff::shear_modulus(p, mixture, state));
  const Eigen::SelfAdjointEigenSolver<cal::ThetaMatrix> eig(r.covariance);
  const cal::ThetaMatrix L =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  const double z975 = 1.959963984540054;
  const double widen = u.t_quantile() / z975;
  cal::PortableNormal normal(20261217);
  const int draws = 100000;
  std::vector<double> G(draws);
  for (int i = 0; i < draws; ++i) {
    Eigen::Matrix<double, 5, 1> z;
    for (int k = 0; k < 5; ++k) z(k) = normal();
    const Eigen::Matrix<double, 5, 1> dt = widen * (L * z);
    std::array<double, 5> v{};
    double first_order = ln_G;
    for (int k = 0; k < 5; ++k) {
      v[k] = cal::from_theta(k, theta[k] + dt(k));
      first_order += g[k] * dt(k);
    }
    G[i] = linearised
               ? std::exp(first_order)
               : gapstiff::shear_modulus(cal::parameters_of_values(v, r.sigma_r), mixture, state);
  }
  std::sort(G.begin(), G.end());
  return {G[static_cast<std::size_t>(0.025 * draws)], G[static_cast<std::size_t>(0.975 * draws)]};
}

/// The distance of each end of the Monte-Carlo interval from the delta method's, as a fraction
/// of the delta method's width: (lower, upper).
std::pair<double, double> distance(const cal::FitResult& r, bool linearised) {
  const auto d = cal::shear_modulus_interval(cal::uncertainty_of(r), mixture, state);
  const auto [lo, hi] = monte_carlo_interval(r, linearised);
  const double width = d.confidence_upper - d.confidence_lower;
  REQUIRE(width > 0.0);
  return {std::abs(lo - d.confidence_lower) / width, std::abs(hi - d.confidence_upper) / width};
}

}  // namespace

TEST_CASE("the delta-method interval equals a Monte-Carlo interval from the covariance",
          "[prediction][monte-carlo]") {
  // Within 2 % of the width (Monte-Carlo noise of an end: ~0.2 %). Measured: phi_tilde given,
  // 3 % noise: 0.1 %; phi_tilde fitted on data with 1 % noise (its standard error 0.003):
  // 0.8 / 0.9 %.
  for (const auto& [noise, fit_pt] : {std::pair<double, bool>{0.03, false}, {0.01, true}}) {
    INFO("noise " << noise << ", phi_tilde fitted: " << fit_pt);
    const auto [lower, upper] = distance(fit_of(11, fit_pt, noise), false);
    INFO("lower end " << 100 * lower << " %, upper end " << 100 * upper << " % of the width");
    CHECK(lower < 0.02);
    CHECK(upper < 0.02);
  }
}

TEST_CASE("with phi_tilde loosely determined, the delta method is the first-order expansion",
          "[prediction][monte-carlo]") {
  // phi_tilde fitted on data with 3 % noise (its standard error 0.009): ln xi is curved in
  // phi_tilde over that range, and the model's Monte-Carlo interval sits 2.3 / 2.4 % of the
  // width below the linearised one; the first-order expansion's Monte-Carlo interval equals
  // the delta method's (0.1 %), so the difference is the model's curvature: 3 % there.
  const cal::FitResult r = fit_of(11, true);
  const auto [lin_lower, lin_upper] = distance(r, true);
  INFO("first order: " << 100 * lin_lower << " / " << 100 * lin_upper << " % of the width");
  CHECK(lin_lower < 0.02);
  CHECK(lin_upper < 0.02);
  const auto [lower, upper] = distance(r, false);
  INFO("model: " << 100 * lower << " / " << 100 * upper << " % of the width");
  CHECK(lower < 0.03);
  CHECK(upper < 0.03);
}

TEST_CASE("the 95 % prediction interval covers a fresh measurement in 92-98 % of 200 data sets",
          "[prediction][coverage]") {
  cal::PortableNormal fresh(777);
  const std::vector<cal::DesignPoint> design = cal::paper_design(preset.key);
  const double G_true = gapstiff::shear_modulus(preset.parameters, mixture, state);
  int covered = 0;
  int confidence_covered = 0;
  const int sets = 200;
  for (int s = 0; s < sets; ++s) {
    const cal::FitResult r = fit_of(1000 + static_cast<std::uint64_t>(s), false);
    const auto iv = cal::shear_modulus_interval(cal::uncertainty_of(r), mixture, state);
    const double measured = G_true * std::exp(0.03 * fresh());
    covered += iv.prediction_lower <= measured && measured <= iv.prediction_upper ? 1 : 0;
    confidence_covered += iv.confidence_lower <= G_true && G_true <= iv.confidence_upper ? 1 : 0;
  }
  const double rate = static_cast<double>(covered) / sets;
  INFO("prediction coverage " << rate << ", confidence coverage of the true G "
                              << static_cast<double>(confidence_covered) / sets);
  CHECK(rate >= 0.92);
  CHECK(rate <= 0.98);
}

TEST_CASE("intervals over an array of states equal those of each state alone", "[prediction]") {
  const cal::FitUncertainty u = cal::uncertainty_of(fit_of(5, true));
  Eigen::ArrayXd e(3), s3(3), mu(3);
  e << 0.55, 0.62, 0.75;
  s3 << 50e3, 150e3, 400e3;
  mu << 1.0, 1.1, 0.9;
  const auto a =
      cal::shear_modulus_interval(u, mixture, gapstiff::State<Eigen::ArrayXd>(e, s3, mu));
  for (int i = 0; i < 3; ++i) {
    const auto one =
        cal::shear_modulus_interval(u, mixture, gapstiff::State<double>(e(i), s3(i), mu(i)));
    CHECK_THAT(a.G(i), WithinRel(one.G, 1e-14));  // Eigen's vectorized log and exp
    CHECK_THAT(a.confidence_lower(i), WithinRel(one.confidence_lower, 1e-14));
    CHECK_THAT(a.prediction_upper(i), WithinRel(one.prediction_upper, 1e-14));
  }
  cal::FitUncertainty none = u;
  none.dof = 0.0;
  CHECK_THROWS_AS(cal::shear_modulus_interval(none, mixture, state), gapstiff::input_error);
}

TEST_CASE("panel (b)'s curves are drawn inside their 95 % confidence band", "[prediction][plot]") {
  const cal::Dataset d = cal::synthesize(preset, cal::paper_design(preset.key), 0.03, 11);
  const cal::FitResult r = cal::calibrate(d);
  REQUIRE(r.converged);
  const cal::FitUncertainty u = cal::uncertainty_of(r);
  const cal::PlotLayout L = cal::plot_layout(d, r);
  REQUIRE(L.structure);
  const std::string script = cal::gnuplot_script(d, r, "fit.svg", "t");
  CHECK_THAT(script, Catch::Matchers::Contains("u 1:3:4 w filledcurves"));
  for (std::size_t level = 0; level < L.levels.size(); ++level) {
    // The curve's data lines in the script: phi_a, G, lower and upper end of the band (MPa).
    const std::string head = "$C" + std::to_string(level) + " << EOD\n";
    const auto begin = script.find(head);
    REQUIRE(begin != std::string::npos);
    std::istringstream block(script.substr(
        begin + head.size(), script.find("EOD\n", begin + head.size()) - (begin + head.size())));
    int lines = 0;
    for (std::string line; std::getline(block, line); ++lines) {
      std::istringstream in(line);
      double phi = 0, G = 0, lower = 0, upper = 0;
      in >> phi >> G >> lower >> upper;
      REQUIRE(in);
      INFO("level " << level << " line " << lines << ": " << line);
      CHECK((lower < G && G < upper));
      if (lines % 50 != 0) continue;
      // At a few points: prediction.hpp's interval at a soil of e_m = e_ref and this phi_a,
      // built here from Eq. (2) with unequal densities (the band depends on e_m and phi_a only).
      const double e_m = L.e_ref;
      const double e = e_m * (1 - phi) / (1 + phi * e_m);
      const double rho_f = 2650, rho_a = 2710;
      const double solids_a = phi * (1 + e);  // the aggregates' share of the solid volume
      const gapstiff::Mixture m{
          solids_a * rho_a / (solids_a * rho_a + (1 - solids_a) * rho_f), rho_f, rho_a, {}};
      REQUIRE_THAT(gapstiff::matrix_void_ratio(e, m.psi_a, rho_f, rho_a), WithinRel(e_m, 1e-12));
      const auto at =
          cal::shear_modulus_interval(u, m, gapstiff::State<double>(e, L.levels[level]));
      CHECK_THAT(G, WithinRel(at.G / 1e6, 1e-7));  // 8 significant digits in the script
      CHECK_THAT(lower, WithinRel(at.confidence_lower / 1e6, 1e-7));
      CHECK_THAT(upper, WithinRel(at.confidence_upper / 1e6, 1e-7));
    }
    CHECK(lines == 201);
  }
}
