/// @file
/// Step 2 of the protocol (protocol.hpp): the coarse aggregates. The paper's two-step placement
/// of the centres (oversized random centroids, overlaps allowed; DEM relaxation among the
/// aggregates alone; shrink to size), then the insertion into the fine matrix: fines whose
/// centres fall inside an aggregate are deleted. Fines that overlap an aggregate without their
/// centre inside it start with Hertz forces of up to a fine's radius of overlap. Two insertions
/// (ProtocolSettings::insertion):
///  - paper (§3.1): the aggregates at full size, their "excessive forces" left to push the matrix
///    apart under the preparation-stress servo; the energy they inject is limited by a speed cap
///    and the time step follows the stiffest contact (relieve_overlaps);
///  - grow: each aggregate inserted at the largest scale free of overlaps and grown to its size
///    under the servo, which disturbs the matrix less; fines caught between two aggregates are
///    deleted too.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/clump.hpp"
#include "gapstiff/dem/constants.hpp"
#include "gapstiff/dem/protocol.hpp"
#include "gapstiff/dem/rotation.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

using Point3 = std::array<double, 3>;

/// The paper's two-step placement of n aggregate centres in the cell: random centroids of
/// oversized aggregates (diameter d_coarse + gap d_fine, overlaps allowed), then overdamped
/// contact relaxation among the aggregates alone (each overlapping pair pushed apart by half its
/// overlap per sweep) until no overlaps remain; the aggregates then shrink to size, leaving gaps of
/// at least gap * d_fine between them. Clumps are placed by their volume-equivalent sphere
/// (d_coarse); their random orientations may then touch, which the growth resolves gradually.
inline std::vector<Point3> place_aggregates(std::size_t n, const PeriodicCell& cell,
                                            const ProtocolSettings& ps, std::uint64_t seed) {
  std::vector<Point3> c(n);
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  for (auto& p : c)
    for (std::size_t k = 0; k < 3; ++k)
      p[k] = std::uniform_real_distribution<double>(0.0, cell.length[k])(rng);
  const double D = ps.d_coarse + ps.aggregate_gap * ps.d_fine;
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double worst = 0.0;
    std::vector<Point3> move(n, {0, 0, 0});
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        double d[3], d2 = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          d[k] = c[j][k] - c[i][k];
          d[k] -= std::round(d[k] / cell.length[k]) * cell.length[k];
          d2 += d[k] * d[k];
        }
        if (d2 >= D * D) continue;
        double dist = std::sqrt(d2);
        if (dist < 1e-12 * D) {
          d[0] = 1;
          d[1] = d[2] = 0;
          dist = 1;
        }
        const double ov = D - std::sqrt(d2);
        worst = std::max(worst, ov);
        for (std::size_t k = 0; k < 3; ++k) {
          const double m = 0.5 * (1.02 * ov + 1e-6 * D) * d[k] / dist;
          move[i][k] -= m;
          move[j][k] += m;
        }
      }
    if (worst <= 1e-9 * D) return c;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 3; ++k) {
        c[i][k] += move[i][k];
        c[i][k] = wrapped(c[i][k], cell.length[k]);
      }
  }
  throw run_error("dem::place_aggregates: cannot separate " + std::to_string(n) +
                  " aggregates of " + std::to_string(D) + " m in the cell");
}

