// Speed against error for evaluating the model: every scalar type and kernel, against a
// quad-precision reference over the same states (hard cases near the pole included).
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <cfloat>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <random>
#include <vector>

#include "report.hpp"

#if defined(__SIZEOF_FLOAT128__) && !defined(__clang__)
#include <quadmath.h>
#define SPEED_VS_ERROR_QUAD 1
#endif

namespace speed_vs_error {

struct ModelStates {
  gapstiff::Parameters<double> p;
  gapstiff::Mixture m;
  Eigen::ArrayXd e, sigma3;
  std::vector<long double> reference_g;   ///< G
  std::vector<long double> reference_dg;  ///< dG/de at fixed psi_a
  std::vector<double> kappa;              ///< condition number of G in the inputs
};

/// n states of one mixture: void ratios spanning the matrix-sustained range up to phi_a =
/// phi_tilde (1 - 1e-9) (the hard cases), stresses from 1 kPa to 10 MPa.
inline ModelStates make_model_states(int n, unsigned seed) {
  ModelStates s{
      gapstiff::presets::dem_natural.parameters, gapstiff::Mixture{0.75}, {}, {}, {}, {}, {}};
  s.e.resize(n);
  s.sigma3.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // phi_a = share / (1 + e) < phi_tilde  <=>  e > share / phi_tilde - 1.
  const double share = 0.75;  // equal densities: the aggregates' share of the solids is psi_a
  const double e_pole = share / s.p.phi_tilde - 1.0;
  for (int i = 0; i < n; ++i) {
    const bool hard = i % 10 == 0;  // every tenth state within 1e-9..1e-3 of the pole
    s.e(i) =
        hard ? e_pole * (1.0 + std::pow(10.0, -9.0 + 6.0 * U(rng))) : e_pole + 0.1 + 0.6 * U(rng);
    s.sigma3(i) = std::pow(10.0, 3.0 + 4.0 * U(rng));
  }
  s.reference_g.resize(n);
  s.reference_dg.resize(n);
  s.kappa.resize(n);
  for (int i = 0; i < n; ++i) {
#ifdef SPEED_VS_ERROR_QUAD
    using Q = __float128;
    auto qpow = [](Q x, Q y) { return powq(x, y); };
#else
    using Q = long double;
    auto qpow = [](Q x, Q y) { return std::pow(x, y); };
#endif
    const Q e = s.e(i), r = Q(share) / (1 - Q(share));
    const Q e_m = (1 + r) * e, phi = r / ((1 + r) * (1 + e));
    const Q pt = s.p.phi_tilde;
    const Q g = Q(s.p.A) * s.p.sigma_r * qpow(e_m, -Q(s.p.alpha)) *
                qpow(Q(s.sigma3(i)) / s.p.sigma_r, Q(s.p.n)) * qpow(pt / (pt - phi), Q(s.p.eta));
    const Q dlng = -Q(s.p.alpha) / e - Q(s.p.eta) * phi / ((1 + e) * (pt - phi));
    s.reference_g[i] = static_cast<long double>(g);
    s.reference_dg[i] = static_cast<long double>(g * dlng);
    const double pole = static_cast<double>(Q(s.p.eta) * phi / (pt - phi));
    s.kappa[i] = 1.0 + s.p.alpha + s.p.n + pole;
  }
  return s;
}

/// The error measure of the model rows: max over states of |x - ref| / (|ref| (1 + kappa) eps),
/// i.e. ulps per unit of the inputs' condition number (1 is the best any method can do with
/// inputs rounded to the type's precision); eps is the evaluated type's epsilon. States whose
/// inputs are no longer valid once rounded to the type (float near the pole) are skipped.
template <class V>
double max_scaled_error(const V& values, const ModelStates& s, double eps) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.reference_g.size(); ++i) {
    const long double v = static_cast<long double>(values[static_cast<Eigen::Index>(i)]);
    if (!std::isfinite(static_cast<double>(v))) continue;
    const long double rel = std::fabs(v - s.reference_g[i]) / std::fabs(s.reference_g[i]);
    worst = std::max(worst, static_cast<double>(rel) / (s.kappa[i] * eps));
  }
  return worst;
}

/// The same for dG/de, whose condition number is kappa + 1 (one more division).
template <class V>
double max_scaled_derivative_error(const V& values, const ModelStates& s) {
  double worst = 0.0;
  for (std::size_t i = 0; i < s.reference_dg.size(); ++i) {
    const long double v = static_cast<long double>(values[static_cast<Eigen::Index>(i)]);
    const long double rel = std::fabs(v - s.reference_dg[i]) / std::fabs(s.reference_dg[i]);
    worst = std::max(worst, static_cast<double>(rel) / ((s.kappa[i] + 1.0) * DBL_EPSILON));
  }
  return worst;
}

