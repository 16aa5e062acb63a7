/// @file
/// The four element-test stress paths of gapstiff-umat-driver, driven through the UMAT as an FE
/// code drives a Gauss point (umat_caller.hpp): isotropic compression 10 -> 400 kPa, drained
/// triaxial probes to 1e-4 axial strain at 50, 100 and 200 kPa, an oedometric path from 50 to
/// 400 kPa, and a small closed stress cycle at 100 kPa. Each state is recorded beside the
/// closed-form shear_modulus (Eq. 12 with Eq. 17) at that state; `check_stress_paths` states
/// what the law must satisfy on them.
#pragma once

#include <array>
#include <cmath>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/io/format.hpp>
#include <gapstiff/umat_props.hpp>
#include <string>
#include <vector>

#include "umat_caller.hpp"

namespace gapstiff_umat {

/// The material of the paths: the model's constants, the mixture, nu, the void ratio at the
/// initial stress and the UMAT's integration rule (umat_props.hpp).
struct PathMaterial : gapstiff::UmatMaterial {
  /// PROPS in the order of gapstiff_umat.h (umat_props.hpp).
  [[nodiscard]] std::vector<double> props() const {
    const auto p = gapstiff::umat_props(*this);
    return {p.begin(), p.end()};
  }
  /// The closed-form G (Pa) at void ratio e and sigma3 (Pa).
  [[nodiscard]] double closed_form(double e, double sigma3) const {
    return gapstiff::shear_modulus(parameters, mixture, gapstiff::State<double>(e, sigma3));
  }
  /// A material point at the isotropic stress p (Pa) with the initial state variables set.
  [[nodiscard]] MaterialPoint point(double p) const {
    MaterialPoint mp(props(), isotropic_stress(p));
    mp.initialize_statev(
        {e0, gapstiff::coarse_volume_fraction(e0, mixture.psi_a, mixture.rho_f, mixture.rho_a), 0.0,
         closed_form(e0, p), p});
    return mp;
  }
};

/// The secant shear modulus (Pa) of a small, uncommitted simple-shear probe d gamma_12 from the
/// committed state (what a resonant-column test measures); NaN when the UMAT refuses it.
inline double probe_secant_G(const MaterialPoint& mp, double dgamma = 1e-6) {
  Vec6 d = Vec6::Zero();
  d(3) = dgamma;
  const auto t = mp.trial(d);
  if (!t.accepted()) return std::nan("");
  return (t.stress(3) - mp.stress()(3)) / dgamma;
}

/// One recorded state of a path (stresses in Pa, moduli in Pa).
struct PathRow {
  std::string path;  ///< isotropic, triaxial-50/100/200, oedometric
  double strain, p, sigma3, e, phi_a, G_secant, G_closed;
  double G_closed_p = 0.0;  ///< the closed form at the row's own (e, p')
};

/// One point of the closed stress cycle: strains and stresses (kPa).
struct CyclePoint {
  double eps_v, eps_s, p_kPa, q_kPa;
};

/// Everything the four paths record.
struct StressPaths {
  std::vector<PathRow> rows;           ///< every state, in path order
  std::vector<PathRow> triaxial_ends;  ///< the last state of each triaxial probe
  double k0 = 0.0;                     ///< d sigma_h / d sigma_v on the oedometric path
  std::vector<CyclePoint> cycle;       ///< the closed cycle's strain path
  double cycle_work = 0.0;             ///< work over the closed cycle (J/m^3)
  double cycle_first_leg_work = 0.0;   ///< work of its first leg (J/m^3)
  double residue_eps_v = 0.0, residue_eps_s = 0.0;  ///< strain left when the cycle closes
  bool accepted = true;                             ///< false when the UMAT refused an increment
};

namespace detail {

constexpr double initial_stress = 10e3;  ///< Pa, where every path starts

inline void record(StressPaths& out, const PathMaterial& m, const std::string& path,
                   const MaterialPoint& mp, double strain, double sigma3_closed) {
  const double e = mp.statev()[0];
  out.rows.push_back(PathRow{path, strain, mp.mean_stress(), sigma3_closed, e, mp.statev()[1],
                             probe_secant_G(mp), m.closed_form(e, sigma3_closed),
                             m.closed_form(e, mp.mean_stress())});
}

/// Isotropic compression 10 -> 400 kPa in equal steps of ln p'.
inline void isotropic_compression(StressPaths& out, const PathMaterial& m) {
  MaterialPoint mp = m.point(initial_stress);
  record(out, m, "isotropic", mp, 0.0, initial_stress);
  out.accepted &= isotropic_path(mp, 400e3, 20, [&](const MaterialPoint& at) {
    record(out, m, "isotropic", at, -(at.strain()(0) + at.strain()(1) + at.strain()(2)),
           at.mean_stress());
  });
}

/// Drained triaxial probes: isotropic to p0, then axial strain to 1e-4 at constant cell
/// pressure; the secant G = q / (3 eps_s) against the closed form at the probe's start state
/// (e0 of the probe, the cell pressure: the state a lab reports).
inline void triaxial_probes(StressPaths& out, const PathMaterial& m) {
  for (double p0 : {50e3, 100e3, 200e3}) {
    MaterialPoint mp = m.point(initial_stress);
    out.accepted &= isotropic_path(mp, p0, 20, [](const MaterialPoint&) {});
    const double e_start = mp.statev()[0];
    const Vec6 s_start = mp.stress();
    const Vec6 eps_start = mp.strain();
    const int steps = 10;
    const std::string name = "triaxial-" + std::to_string(int(p0 / 1e3));
    for (int k = 1; k <= steps; ++k) {
      Vec6 de = Vec6::Zero();
      de(0) = -1e-4 / steps;  // axial compression (tension-positive strain)
      const std::array<bool, 6> stress_controlled{false, true, true, false, false, false};
      out.accepted &= mp.mixed_increment(stress_controlled, s_start, de);
      const Vec6 deps = mp.strain() - eps_start;
      const double eps_a = -deps(0), eps_r = -deps(1);
      const double eps_s = 2.0 / 3.0 * (eps_a - eps_r);
      const double q = -(mp.stress()(0) - mp.stress()(1));
      const double e = mp.statev()[0];
      const PathRow r{name,
                      eps_a,
                      mp.mean_stress(),
                      p0,
                      e,
                      mp.statev()[1],
                      q / (3 * eps_s),
                      m.closed_form(e_start, p0),
                      m.closed_form(e, mp.mean_stress())};
      out.rows.push_back(r);
      if (k == steps) out.triaxial_ends.push_back(r);
    }
  }
}

/// Oedometric: from 50 kPa isotropic, axial strain with zero lateral strain up to
/// sigma_v = 400 kPa (stress-controlled in sigma_v); records K0.
inline void oedometric_path(StressPaths& out, const PathMaterial& m) {
  MaterialPoint mp = m.point(initial_stress);
  out.accepted &= isotropic_path(mp, 50e3, 10, [](const MaterialPoint&) {});
  const Vec6 s_start = mp.stress();
  const double sv0 = -s_start(0), sh0 = -s_start(1);
  const int steps = 16;
  for (int k = 1; k <= steps; ++k) {
    const double sv = sv0 * std::pow(400e3 / sv0, double(k) / steps);
    Vec6 target = s_start;
    target(0) = -sv;
    const std::array<bool, 6> stress_controlled{true, false, false, false, false, false};
    out.accepted &= mp.mixed_increment(stress_controlled, target, Vec6::Zero());
    record(out, m, "oedometric", mp, -mp.strain()(0), mp.mean_stress());
  }
  out.k0 = (-mp.stress()(1) - sh0) / (-mp.stress()(0) - sv0);
}

/// A small closed stress cycle at 100 kPa in the (p', q) plane: p' 100 -> 120 kPa, q 0 -> 20
/// kPa, p' back to 100 kPa, q back to 0 (10 stress-controlled increments per leg). The work over
/// it, which an elastic (hyperelastic) law would make zero, is the hypoelastic energy drift.
inline void stress_cycle(StressPaths& out, const PathMaterial& m) {
  MaterialPoint mp = m.point(initial_stress);
  out.accepted &= isotropic_path(mp, 100e3, 20, [](const MaterialPoint&) {});
  const Vec6 eps_start = mp.strain();
  const double sse0 = mp.sse();
  const int per_leg = 10;
  const double pA = 100e3, dp = 20e3, dq = 20e3;
  const std::array<bool, 6> stress_controlled{true, true, true, true, true, true};
  auto go_to = [&](double p, double q) {
    Vec6 target = Vec6::Zero();
    target(0) = -(p + 2.0 * q / 3.0);  // axial
    target(1) = target(2) = -(p - q / 3.0);
    out.accepted &= mp.mixed_increment(stress_controlled, target, Vec6::Zero());
    const Vec6 deps = mp.strain() - eps_start;
    out.cycle.push_back(
        {-deps.head<3>().sum(), 2.0 / 3.0 * (-deps(0) + deps(1)), p / 1e3, q / 1e3});
  };
  out.cycle.push_back({0.0, 0.0, pA / 1e3, 0.0});
  const double legs[5][2] = {{pA, 0}, {pA + dp, 0}, {pA + dp, dq}, {pA, dq}, {pA, 0}};
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 1; k <= per_leg; ++k) {
      const double f = double(k) / per_leg;
      go_to(legs[leg][0] + f * (legs[leg + 1][0] - legs[leg][0]),
            legs[leg][1] + f * (legs[leg + 1][1] - legs[leg][1]));
    }
    if (leg == 0) out.cycle_first_leg_work = mp.sse() - sse0;
  }
  out.cycle_work = mp.sse() - sse0;
  const Vec6 deps = mp.strain() - eps_start;
  out.residue_eps_v = -deps.head<3>().sum();
  out.residue_eps_s = 2.0 / 3.0 * (-deps(0) + deps(1));
}

}  // namespace detail