namespace aggregates_detail {

/// One aggregate at full size in the world frame: its spheres' offsets from the centre, their
/// radii and its orientation.
struct Geometry {
  std::vector<double> ox, oy, oz, r;
  Quaternion q{1, 0, 0, 0};
};

/// Each aggregate's geometry: a sphere of d_coarse (`shape` null), or the clump shape in a
/// random orientation (a normalised Gaussian quaternion per aggregate, in order).
inline std::vector<Geometry> orient(std::size_t n, const ClumpShape* shape, double Ra,
                                    std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x5bd1e995ULL);
  std::vector<Geometry> geo(n);
  for (auto& g : geo) {
    if (!shape) {
      g.ox = {0};
      g.oy = {0};
      g.oz = {0};
      g.r = {Ra};
      continue;
    }
    std::normal_distribution<double> N(0, 1);
    double q[4] = {N(rng), N(rng), N(rng), N(rng)};
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& v : q) v /= qn;
    g.q = {q[0], q[1], q[2], q[3]};
    const Tensor3 R = rotation_matrix(g.q);
    for (std::size_t k = 0; k < shape->r.size(); ++k) {
      const auto o = to_world(R, shape->x[k], shape->y[k], shape->z[k]);
      g.ox.push_back(o[0]);
      g.oy.push_back(o[1]);
      g.oz.push_back(o[2]);
      g.r.push_back(shape->r[k]);
    }
  }
  return geo;
}

/// Whether the aggregate g centred at the origin, scaled by s, overlaps a fine of radius rf at
/// the separation (dx, dy, dz) from its centre; `centre_only`: whether the fine's centre is
/// inside one of its spheres.
inline bool overlaps_fine(const Geometry& g, double s, double dx, double dy, double dz, double rf,
                          bool centre_only) {
  for (std::size_t k = 0; k < g.r.size(); ++k) {
    const double ex = dx - s * g.ox[k], ey = dy - s * g.oy[k], ez = dz - s * g.oz[k];
    const double lim = s * g.r[k] + (centre_only ? 0.0 : rf);
    if (ex * ex + ey * ey + ez * ez < lim * lim) return true;
  }
  return false;
}

/// Calls visit(i, dx, dy, dz) for every fine i of the scene near the centre (within
/// d_coarse + d_fine; minimum image), in order.
template <class Visit>
void for_fines_near(const Simulation& sim, const Point3& centre, const ProtocolSettings& ps,
                    const std::vector<char>* kept, Visit&& visit) {
  const auto& L = sim.cell.length;
  auto mind = [&](double d, std::size_t k) { return d - std::round(d / L[k]) * L[k]; };
  const Bodies& B = sim.bodies;
  for (std::size_t i = 0; i < B.size(); ++i) {
    if (kept && !(*kept)[i]) continue;
    if (B.phase[i] != Phase::fine) continue;
    const double dx = mind(B.x[i] - centre[0], 0), dy = mind(B.y[i] - centre[1], 1),
                 dz = mind(B.z[i] - centre[2], 2);
    if (dx * dx + dy * dy + dz * dz > (ps.d_coarse + ps.d_fine) * (ps.d_coarse + ps.d_fine))
      continue;
    visit(i, dx, dy, dz);
  }
}

/// The fines that stay (1) when the aggregates are inserted at full size: a fine whose centre
/// is inside an aggregate is deleted (the paper's rule). `delete_caught`: so is one that overlaps
/// two aggregates: it sits in a gap narrower than itself, cannot be pushed aside by the growth and
/// would be crushed (Insertion::grow; it removes a few fines at high phi_a).
inline std::vector<char> fines_kept(const Simulation& sim, const std::vector<Point3>& centres,
                                    const std::vector<Geometry>& geo, const ProtocolSettings& ps,
                                    bool delete_caught) {
  const double rf = 0.5 * ps.d_fine;
  const std::size_t nb = sim.bodies.size();
  std::vector<char> keep(nb, 1);
  std::vector<int> touching(nb, 0);  // aggregates a kept fine overlaps at full size
  for (std::size_t a = 0; a < centres.size(); ++a) {
    for_fines_near(sim, centres[a], ps, nullptr,
                   [&](std::size_t i, double dx, double dy, double dz) {
                     if (overlaps_fine(geo[a], 1.0, dx, dy, dz, rf, true)) {
                       keep[i] = 0;
                       return;
                     }
                     if (!keep[i]) return;
                     if (overlaps_fine(geo[a], 1.0, dx, dy, dz, rf, false)) ++touching[i];
                   });
  }
  if (delete_caught)
    for (std::size_t i = 0; i < nb; ++i)
      if (touching[i] >= 2) keep[i] = 0;
  return keep;
}