inline void model_rows(std::vector<Row>& rows, int n, int repeats) {
  using namespace gapstiff;
  const ModelStates s = make_model_states(n, 20261213);
  const Parameters<double>& p = s.p;
  const Mixture& m = s.m;
  const char* err = "max error vs quad precision, in (1 + kappa) ulps";
  const char* err_d = "max error of dG/de vs quad precision, in (2 + kappa) ulps";
  Eigen::ArrayXd out(n);
  auto add = [&](const char* method, const char* setting, double seconds, double error,
                 const char* kind) {
    rows.push_back(Row{"model", method, setting, seconds / n, "state", error, kind});
  };

  // Baseline in the same run: one multiply-add per state (memory and loop cost).
  {
    const double t = median_seconds(repeats, [&] { out = s.e * s.sigma3 + 1.0; });
    add("baseline: e * sigma3 + 1", "Eigen array", t, 0.0, "(none)");
  }
  {
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) out(i) = shear_modulus(p, m, State<double>{s.e(i), s.sigma3(i)});
    });
    add("shear_modulus (checked)", "scalar double", t, max_scaled_error(out, s, DBL_EPSILON), err);
  }
  {
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) {
        out(i) = shear_modulus_unchecked(p, m, State<double>{s.e(i), s.sigma3(i)});
      }
    });
    add("shear_modulus_unchecked (exp/log kernel)", "scalar double", t,
        max_scaled_error(out, s, DBL_EPSILON), err);
  }
  {
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) {
        out(i) = shear_modulus_from_powers_unchecked(p, m, State<double>{s.e(i), s.sigma3(i)});
      }
    });
    add("shear_modulus_from_powers_unchecked (three pow)", "scalar double", t,
        max_scaled_error(out, s, DBL_EPSILON), err);
  }
  {
    const Parameters<float> pf = p.cast<float>();
    Eigen::ArrayXf ef = s.e.cast<float>(), sf = s.sigma3.cast<float>(), of(n);
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i)
        of(i) = shear_modulus_unchecked(pf, m, State<float>{ef(i), sf(i)});
    });
    add("shear_modulus_unchecked", "scalar float", t, max_scaled_error(of, s, FLT_EPSILON), err);
  }
  {
    const Parameters<long double> pl = p.cast<long double>();
    std::vector<long double> ol(static_cast<std::size_t>(n));
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) {
        ol[static_cast<std::size_t>(i)] =
            shear_modulus_unchecked(pl, m, State<long double>{s.e(i), s.sigma3(i)});
      }
    });
    add("shear_modulus_unchecked", "scalar long double", t, max_scaled_error(ol, s, LDBL_EPSILON),
        err);
  }
  {
    const State<Eigen::ArrayXd> st{s.e, s.sigma3};
    const double t = median_seconds(repeats, [&] { out = shear_modulus_unchecked(p, m, st); });
    add("shear_modulus_unchecked", "Eigen array double (vectorised)", t,
        max_scaled_error(out, s, DBL_EPSILON), err);
    const double tc = median_seconds(repeats, [&] { out = shear_modulus(p, m, st); });
    add("shear_modulus (checked)", "Eigen array double (vectorised)", tc,
        max_scaled_error(out, s, DBL_EPSILON), err);
  }
  {
    const State<Eigen::ArrayXf> st{s.e.cast<float>(), s.sigma3.cast<float>()};
    const Parameters<float> pf = p.cast<float>();
    Eigen::ArrayXf of(n);
    const double t = median_seconds(repeats, [&] { of = shear_modulus_unchecked(pf, m, st); });
    add("shear_modulus_unchecked", "Eigen array float (vectorised)", t,
        max_scaled_error(of, s, FLT_EPSILON), err);
  }
  {
    using J = ceres::Jet<double, 2>;
    Eigen::ArrayXd dg(n);
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) {
        const J g = shear_modulus_unchecked(p, m, State<J>{J(s.e(i), 0), J(s.sigma3(i), 1)});
        out(i) = g.a;
        dg(i) = g.v[0];
      }
    });
    add("ceres::Jet<double,2> (value + gradient)", "scalar", t, max_scaled_derivative_error(dg, s),
        err_d);
  }
  {
    Eigen::ArrayXd dg(n);
    const double t = median_seconds(repeats, [&] {
      for (int i = 0; i < n; ++i) {
        const auto g = shear_modulus_gradient_unchecked(p, m, State<double>{s.e(i), s.sigma3(i)});
        dg(i) = g.dG_de;
      }
    });
    add("shear_modulus_gradient_unchecked (analytic)", "scalar double", t,
        max_scaled_derivative_error(dg, s), err_d);
    const State<Eigen::ArrayXd> st{s.e, s.sigma3};
    const double ta =
        median_seconds(repeats, [&] { dg = shear_modulus_gradient_unchecked(p, m, st).dG_de; });
    add("shear_modulus_gradient_unchecked (analytic)", "Eigen array double", ta,
        max_scaled_derivative_error(dg, s), err_d);
  }
}

}  // namespace speed_vs_error
