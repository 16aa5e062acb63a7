#pragma once
#include <algorithm>

#include "gapstiff/dem/simulation.hpp"

namespace dem_test {
using namespace gapstiff::dem;

/// Two spheres in a large periodic cell, along x, centre distance r1 + r2 - delta.
inline Simulation two_spheres(double r1, double r2, double delta, double x0 = 0.05,
                              double L = 0.1) {
  Simulation sim;
  sim.cell.length = {L, L, L};
  sim.local_damping = 0.0;
  sim.neighbors.skin = 0.1 * std::min(r1, r2);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, x0, 0.05, 0.05, r1, sim.material.density);
  add_sphere(sim.bodies, sim.spheres, Phase::fine, x0 + r1 + r2 - delta, 0.05, 0.05, r2,
             sim.material.density);
  sim.dt = 1e-9;
  return sim;
}
}  // namespace dem_test
