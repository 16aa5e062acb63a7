/// @file
/// The paper's Table 1 case list and one case run through the protocol: aggregates placed and
/// inserted into a prepared fine matrix, then each stress in turn, one StateResult per state.
/// Cases share their fine matrix: each matrix density (dense: Series 1 and 3, medium: Series 2,
/// loose: the additional fines) is prepared once per seed and reused (series_files.hpp keeps them
/// in checkpoints). The rows of the series CSV: series_table.hpp.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gapstiff/dem/aggregates.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/specimen.hpp"
#include "gapstiff/dem/state.hpp"
#include "gapstiff/errors.hpp"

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

/// Sets mu_prep of the matrices named in `text` ("dense=0.035,medium=0.09,loose=0.20", any
/// subset); an unknown matrix, a malformed entry or a value outside [0, 1] is refused
/// (input_error naming `source`).
inline void override_mu_prep(std::map<std::string, MatrixSpec>& matrices, const std::string& text,
                             const std::string& source = "mu_prep") {
  for (std::size_t at = 0; at <= text.size();) {
    const auto comma = std::min(text.find(',', at), text.size());
    const std::string kv = text.substr(at, comma - at);
    at = comma + 1;
    if (kv.empty()) continue;
    const auto eq = kv.find('=');
    if (eq == std::string::npos || !matrices.count(kv.substr(0, eq)))
      throw input_error(source, "expected dense=<mu>,medium=<mu>,loose=<mu>, got '" + kv + "'");
    std::size_t used = 0;
    double mu = -1.0;
    try {
      mu = std::stod(kv.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != kv.size() - eq - 1)
      throw input_error(source, "'" + kv.substr(eq + 1) + "' is not a number");
    if (!(mu >= 0.0 && mu <= 1.0))
      throw input_error(source, "mu_prep must be in [0, 1], got " + kv.substr(eq + 1));
    matrices[kv.substr(0, eq)].mu_prep = mu;
  }
}

/// Number of aggregates at a scale: Table 1's count per 20,000 fines, scaled with the fines.
inline int scaled_aggregates(const CaseSpec& c, std::size_t n_fines) {
  return static_cast<int>(std::lround(c.paper_N_a * static_cast<double>(n_fines) / 20000.0));
}

/// The cases whose names start with one of the comma-separated prefixes in `names` (all cases
/// when it is empty), in Table 1's order; a prefix that matches none is refused (input_error
/// naming `source`).
inline std::vector<CaseSpec> select_cases(const std::vector<CaseSpec>& all,
                                          const std::string& names,
                                          const std::string& source = "cases") {
  std::vector<std::string> wanted;
  for (std::size_t at = 0; at <= names.size();) {
    const auto comma = std::min(names.find(',', at), names.size());
    if (comma > at) wanted.push_back(names.substr(at, comma - at));
    at = comma + 1;
  }
  auto matches = [](const CaseSpec& c, const std::string& w) { return c.name.rfind(w, 0) == 0; };
  for (const auto& w : wanted)
    if (std::none_of(all.begin(), all.end(), [&](const CaseSpec& c) { return matches(c, w); }))
      throw input_error(source, "no case matches '" + w + "'");
  std::vector<CaseSpec> selected;
  for (const auto& c : all)
    if (wanted.empty() || std::any_of(wanted.begin(), wanted.end(),
                                      [&](const std::string& w) { return matches(c, w); }))
      selected.push_back(c);
  return selected;
}

/// Runs one case from its (already prepared) matrix: aggregates placed, inserted and
/// re-equilibrated at the preparation stress, then each stress in turn, measured and probed
/// (probe_state). `on_state` is called after each state (progress).
template <class OnState>
std::vector<StateResult> run_case(const CaseSpec& c, const FinesSpecimen& matrix,
                                  const ProtocolSettings& ps, const ProbeSettings& probes,
                                  std::uint64_t seed, OnState&& on_state) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  Simulation sim = matrix.sim;
  const std::size_t n0 = matrix.sim.bodies.size();
  const int na = scaled_aggregates(c, n0);
  StageSteps before_states;
  before_states.matrix = matrix.sim.step_count;
  if (c.shape != AggregateShape::none && na > 0) {
    const auto centres = place_aggregates(static_cast<std::size_t>(na), sim.cell, ps, seed);
    ClumpShape shape;
    if (c.shape == AggregateShape::natural) shape = natural_aggregate(seed);
    set_stage_time_step(sim, ps, 5.0 * ps.preparation_stress);
    const std::uint64_t start = sim.step_count;
    insert_aggregates(sim, centres, matrix.mu_prep, ps,
                      c.shape == AggregateShape::natural ? &shape : nullptr, seed);
    before_states.insertion = sim.step_count - start;
    equilibrate_isotropic(sim, ps.preparation_stress, matrix.mu_prep, ps, ps.unbalanced_tolerance,
                          ps.max_equilibration_steps);
    before_states.reequilibration = sim.step_count - start - before_states.insertion;
  }
  if (ps.log) {
    ps.log(c.name + ": steps: matrix " + std::to_string(before_states.matrix) + ", insertion " +
           std::to_string(before_states.insertion) + ", re-equilibration " +
           std::to_string(before_states.reequilibration));
  }
  std::vector<StateResult> out;
  for (double s3 : c.stresses_kPa) {
    StateResult r = probe_state(sim, s3 * 1e3, matrix.mu_prep, ps, probes);
    r.steps.matrix = before_states.matrix;
    r.steps.insertion = before_states.insertion;
    r.steps.reequilibration = before_states.reequilibration;
    before_states = StageSteps{before_states.matrix};
    r.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    t0 = clock::now();
    out.push_back(r);
    on_state(out.back());
  }
  return out;
}

}  // namespace gapstiff::dem