/// Runs the four paths on the material `m`.
inline StressPaths run_stress_paths(const PathMaterial& m) {
  StressPaths out;
  detail::isotropic_compression(out, m);
  detail::triaxial_probes(out, m);
  detail::oedometric_path(out, m);
  detail::stress_cycle(out, m);
  return out;
}

/// What the law must satisfy on the paths, one message per failure (empty when all hold):
/// on the isotropic and oedometric paths the probe's secant G equals the closed form to 1e-12;
/// each triaxial secant lies between the closed form at the probe's start and at its current
/// state (inclusive: forward Euler's first step uses the start G, backward Euler's the end G);
/// K0 = nu / (1 - nu) to 1e-9 (isotropic elasticity).
inline std::vector<std::string> check_stress_paths(const StressPaths& paths, double nu) {
  std::vector<std::string> failures;
  for (const PathRow& r : paths.rows) {
    const double rel = std::abs(r.G_secant - r.G_closed) / r.G_closed;
    const bool triaxial = r.path.rfind("triaxial", 0) == 0;
    const bool bad = triaxial ? !(r.G_secant >= r.G_closed * (1 - 1e-12) &&
                                  r.G_secant <= r.G_closed_p * (1 + 1e-12))
                              : !(rel <= 1e-12);
    if (bad) {
      failures.push_back(r.path + " at strain " + gapstiff::io::format_significant(r.strain) +
                         ": G_secant " + gapstiff::io::format_significant(r.G_secant) +
                         ", closed form " + gapstiff::io::format_significant(r.G_closed) +
                         " (at own state " + gapstiff::io::format_significant(r.G_closed_p) + ")");
    }
  }
  if (!(std::abs(paths.k0 - nu / (1 - nu)) <= 1e-9)) {
    failures.push_back("K0 = " + gapstiff::io::format_significant(paths.k0));
  }
  return failures;
}

}  // namespace gapstiff_umat
