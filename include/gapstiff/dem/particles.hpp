/// @file
/// Struct-of-arrays storage of rigid bodies (spheres and clumps) and of the spheres they are made
/// of. A single sphere is a body with one sphere at its centre; a clump is a body whose spheres sit
/// at fixed offsets in the body frame. Scenes without clumps keep sphere index == body index and
/// never touch the orientation arrays (clump bookkeeping costs nothing when unused).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/constants.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// Body class: the fines (matrix) or the coarse aggregates (Eq. 5's two phases).
enum class Phase : std::uint8_t { fine = 0, coarse = 1 };

/// Rigid bodies, struct of arrays. Velocities are the fluctuations about the cell's affine field.
struct Bodies {
  std::vector<double> x, y, z;      ///< centre of mass, m (not wrapped between list rebuilds)
  std::vector<double> vx, vy, vz;   ///< fluctuating velocity, m/s
  std::vector<double> wx, wy, wz;   ///< angular velocity, rad/s
  std::vector<double> fx, fy, fz;   ///< net force of the step, N
  std::vector<double> tx, ty, tz;   ///< net torque of the step, N m
  std::vector<double> inv_mass;     ///< 1/m
  std::vector<double> volume;       ///< solid volume, m^3
  std::vector<double> inv_inertia;  ///< spheres: 1/I; clumps: unused (see inv_inertia_principal)
  std::vector<Phase> phase;
  std::vector<std::uint32_t> sphere_begin, sphere_count;  ///< the body's spheres
  // clumps only (empty in sphere-only scenes):
  std::vector<double> qw, qx, qy, qz;         ///< orientation quaternion body -> world
  std::vector<double> inv_inertia_principal;  ///< 3 per body: 1/I in the principal body frame
  bool clumps = false;                        ///< true once enable_clumps() was called

  [[nodiscard]] std::size_t size() const noexcept { return x.size(); }

  /// Every per-body array of doubles, in a fixed order (checkpoints, memory accounting).
  template <class Self>
  static auto double_arrays_of(Self& b) {
    return std::array{&b.x,
                      &b.y,
                      &b.z,
                      &b.vx,
                      &b.vy,
                      &b.vz,
                      &b.wx,
                      &b.wy,
                      &b.wz,
                      &b.fx,
                      &b.fy,
                      &b.fz,
                      &b.tx,
                      &b.ty,
                      &b.tz,
                      &b.inv_mass,
                      &b.volume,
                      &b.inv_inertia,
                      &b.qw,
                      &b.qx,
                      &b.qy,
                      &b.qz,
                      &b.inv_inertia_principal};
  }
};

/// Spheres, struct of arrays. World position = body centre + world offset.
struct Spheres {
  std::vector<double> radius;
  std::vector<std::uint32_t> body;
  std::vector<double> lx, ly, lz;  ///< offset in the body frame (clumps only; empty otherwise)
  std::vector<double> ox, oy, oz;  ///< offset in the world frame (clumps only; empty otherwise)

  [[nodiscard]] std::size_t size() const noexcept { return radius.size(); }
};

/// The world offset of sphere s from its body centre, copied into o, or null in a scene without
/// clumps (every sphere at its body centre).
[[gnu::always_inline]] inline const double* sphere_offset(const Spheres& S, bool clumps,
                                                          std::uint32_t s, double (&o)[3]) {
  if (!clumps) return nullptr;
  o[0] = S.ox[s];
  o[1] = S.oy[s];
  o[2] = S.oz[s];
  return o;
}

/// A clump shape: spheres in its principal frame (centre of mass at the origin) and its properties.
struct ClumpShape {
  std::vector<double> x, y, z, r;             ///< sphere centres (principal frame) and radii, m
  double volume = 0.0;                        ///< union volume, m^3
  double inertia_per_density[3] = {0, 0, 0};  ///< principal moments / density, m^5
};

