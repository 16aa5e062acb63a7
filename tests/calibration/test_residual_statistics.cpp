// The residual statistics of a fit (residual variance, degrees of freedom, leverages, studentized
// residuals, line numbers) against an independent computation in the test: ln G of the core at
// the fitted constants, its Jacobian by central differences, each stage's hat matrix by an
// singular value decomposition.
#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "gapstiff/calibration/calibration.hpp"

// After the Ceres headers: glog defines its own CHECK, which Catch's must replace here.
#include <catch2/catch.hpp>

namespace cal = gapstiff::calibration;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

double log_G(const std::array<double, 5>& values, const cal::Measurement& m, double sigma_r) {
  const gapstiff::Parameters<double> p = cal::parameters_of_values(values, sigma_r);
  const gapstiff::Mixture mix{m.psi_a, m.rho_f, m.rho_a, {}};
  return std::log(
      gapstiff::shear_modulus(p, mix, gapstiff::State<double>(m.e, m.sigma3, m.mu_sigma)));
}

// The diagonal of J (J'J)^-1 J' over `rows` (indices into d.rows) and the constants `free`,
// J = d ln G / d theta by central differences (theta: ln A for A).
std::vector<double> hat_diagonal(const cal::Dataset& d, const cal::FitResult& r,
                                 const std::vector<std::size_t>& rows,
                                 const std::vector<int>& free) {
  std::array<double, 5> theta{};
  for (int k = 0; k < 5; ++k) theta[k] = cal::to_theta(k, r.parameters[k].value);
  auto values = [](std::array<double, 5> t) {
    for (int k = 0; k < 5; ++k) t[k] = cal::from_theta(k, t[k]);
    return t;
  };
  Eigen::MatrixXd J(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(free.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < free.size(); ++j) {
      const double step = 1e-6 * std::max(1.0, std::abs(theta[free[j]]));
      auto up = theta;
      auto down = theta;
      up[free[j]] += step;
      down[free[j]] -= step;
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          (log_G(values(up), d.rows[rows[i]], r.sigma_r) -
           log_G(values(down), d.rows[rows[i]], r.sigma_r)) /
          (2.0 * step);
    }
  }
  // H = J (J'J)^-1 J' = U U' with U J's left singular vectors.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU);
  const Eigen::MatrixXd U = svd.matrixU();
  std::vector<double> h(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    h[i] = U.row(static_cast<Eigen::Index>(i)).squaredNorm();
  return h;
}

void check_against_independent(const cal::Dataset& d, const cal::FitResult& r) {
  REQUIRE(r.converged);
  REQUIRE(r.rows.size() == d.rows.size());
  std::array<double, 5> v{};
  for (int k = 0; k < 5; ++k) v[k] = r.parameters[k].value;
  double rss = 0.0;
  std::vector<double> res(d.rows.size());
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    res[i] = std::log(d.rows[i].G) - log_G(v, d.rows[i], r.sigma_r);
    rss += res[i] * res[i];
  }
  // p: every constant any stage estimated (here all five: phi_tilde fitted).
  std::vector<bool> estimated(5, false);
  for (const auto& s : r.stages) {
    for (int k : s.free) estimated[static_cast<std::size_t>(k)] = true;
  }
  int p = 0;
  for (bool b : estimated) p += b ? 1 : 0;
  const int dof = static_cast<int>(d.rows.size()) - p;
  CHECK(r.residual_dof == dof);
  const double s2 = rss / dof;
  CHECK_THAT(r.residual_variance, WithinRel(s2, 1e-9));

  std::vector<double> h(d.rows.size(), -1.0);
  for (const auto& s : r.stages) {
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      const bool matrix = d.rows[i].psi_a == 0.0;
      if (s.name == "joint" || (s.name == "matrix") == matrix) rows.push_back(i);
    }
    const std::vector<double> hs = hat_diagonal(d, r, rows, s.free);
    for (std::size_t j = 0; j < rows.size(); ++j) h[rows[j]] = hs[j];
  }
  double trace = 0.0;
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    INFO("row " << i);
    REQUIRE(h[i] >= 0.0);
    CHECK_THAT(r.rows[i].leverage, WithinAbs(h[i], 1e-6));
    CHECK_THAT(r.rows[i].studentized, WithinRel(res[i] / std::sqrt(s2 * (1.0 - h[i])), 1e-5));
    CHECK(r.rows[i].line == d.rows[i].line);
    trace += r.rows[i].leverage;
  }
  // The trace of each hat matrix is its stage's number of free constants.
  CHECK_THAT(trace, WithinRel(static_cast<double>(p), 1e-6));
}

}  // namespace

TEST_CASE("residual variance, dof, leverages and studentized residuals: two-stage and joint",
          "[fit][residuals]") {
  const cal::Dataset d =
      cal::synthesize(gapstiff::presets::gonzalez_hurtado_newson,
                      cal::paper_design(gapstiff::presets::gonzalez_hurtado_newson.key), 0.03, 7);
  for (cal::Stage stage : {cal::Stage::two_stage, cal::Stage::joint}) {
    INFO(cal::to_string(stage));
    cal::FitOptions o;
    o.stage = stage;
    o.fit_phi_tilde = true;
    check_against_independent(d, cal::calibrate(d, o));
  }
}

TEST_CASE("studentized residuals keep the row's line and single out a gross outlier",
          "[fit][residuals]") {
  const std::string path = std::string(GAPSTIFF_EXAMPLES_DATA) + "/ruan-et-al.csv";
  cal::Dataset d = cal::read_csv(path);
  // The line of the first data row, counted here: after the comments and the header.
  std::ifstream in(path);
  std::string text;
  std::size_t first = 0;
  for (std::size_t n = 1; std::getline(in, text); ++n) {
    if (!text.empty() && text[0] != '#' && text.rfind("group,", 0) != 0) {
      first = n;
      break;
    }
  }
  REQUIRE(!d.rows.empty());
  CHECK(d.rows.front().line == first);
  const std::size_t bad = d.rows.size() / 2;
  d.rows[bad].G *= 1.5;
  const cal::FitResult r = cal::calibrate(d);
  check_against_independent(d, r);
  std::size_t worst = 0;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    if (std::abs(r.rows[i].studentized) > std::abs(r.rows[worst].studentized)) worst = i;
  }
  CHECK(r.rows[worst].line == first + bad);
  CHECK(r.rows[worst].studentized > 3.0);
}