/// The largest scale in (0, 1] of each aggregate free of overlaps with the fines that stay
/// (bisection, 40 halvings), at least 1e-3.
inline std::vector<double> start_scales(const Simulation& sim, const std::vector<Point3>& centres,
                                        const std::vector<Geometry>& geo,
                                        const std::vector<char>& keep, const ProtocolSettings& ps) {
  const double rf = 0.5 * ps.d_fine;
  std::vector<double> scale(centres.size(), 1.0);
  for (std::size_t a = 0; a < centres.size(); ++a) {
    for_fines_near(sim, centres[a], ps, &keep, [&](std::size_t, double dx, double dy, double dz) {
      auto overlaps = [&](double s) { return overlaps_fine(geo[a], s, dx, dy, dz, rf, false); };
      if (!overlaps(scale[a])) return;
      double lo = 0.0, hi = scale[a];
      for (int it = 0; it < 40; ++it) {
        const double m = 0.5 * (lo + hi);
        (overlaps(m) ? hi : lo) = m;
      }
      scale[a] = lo;
    });
  }
  for (double& s : scale) s = std::max(s, 1e-3);
  return scale;
}

/// The scene rebuilt from the kept fines (their state kept) and the aggregates at full size
/// (spheres at a start radius, clumps in their orientations); returns it and the aggregates'
/// body ids.
inline std::pair<Simulation, std::vector<std::uint32_t>> scene_with_aggregates(
    const Simulation& sim, const std::vector<char>& keep, const std::vector<Point3>& centres,
    const std::vector<Geometry>& geo, const std::vector<double>& scale, const ClumpShape* shape,
    double Ra, double rho) {
  Simulation next;
  next.cell = sim.cell;
  next.material = sim.material;
  next.servo = sim.servo;
  next.dt = sim.dt;
  next.local_damping = sim.local_damping;
  next.neighbors.skin = sim.neighbors.skin;
  next.step_count = sim.step_count;
  next.time = sim.time;
  if (shape) enable_clumps(next.bodies, next.spheres);
  const Bodies& B0 = sim.bodies;
  for (std::size_t i = 0; i < B0.size(); ++i) {
    if (!keep[i]) continue;
    const double r = sim.spheres.radius[B0.sphere_begin[i]];
    const auto id =
        add_sphere(next.bodies, next.spheres, B0.phase[i], B0.x[i], B0.y[i], B0.z[i], r, rho);
    next.bodies.vx[id] = B0.vx[i];
    next.bodies.vy[id] = B0.vy[i];
    next.bodies.vz[id] = B0.vz[i];
    next.bodies.wx[id] = B0.wx[i];
    next.bodies.wy[id] = B0.wy[i];
    next.bodies.wz[id] = B0.wz[i];
  }
  std::vector<std::uint32_t> ids;
  for (std::size_t a = 0; a < centres.size(); ++a) {
    if (!shape) {
      ids.push_back(add_sphere(next.bodies, next.spheres, Phase::coarse, centres[a][0],
                               centres[a][1], centres[a][2], scale[a] * Ra, rho));
    } else {
      const auto id = add_clump(next.bodies, next.spheres, Phase::coarse, *shape, centres[a][0],
                                centres[a][1], centres[a][2], rho);
      next.bodies.qw[id] = geo[a].q[0];
      next.bodies.qx[id] = geo[a].q[1];
      next.bodies.qy[id] = geo[a].q[2];
      next.bodies.qz[id] = geo[a].q[3];
      ids.push_back(id);
    }
  }
  return {std::move(next), std::move(ids)};
}

