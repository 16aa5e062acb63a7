/// @file
/// The dynamic probe of a state (the paper's Eq. 7): axial (z) strain-controlled compression to
/// eps_a ~ 1e-5 at constant lateral stress, G = q / (3 eps_s), with the stiffness-strain curve
/// (paper Fig. 2) and the contacts at its end (sliding, anisotropy). It runs the simulation: pass
/// a copy to keep the specimen.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/simulation.hpp"

namespace gapstiff::dem {

/// One point of the stiffness-strain curve (paper Fig. 2).
struct ProbePoint {
  double eps_a = 0, eps_s = 0, q = 0, G = 0;  ///< strains (compression +), q and G in Pa
  double sliding_percent = 0;
};

struct DynamicProbeResult {
  double G = 0.0;  ///< Eq. (7) at the final strain (secant from the start), Pa
  std::vector<ProbePoint> curve;
  ContactStatistics end;  ///< contacts at the end of the probe (sliding %, beta)
  std::uint64_t steps = 0;

  /// G at half the final strain, from the curve (linearity check; 0 before any point).
  [[nodiscard]] double G_at_half(double strain) const {
    double g = 0.0;
    for (const auto& p : curve)
      if (p.eps_a <= 0.5 * strain * (1 + 1e-9)) g = p.G;
    return g;
  }
};

/// The dynamic probe (Eq. 7): axial (z) strain-controlled compression to eps_a = strain in `steps`
/// steps, lateral stresses servoed at sigma3; G = dq / (3 deps_s) from the start of the probe,
/// principal strains logarithmic. Runs on `sim` (pass a copy to keep the specimen); ps.cancel is
/// polled after every step.
inline DynamicProbeResult dynamic_probe(Simulation& sim, double sigma3, double strain,
                                        std::uint64_t steps, std::uint64_t samples,
                                        const ProtocolSettings& ps) {
  DynamicProbeResult r;
  const auto s0 = sim.stress;
  const auto l0 = sim.cell.log_strain;
  const double q0 = s0[8] - 0.5 * (s0[0] + s0[4]);
  sim.servo.triaxial(2, -strain / (static_cast<double>(steps) * sim.dt), sigma3);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = 10.0 * strain / static_cast<double>(steps);
  const std::uint64_t every =
      std::max<std::uint64_t>(1, steps / std::max<std::uint64_t>(1, samples));
  for (std::uint64_t k = 1; k <= steps; ++k) {
    sim.step();
    poll_cancel(ps.cancel, "dem::dynamic_probe");
    if (k % every == 0 || k == steps) {
      ProbePoint p;
      const auto& l = sim.cell.log_strain;
      p.eps_a = -(l[2] - l0[2]);
      const double er = -0.5 * ((l[0] - l0[0]) + (l[1] - l0[1]));
      p.eps_s = 2.0 / 3.0 * (p.eps_a - er);
      const auto& sg = sim.stress;
      p.q = sg[8] - 0.5 * (sg[0] + sg[4]) - q0;
      p.G = p.eps_s != 0.0 ? p.q / (3.0 * p.eps_s) : 0.0;
      std::size_t ns = 0, nc = 0;
      for (const auto& c : sim.neighbors.pairs)
        if (c.delta > 0) {
          ++nc;
          ns += c.sliding;
        }
      p.sliding_percent = nc ? 100.0 * static_cast<double>(ns) / static_cast<double>(nc) : 0.0;
      r.curve.push_back(p);
    }
  }
  r.steps = steps;
  r.G = r.curve.back().G;
  r.end = contact_statistics(sim);
  return r;
}

}  // namespace gapstiff::dem
