/// @file
/// Packings made elsewhere, for the probes and the benchmarks: a scene loaded from a file by its
/// kind (a gapstiff checkpoint, known by its first bytes, or a LAMMPS data file, plain or gzip),
/// its masses scaled (quasi-static density scaling), and a packing tiled periodically into a
/// larger one in the same state.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gapstiff/dem/checkpoint.hpp"
#include "gapstiff/dem/lammps_io.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// A scene read from a file and what the reader noted about it.
struct LoadedScene {
  Simulation sim;
  bool checkpoint = false;         ///< a gapstiff checkpoint (else a LAMMPS data file)
  std::vector<std::string> notes;  ///< for the user (what a data file cannot carry)
};

/// Refuses a scene whose state cannot be measured: no bodies, or no fines (the matrix of Eqs.
/// 2-3: e_m and phi_a need its volume), e.g. every type mapped to coarse. input_error naming
/// `source`.
inline void refuse_unmeasurable_scene(const Simulation& sim, const std::string& source) {
  const std::size_t n = sim.bodies.size();
  if (n == 0) throw input_error(source, "no bodies");
  std::size_t fines = 0;
  for (std::size_t i = 0; i < n; ++i)
    fines += sim.bodies.phase[i] == Phase::fine ? std::size_t{1} : std::size_t{0};
  if (fines == 0) {
    throw input_error(source, "no fines: all " + std::to_string(n) +
                                  " bodies are coarse; the matrix void ratio and phi_a (Eqs. "
                                  "2-3) need fines (check the type map)");
  }
}

/// Loads a gapstiff checkpoint (material and contact history as saved) or a LAMMPS data file
/// (material `material`, import options `opt`), and refuses a scene without fines
/// (refuse_unmeasurable_scene). Refusals: gapstiff::input_error naming the file.
inline LoadedScene load_scene(const std::string& path, const Material& material,
                              const lammps::ImportOptions& opt = {}) {
  LoadedScene s;
  if (is_checkpoint(path)) {
    s.sim = load_checkpoint(path);
    s.checkpoint = true;
    s.notes.emplace_back("checkpoint: material and contact history as saved");
    refuse_unmeasurable_scene(s.sim, path);
    return s;
  }
  lammps::ImportReport rep;
  s.sim = lammps::read_data(path, material, opt, &rep);
  s.notes = std::move(rep.notes);
  refuse_unmeasurable_scene(s.sim, path);
  return s;
}

/// Multiplies every body's mass and inertia by `factor` (the density scaling of quasi-static
/// runs); the contacts are rebuilt at the next step.
inline void scale_density(Simulation& sim, double factor) {
  for (auto& v : sim.bodies.inv_mass) v /= factor;
  for (auto& v : sim.bodies.inv_inertia) v /= factor;
  for (auto& v : sim.bodies.inv_inertia_principal) v /= factor;
  sim.invalidate();
}

/// The packing repeated n x n x n times in a cell n times as large: every body of every image
/// with the original's phase, radius, mass, inertia and velocities, so the tiled packing is in the
/// same state (sphere scenes only: clumps are refused with gapstiff::input_error).
inline Simulation tile_periodically(const Simulation& s, int n) {
  if (s.bodies.clumps)
    throw input_error("dem::tile_periodically", "clump scenes are refused (spheres only)");
  if (n < 1) throw input_error("dem::tile_periodically", "n = " + std::to_string(n) + " (>= 1)");
  Simulation t = s;
  t.bodies = Bodies{};
  t.spheres = Spheres{};
  const auto L = s.cell.length;
  const Bodies& B = s.bodies;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (std::size_t b = 0; b < B.size(); ++b) {
          const auto id = add_sphere(t.bodies, t.spheres, B.phase[b], B.x[b] + i * L[0],
                                     B.y[b] + j * L[1], B.z[b] + k * L[2], s.spheres.radius[b],
                                     1.0 / (B.inv_mass[b] * B.volume[b]));
          Bodies& T = t.bodies;
          T.inv_mass[id] = B.inv_mass[b];
          T.volume[id] = B.volume[b];
          T.inv_inertia[id] = B.inv_inertia[b];
          T.vx[id] = B.vx[b];
          T.vy[id] = B.vy[b];
          T.vz[id] = B.vz[b];
          T.wx[id] = B.wx[b];
          T.wy[id] = B.wy[b];
          T.wz[id] = B.wz[b];
        }
  t.cell.length = {n * L[0], n * L[1], n * L[2]};
  t.invalidate();
  return t;
}

}  // namespace gapstiff::dem