namespace particles_detail {
/// Appends the centre (x, y, z) of a new body at rest (no velocity, force or torque).
inline void push_body_at_rest(Bodies& b, double x, double y, double z) {
  b.x.push_back(x);
  b.y.push_back(y);
  b.z.push_back(z);
  for (auto* v :
       {&b.vx, &b.vy, &b.vz, &b.wx, &b.wy, &b.wz, &b.fx, &b.fy, &b.fz, &b.tx, &b.ty, &b.tz})
    v->push_back(0.0);
}
/// Appends the identity orientation of a new body (clump mode).
inline void push_identity_orientation(Bodies& b) {
  b.qw.push_back(1.0);
  b.qx.push_back(0.0);
  b.qy.push_back(0.0);
  b.qz.push_back(0.0);
}
}  // namespace particles_detail

/// Appends a sphere body of radius r at (x, y, z).
inline std::uint32_t add_sphere(Bodies& b, Spheres& s, Phase phase, double x, double y, double z,
                                double r, double density) {
  if (!(r > 0.0))
    throw input_error("dem::add_sphere", "radius must be > 0, got " + std::to_string(r));
  const double vol = sphere_volume(r);
  const double m = density * vol;
  const auto id = static_cast<std::uint32_t>(b.size());
  particles_detail::push_body_at_rest(b, x, y, z);
  b.inv_mass.push_back(1.0 / m);
  b.volume.push_back(vol);
  b.inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  b.phase.push_back(phase);
  b.sphere_begin.push_back(static_cast<std::uint32_t>(s.size()));
  b.sphere_count.push_back(1);
  if (b.clumps) {
    particles_detail::push_identity_orientation(b);
    const double ii = 1.0 / (0.4 * m * r * r);
    for (int k = 0; k < 3; ++k) b.inv_inertia_principal.push_back(ii);
  }
  s.radius.push_back(r);
  s.body.push_back(id);
  if (b.clumps) {
    for (auto* v : {&s.lx, &s.ly, &s.lz, &s.ox, &s.oy, &s.oz}) v->push_back(0.0);
  }
  return id;
}

/// Switches the storage to clump mode (orientation and offsets for every body and sphere).
inline void enable_clumps(Bodies& b, Spheres& s) {
  if (b.clumps) return;
  b.clumps = true;
  b.qw.assign(b.size(), 1.0);
  b.qx.assign(b.size(), 0.0);
  b.qy.assign(b.size(), 0.0);
  b.qz.assign(b.size(), 0.0);
  b.inv_inertia_principal.resize(3 * b.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) b.inv_inertia_principal[3 * i + k] = b.inv_inertia[i];
  for (auto* v : {&s.lx, &s.ly, &s.lz, &s.ox, &s.oy, &s.oz}) v->assign(s.size(), 0.0);
}

/// Appends a clump body (shape in its principal frame, identity orientation) centred at (x, y, z).
/// Requires enable_clumps() first.
inline std::uint32_t add_clump(Bodies& b, Spheres& s, Phase phase, const ClumpShape& shape,
                               double x, double y, double z, double density) {
  if (!b.clumps)
    throw std::logic_error("dem::add_clump: call enable_clumps() before adding clumps");
  const auto id = static_cast<std::uint32_t>(b.size());
  particles_detail::push_body_at_rest(b, x, y, z);
  const double m = density * shape.volume;
  b.inv_mass.push_back(1.0 / m);
  b.volume.push_back(shape.volume);
  b.inv_inertia.push_back(0.0);
  b.phase.push_back(phase);
  b.sphere_begin.push_back(static_cast<std::uint32_t>(s.size()));
  b.sphere_count.push_back(static_cast<std::uint32_t>(shape.r.size()));
  particles_detail::push_identity_orientation(b);
  for (const double inertia : shape.inertia_per_density)
    b.inv_inertia_principal.push_back(1.0 / (density * inertia));
  for (std::size_t k = 0; k < shape.r.size(); ++k) {
    s.radius.push_back(shape.r[k]);
    s.body.push_back(id);
    s.lx.push_back(shape.x[k]);
    s.ly.push_back(shape.y[k]);
    s.lz.push_back(shape.z[k]);
    s.ox.push_back(shape.x[k]);
    s.oy.push_back(shape.y[k]);
    s.oz.push_back(shape.z[k]);
  }
  return id;
}

}  // namespace gapstiff::dem
