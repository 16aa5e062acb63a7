/// @file
/// Which free constants a stage's rows cannot identify, and why: first the design (one matrix
/// void ratio leaves alpha free to trade with A, one stress leaves n, one coarse fraction leaves
/// phi_tilde), then the rank of the Jacobian of the residuals at the start (columns scaled to
/// unit length, taken greedily in the order ln A, n, eta, alpha, phi_tilde; a column within 1e-7
/// of the span of those kept is dependent). The fit holds what is found at its given or preset
/// value and says so.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "gapstiff/calibration/dataset.hpp"
#include "gapstiff/calibration/parameter_vector.hpp"
#include "gapstiff/calibration/residual.hpp"
#include "gapstiff/io/format.hpp"

namespace gapstiff::calibration {

/// A constant the data cannot identify, and why (a phrase that ends the sentence of a note).
struct Unidentifiable {
  int index;
  std::string why;
};

/// The number of distinct values, two being the same within the relative tolerance.
inline std::size_t distinct_count(std::vector<double> v, double rel_tol = 1e-9) {
  std::sort(v.begin(), v.end());
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i == 0 || std::abs(v[i] - v[i - 1]) > rel_tol * std::max(std::abs(v[i]), 1e-300)) ++n;
  }
  return n;
}

/// " among the N rows of the STAGE fit".
inline std::string among_rows(std::size_t rows, const std::string& stage) {
  return " among the " + std::to_string(rows) + " rows of the " + stage + " fit";
}

/// The free constants the design of `rows` cannot identify: alpha with one matrix void ratio,
/// n with one matrix stress, phi_tilde with fewer than two coarse fractions.
inline std::vector<Unidentifiable> unidentifiable_by_design(const std::vector<Measurement>& rows,
                                                            const Mask& free,
                                                            const std::string& stage) {
  std::vector<double> em;
  std::vector<double> st;
  std::vector<double> ph;
  for (const auto& m : rows) {
    em.push_back(m.e_m());
    st.push_back(m.mu_sigma * m.sigma3);
    if (m.phi_a() > 0.0) ph.push_back(m.phi_a());
  }
  const std::string where = among_rows(rows.size(), stage);
  std::vector<Unidentifiable> out;
  if (free[alpha_index] && distinct_count(em) < 2) {
    out.push_back({alpha_index, "only one matrix void ratio e_m = " +
                                    io::format_significant(em.front(), 4) + where});
  }
  if (free[n_index] && distinct_count(st) < 2) {
    out.push_back({n_index, "only one confining stress " +
                                io::format_significant(st.front() / 1e3, 4) + " kPa" + where});
  }
  if (free[phi_tilde_index] && distinct_count(ph) < 2) {
    out.push_back({phi_tilde_index, ph.empty()
                                        ? "no mixture rows" + where
                                        : "only one coarse fraction phi_a = " +
                                              io::format_significant(ph.front(), 4) + where});
  }
  return out;
}

/// The free constants whose column of the Jacobian at `theta` depends on those kept before it
/// (see the file comment). A column that is not finite (phi_a >= phi_tilde at theta) is left
/// for the solver to report.
inline std::vector<Unidentifiable> unidentifiable_by_rank(const std::vector<Measurement>& rows,
                                                          const Mask& free, const Theta& theta,
                                                          const std::string& stage,
                                                          double sigma_r) {
  const std::string where = among_rows(rows.size(), stage);
  const Eigen::MatrixXd J = residual_jacobian(rows, theta, sigma_r);
  std::vector<Eigen::VectorXd> basis;
  std::vector<int> kept;
  std::vector<Unidentifiable> out;
  for (const int k :
       {int{ln_A}, int{n_index}, int{eta_index}, int{alpha_index}, int{phi_tilde_index}}) {
    if (!free[static_cast<std::size_t>(k)]) continue;
    Eigen::VectorXd c = J.col(k);
    const double norm = c.norm();
    if (!std::isfinite(norm)) continue;
    bool dependent = norm == 0.0;
    if (!dependent) {
      c /= norm;
      for (int pass = 0; pass < 2; ++pass) {
        for (const auto& b : basis) c -= b.dot(c) * b;
      }
      dependent = c.norm() < 1e-7;
    }
    if (dependent) {
      std::string with;
      for (const int j : kept) {
        with +=
            std::string(with.empty() ? "" : ", ") + parameter_names[static_cast<std::size_t>(j)];
      }
      out.push_back({k, "its effect on ln G cannot be separated from that of " +
                            (with.empty() ? std::string("nothing (zero sensitivity)") : with) +
                            where + " (rank-deficient Jacobian)"});
      continue;
    }
    basis.emplace_back(c / c.norm());
    kept.push_back(k);
  }
  return out;
}

}  // namespace gapstiff::calibration