/// Sets aggregate body `id` to scale s of its full size: radius (sphere) or sphere radii and
/// offsets (clump), volume, mass ~ s^3, inertia ~ s^5.
inline void set_aggregate_scale(Simulation& sim, std::uint32_t id, double s,
                                const ClumpShape* shape, double Ra, double rho) {
  Bodies& B = sim.bodies;
  Spheres& S = sim.spheres;
  if (!shape) {
    const double r = s * Ra, vol = sphere_volume(r), m = rho * vol;
    S.radius[B.sphere_begin[id]] = r;
    B.volume[id] = vol;
    B.inv_mass[id] = 1.0 / m;
    B.inv_inertia[id] = 1.0 / (0.4 * m * r * r);
    if (B.clumps)
      for (std::size_t k = 0; k < 3; ++k)
        B.inv_inertia_principal[3 * std::size_t{id} + k] = B.inv_inertia[id];
    return;
  }
  for (std::uint32_t k = 0; k < B.sphere_count[id]; ++k) {
    const std::uint32_t q = B.sphere_begin[id] + k;
    S.radius[q] = s * shape->r[k];
    S.lx[q] = s * shape->x[k];
    S.ly[q] = s * shape->y[k];
    S.lz[q] = s * shape->z[k];
  }
  const double s3 = s * s * s;
  B.volume[id] = s3 * shape->volume;
  B.inv_mass[id] = 1.0 / (rho * B.volume[id]);
  for (std::size_t k = 0; k < 3; ++k)
    B.inv_inertia_principal[3 * std::size_t{id} + k] =
        1.0 / (rho * s3 * s * s * shape->inertia_per_density[k]);
}

/// Insertion::paper after the aggregates are placed at full size: their overlaps with the fines
/// (up to a fine's radius) push the matrix apart under the servo (set by the caller). The energy
/// they inject is limited, not the contact law:
///  - every body's speed is capped at insertion_speed x the smallest radius per stage step;
///  - the step follows the stiffest contact: time_step_safety x its critical step, at most the
///    stage's (the first step's from the stiffest contact possible: a fine's radius of overlap
///    and an effective radius of at most a fine's);
///  - the servo's strain clamp scales with the step, so the cell strains as fast per second;
///  - overlaps may exceed the kernel's limit and grow while a fine finds its way out of a clump's
///    crevices, but never to twice the largest of the first step.
/// It ends when every overlap is within the kernel's limit and the stage's step is stable again;
/// the stage's step, limits and clamp are then restored.
inline void relieve_overlaps(Simulation& sim, const ProtocolSettings& ps) {
  // the kernel stops a body that moves 5 % of the smallest radius in one step
  if (!(ps.insertion_speed > 0.0 && ps.insertion_speed <= 0.04))
    throw input_error("dem::ProtocolSettings",
                      "insertion_speed = " + std::to_string(ps.insertion_speed) +
                          " is out of range; allowed: (0, 0.04]");
  const double dt0 = sim.dt;
  const double limit0 = sim.overlap_limit, clamp0 = sim.servo.max_strain_per_step;
  const HertzMindlin hm(sim.material);
  const double rf = 0.5 * ps.d_fine;
  sim.dt = std::min(
      dt0, ps.time_step_safety * critical_time_step(sim.min_mass(), hm.normal_stiffness(rf, rf),
                                                    hm.tangential_stiffness(rf, rf)));
  sim.overlap_limit = std::numeric_limits<double>::infinity();
  sim.speed_cap = ps.insertion_speed * sim.min_radius() / dt0;
  for (std::uint64_t n = 1;; ++n) {
    sim.servo.max_strain_per_step = clamp0 * sim.dt / dt0;
    sim.step();
    poll_cancel(ps.cancel, "dem::insert_aggregates");
    if (n == 1) sim.overlap_limit = std::max(limit0, 2.0 * sim.max_overlap);
    sim.dt = std::min(dt0, ps.time_step_safety * sim.contacts_critical_step());
    if (sim.max_overlap <= limit0 && sim.dt >= dt0) break;
    if (n >= ps.max_insertion_steps) {
      std::ostringstream os;
      os << "dem::insert_aggregates: the inserted aggregates' overlaps did not relax in "
         << ps.max_insertion_steps << " steps (largest overlap " << sim.max_overlap
         << " of the smaller radius, allowed " << limit0 << "; stable step " << sim.dt
         << " s of the stage's " << dt0 << " s)";
      throw run_error(os.str());
    }
  }
  sim.dt = dt0;
  sim.overlap_limit = limit0;
  sim.speed_cap = 0.0;
  sim.servo.max_strain_per_step = clamp0;
}

