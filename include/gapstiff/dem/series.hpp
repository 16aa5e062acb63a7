/// @file
/// The paper's Table 1 case list and the CSV rows of the series runner (one row per state).
/// Cases share their fine matrix: each matrix density (dense: Series 1 and 3, medium: Series 2,
/// loose: the additional fines) is prepared once per seed and reused.
#pragma once

#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gapstiff/dem/protocol.hpp"

namespace gapstiff::dem {

enum class AggregateShape { none, sphere, natural };

inline const char* to_string(AggregateShape s) {
  switch (s) {
    case AggregateShape::none:
      return "none";
    case AggregateShape::sphere:
      return "sphere";
    case AggregateShape::natural:
      return "natural";
  }
  return "?";
}

/// One row group of Table 1 (the paper's values are kept for comparison columns).
struct CaseSpec {
  std::string name;    ///< e.g. "S1-psi28.9"
  int series = 1;      ///< 1, 2, 3; 4 = the additional loose fines
  std::string matrix;  ///< "dense", "medium", "loose"
  AggregateShape shape = AggregateShape::none;
  int paper_N_a = 0;  ///< aggregates per 20,000 initial fines
  int paper_N_f = 20000;
  double paper_psi_a = 0.0;  ///< %
  double paper_phi_a = 0.0;  ///< %
  std::vector<double> stresses_kPa;
  std::vector<double> paper_e;  ///< per stress
};

/// Table 1 of the paper, in its order.
inline std::vector<CaseSpec> table1_cases() {
  using S = AggregateShape;
  const std::vector<double> three{50, 100, 200};
  return {
      {"S1-psi0.0", 1, "dense", S::none, 0, 20000, 0.0, 0.0, three, {0.618, 0.617, 0.614}},
      {"S1-psi8.1", 1, "dense", S::sphere, 26, 18954, 8.1, 5.1, three, {0.588, 0.587, 0.584}},
      {"S1-psi15.4", 1, "dense", S::sphere, 51, 17948, 15.4, 9.8, three, {0.564, 0.563, 0.561}},
      {"S1-psi28.9", 1, "dense", S::sphere, 101, 15929, 28.9, 19.0, three, {0.518, 0.517, 0.515}},
      {"S1-psi52.3", 1, "dense", S::sphere, 202, 11781, 52.3, 36.3, three, {0.443, 0.442, 0.440}},
      {"S2-psi0.0", 2, "medium", S::none, 0, 20000, 0.0, 0.0, three, {0.653, 0.652, 0.650}},
      {"S2-psi8.1", 2, "medium", S::sphere, 26, 18968, 8.1, 4.9, three, {0.633, 0.631, 0.630}},
      {"S2-psi15.6", 2, "medium", S::sphere, 52, 17959, 15.6, 9.7, three, {0.608, 0.607, 0.605}},
      {"S2-psi29.5", 2, "medium", S::sphere, 104, 15893, 29.5, 18.9, three, {0.564, 0.562, 0.561}},
      {"S2-psi53.1", 2, "medium", S::sphere, 207, 11713, 53.1, 35.9, three, {0.479, 0.478, 0.477}},
      {"S3-psi8.1", 3, "dense", S::natural, 26, 18954, 8.1, 5.1, {100}, {0.589}},
      {"S3-psi15.4", 3, "dense", S::natural, 51, 17954, 15.4, 9.8, {100}, {0.566}},
      {"S3-psi28.8", 3, "dense", S::natural, 101, 15942, 28.8, 18.9, {100}, {0.527}},
      {"S3-psi41.2", 3, "dense", S::natural, 152, 13912, 41.2, 27.6, {100}, {0.493}},
      {"S3-psi51.9", 3, "dense", S::natural, 202, 12005, 51.9, 35.5, {100}, {0.460}},
      {"A-psi0.0", 4, "loose", S::none, 0, 20000, 0.0, 0.0, three, {0.705, 0.704, 0.702}},
  };
}

/// Preparation of each matrix density: mu_prep (used unless a target void ratio is given) and the
/// paper's e at 50 kPa of the pure fines (the target of --target-e mode, at 10 kPa).
struct MatrixSpec {
  double mu_prep = 0.05;
  double paper_e50 = 0.618;
};

/// Defaults chosen with this kernel's preparation (see examples/programs/dem-series/README.md for
/// the runs that chose them); PFC's values were 0.01 / 0.15 / 0.30.
inline std::map<std::string, MatrixSpec> default_matrices() {
  return {{"dense", {0.035, 0.618}}, {"medium", {0.09, 0.653}}, {"loose", {0.20, 0.705}}};
}

/// Number of aggregates at a scale: Table 1's count per 20,000 fines, scaled with the fines.
inline int scaled_aggregates(const CaseSpec& c, std::size_t n_fines) {
  return static_cast<int>(std::lround(c.paper_N_a * static_cast<double>(n_fines) / 20000.0));
}

/// The CSV header of the series runner (units in the names).
inline std::string csv_header() {
  return "case,series,matrix,aggregate_shape,n_fines_initial,seed,mu_prep,density_scale,"
         "sigma3_target_kPa,e,e_m,phi_a,psi_a,N_f,N_a,sigma3_kPa,p_kPa,G_MPa,G_half_strain_MPa,"
         "probe_strain,sigma3_m_kPa,sigma3_a_kPa,mu_sigma,cn_total,cn_ff,cn_fa,sliding_percent,"
         "beta_total,beta_ff,beta_fa,unbalanced,steps,wall_s,paper_psi_a,paper_e,paper_phi_a,"
         "paper_N_f,paper_N_a";
}

inline std::string csv_row(const CaseSpec& c, std::size_t n_fines, std::uint64_t seed,
                           double mu_prep, double density_scale, double probe_strain,
                           const StateResult& s, std::size_t state_index) {
  std::ostringstream o;
  o << std::setprecision(8);
  // G at half the probe strain, from the curve (linearity check)
  double g_half = 0.0;
  for (const auto& p : s.probe.curve)
    if (p.eps_a <= 0.5 * probe_strain * (1 + 1e-9)) g_half = p.G;
  o << c.name << ',' << c.series << ',' << c.matrix << ',' << to_string(c.shape) << ',' << n_fines
    << ',' << seed << ',' << mu_prep << ',' << density_scale << ',' << s.sigma3_target / 1e3 << ','
    << s.e << ',' << s.e_m << ',' << s.phi_a << ',' << s.psi_a << ',' << s.volumes.n_fines << ','
    << s.volumes.n_coarse << ',' << s.sigma3 / 1e3 << ',' << s.p / 1e3 << ',' << s.probe.G / 1e6
    << ',' << g_half / 1e6 << ',' << probe_strain << ',' << s.sigma3_m / 1e3 << ','
    << s.sigma3_a / 1e3 << ',' << s.mu_sigma << ',' << s.contacts.cn_total << ','
    << s.contacts.cn_ff << ',' << s.contacts.cn_fa << ',' << s.probe.end.sliding_percent << ','
    << s.probe.end.beta_total << ',' << s.probe.end.beta_ff << ',' << s.probe.end.beta_fa << ','
    << s.unbalanced << ',' << s.steps << ',' << s.wall_seconds << ',' << c.paper_psi_a / 100.0
    << ',' << (state_index < c.paper_e.size() ? c.paper_e[state_index] : NAN) << ','
    << c.paper_phi_a / 100.0 << ',' << c.paper_N_f << ',' << c.paper_N_a;
  return o.str();
}

/// Runs one case from its (already prepared) matrix: aggregates placed, inserted and
/// re-equilibrated at the preparation stress, then each stress in turn with its probe.
/// `on_state` is called after each state (progress).
template <class OnState>
std::vector<StateResult> run_case(const CaseSpec& c, const FinesSpecimen& matrix,
                                  const ProtocolSettings& ps, std::uint64_t seed,
                                  OnState&& on_state) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  Simulation sim = matrix.sim;
  const std::size_t n0 = matrix.sim.bodies.size();
  const int na = scaled_aggregates(c, n0);
  std::uint64_t steps = 0;
  if (c.shape != AggregateShape::none && na > 0) {
    const auto centres = place_aggregates(static_cast<std::size_t>(na), sim.cell, ps, seed);
    ClumpShape shape;
    if (c.shape == AggregateShape::natural) shape = natural_aggregate(seed);
    set_stage_time_step(sim, ps, 5.0 * ps.preparation_stress);
    insert_aggregates(sim, centres, matrix.mu_prep, ps,
                      c.shape == AggregateShape::natural ? &shape : nullptr, seed);
    const auto eq = equilibrate_isotropic(sim, ps.preparation_stress, matrix.mu_prep, ps,
                                          ps.unbalanced_tolerance, ps.max_equilibration_steps);
    steps += ps.growth_steps + eq.steps;
  }
  std::vector<StateResult> out;
  for (double s3 : c.stresses_kPa) {
    StateResult r =
        consolidate_and_probe(sim, s3 * 1e3, matrix.mu_prep, ps, ps.probe_strain, ps.probe_steps);
    r.steps += steps;
    steps = 0;
    r.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    t0 = clock::now();
    out.push_back(r);
    on_state(out.back());
  }
  return out;
}

}  // namespace gapstiff::dem