/// Insertion::grow: the aggregates `ids` grown from their start scales to full size in
/// growth_steps under the servo (set by the caller), a little every step.
inline void grow_aggregates(Simulation& sim, const std::vector<std::uint32_t>& ids,
                            const std::vector<double>& scale, const ClumpShape* shape, double Ra,
                            double rho, const ProtocolSettings& ps) {
  // rebuild the list every 20 steps (growth between rebuilds is far below the skin:
  // (1 - s0) Ra / growth_steps * 20)
  const std::uint64_t n = std::max<std::uint64_t>(1, ps.growth_steps);
  for (std::uint64_t c = 1; c <= n; ++c) {
    const double t = static_cast<double>(c) / static_cast<double>(n);
    for (std::size_t a = 0; a < ids.size(); ++a)
      set_aggregate_scale(sim, ids[a], scale[a] + (1.0 - scale[a]) * t, shape, Ra, rho);
    if (shape) sim.update_offsets();
    if (c % 20 == 0 || c == n) sim.geometry_changed();
    sim.step();
  }
}

}  // namespace aggregates_detail

/// Inserts aggregates at the given centres under the isotropic servo at the preparation stress
/// (friction mu_prep): deletes the fines whose centres are inside (a clump: inside one of its
/// spheres), then by ps.insertion either places all at full size and relieves the overlaps
/// (paper), or deletes the fines caught between two aggregates too, adds each aggregate scaled
/// down to the largest size free of overlaps and grows all to full size (grow).
/// `shape` null: spheres of d_coarse; otherwise natural aggregates (clumps) in random orientations.
inline void insert_aggregates(Simulation& sim, const std::vector<Point3>& centres, double mu_prep,
                              const ProtocolSettings& ps, const ClumpShape* shape = nullptr,
                              std::uint64_t seed = 1) {
  namespace d = aggregates_detail;
  const bool paper = ps.insertion == Insertion::paper;
  const double rho = ps.material.density * ps.density_scale;
  const double Ra = 0.5 * ps.d_coarse;
  const std::vector<d::Geometry> geo = d::orient(centres.size(), shape, Ra, seed);
  const std::vector<char> keep = d::fines_kept(sim, centres, geo, ps, !paper);
  const std::vector<double> scale = paper ? std::vector<double>(centres.size(), 1.0)
                                          : d::start_scales(sim, centres, geo, keep, ps);
  auto [next, ids] = d::scene_with_aggregates(sim, keep, centres, geo, scale, shape, Ra, rho);
  sim = std::move(next);
  for (std::size_t a = 0; a < ids.size(); ++a)
    d::set_aggregate_scale(sim, ids[a], scale[a], shape, Ra, rho);
  if (shape) sim.update_offsets();
  sim.invalidate();
  sim.material.friction = mu_prep;
  sim.servo.isotropic(ps.preparation_stress);
  sim.servo.gain = ps.servo_gain;
  sim.servo.max_strain_per_step = ps.compaction_strain_per_step;
  if (paper)
    d::relieve_overlaps(sim, ps);
  else
    d::grow_aggregates(sim, ids, scale, shape, Ra, rho, ps);
}

}  // namespace gapstiff::dem
