/// @file
/// The DEM time stepper: contact forces (Eq. 6) per pair in parallel, a race-free gather of forces
/// and torques per body through the body->contact incidence list, local (non-viscous) damping
/// F_k - alpha |F_k| sign(v_k), leapfrog integration, the cell deformed by the servo.
/// Positions follow X += (v + edot (.) X) dt: v is the fluctuation about the affine field.
/// Rotations of clumps follow Euler's equations in the body (principal) frame,
/// I dw/dt = T - w x (I w), the gyroscopic term taken at the previous half step (explicit);
/// the orientation is a unit quaternion advanced by the new angular velocity.
///
/// Robustness: run_error stops the run at once naming the step, the body and the cause (a
/// non-finite velocity, a body moving more than 5 % of the smallest radius in one step, an overlap
/// above 10 % of the smaller radius, or a time step above the critical one of the current
/// contacts).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/contact.hpp"
#include "gapstiff/dem/neighbors.hpp"
#include "gapstiff/dem/particles.hpp"
#include "gapstiff/dem/servo.hpp"

namespace gapstiff::dem {

/// A DEM run stopped: numerical blow-up or unstable time step. what() names step, body and cause.
class run_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Critical time step of a contact of normal stiffness kn on bodies of the smallest mass m_min
/// (spheres): normal mode 2 sqrt(m*/kn) with m* = m/2, and the tangential-rolling mode of two
/// spheres, 2 sqrt(m/(7 kt)) (each sphere's tangential contact inertia is m/3.5).
inline double critical_time_step(double m_min, double kn, double kt) {
  const double tn = 2.0 * std::sqrt(0.5 * m_min / kn);
  const double tt = kt > 0.0 ? 2.0 * std::sqrt(m_min / (7.0 * kt)) : tn;
  return std::min(tn, tt);
}

class Simulation {
 public:
  PeriodicCell cell;
  Bodies bodies;
  Spheres spheres;
  Material material;
  NeighborList neighbors;
  Servo servo;
  double dt = 0.0;             ///< time step, s
  double local_damping = 0.7;  ///< alpha of the local non-viscous damping
  std::uint64_t step_count = 0;
  double time = 0.0;
  /// Stress of the last force update (Love sum over contacts, compression positive), row-major.
  std::array<double, 9> stress{};
  std::array<double, 3> axis_stiffness{};  ///< affine C_kk of the last force update, Pa
  double max_kn = 0.0, max_kt = 0.0;       ///< stiffest contact of the last force update
  std::uint64_t contact_updates = 0;       ///< pair force evaluations so far (speed figures)

  [[nodiscard]] double min_mass() const {
    double m = std::numeric_limits<double>::infinity();
    for (double im : bodies.inv_mass) m = std::min(m, 1.0 / im);
    return m;
  }
  [[nodiscard]] double min_radius() const {
    double r = std::numeric_limits<double>::infinity();
    for (double x : spheres.radius) r = std::min(r, x);
    return r;
  }

  /// Refuses a time step above the critical one of a contact of stiffness kn on the lightest body.
  void check_time_step(double kn, double kt, const std::string& what) const {
    const double m = min_mass();
    const double tc = critical_time_step(m, kn, kt);
    if (!(dt > 0.0) || dt > tc) {
      std::ostringstream os;
      os << "dem: time step " << dt << " s refused (" << what << "): critical step " << tc
         << " s from the lightest body m = " << m << " kg and contact stiffness kn = " << kn
         << " N/m, kt = " << kt << " N/m";
      throw run_error(os.str());
    }
  }

  /// Advances n steps.
  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }

  void step() {
    if (neighbors.needs_rebuild(cell, bodies, spheres)) {
      neighbors.build(cell, bodies, spheres);
    }
    compute_forces();
    gather();
    const std::array<double, 3> sd{stress[0], stress[4], stress[8]};
    cell.strain_rate = servo.rates(sd, axis_stiffness, dt);
    integrate();
    ++step_count;
    time += dt;
  }

  /// Contact forces for the current positions; updates stress, axis_stiffness, max_kn.
  void compute_forces() {
    const HertzMindlin hm(material);
    const double M2 = 2.0 * hm.M / (1.0 - hm.nu), M4 = 4.0 * hm.M / (2.0 - hm.nu);
    const double mu = material.friction;
    const auto L = cell.length;
    const auto ed = cell.strain_rate;
    const double h = dt;
    const bool clumps = bodies.clumps;
    Contact* P = neighbors.pairs.data();
    const std::int64_t np = static_cast<std::int64_t>(neighbors.pairs.size());
    const double* X = bodies.x.data();
    const double* Y = bodies.y.data();
    const double* Z = bodies.z.data();
    const double* VX = bodies.vx.data();
    const double* VY = bodies.vy.data();
    const double* VZ = bodies.vz.data();
    const double* WX = bodies.wx.data();
    const double* WY = bodies.wy.data();
    const double* WZ = bodies.wz.data();
    const double* R = spheres.radius.data();
    const std::uint32_t* SB = spheres.body.data();
    const double* OX = clumps ? spheres.ox.data() : nullptr;
    const double* OY = clumps ? spheres.oy.data() : nullptr;
    const double* OZ = clumps ? spheres.oz.data() : nullptr;
    double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
    double c0 = 0, c1 = 0, c2 = 0, kmax = 0, ktmax = 0, ovl = 0;
#pragma omp parallel for schedule(static) reduction(+ : s00, s01, s02, s10, s11, s12, s20, s21, s22, c0, c1, c2) reduction(max : kmax, ktmax, ovl)
    for (std::int64_t p = 0; p < np; ++p) {
      Contact& c = P[p];
      const std::uint32_t a = c.a, b = c.b, i = SB[a], j = SB[b];
      // body branch D = X_j(image) - X_i
      const double Dx = X[j] + c.shift[0] * L[0] - X[i];
      const double Dy = Y[j] + c.shift[1] * L[1] - Y[i];
      const double Dz = Z[j] + c.shift[2] * L[2] - Z[i];
      double oax = 0, oay = 0, oaz = 0, obx = 0, oby = 0, obz = 0;
      if (clumps) {
        oax = OX[a];
        oay = OY[a];
        oaz = OZ[a];
        obx = OX[b];
        oby = OY[b];
        obz = OZ[b];
      }
      const double dx = Dx + obx - oax, dy = Dy + oby - oay, dz = Dz + obz - oaz;
      const double ra = R[a], rb = R[b], rs = ra + rb;
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rs * rs) {
        c.delta = rs - std::sqrt(d2);
        c.fn = 0.0;
        c.sliding = 0;
        c.ft[0] = c.ft[1] = c.ft[2] = 0.0;
        continue;
      }
      const double dist = std::sqrt(d2);
      const double inv = 1.0 / dist;
      const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
      const double delta = rs - dist;
      const double Rs = ra * rb / rs;
      const double sq = std::sqrt(Rs * delta);
      const double kn = M2 * sq, kt = M4 * sq;
      const double fn = kn * delta * (2.0 / 3.0);
      // arms from the body centres to the contact point
      const double la = ra - 0.5 * delta, lb = rb - 0.5 * delta;
      const double aax = oax + la * nx, aay = oay + la * ny, aaz = oaz + la * nz;
      const double abx = obx - lb * nx, aby = oby - lb * ny, abz = obz - lb * nz;
      // relative velocity of the contact point (b w.r.t. a), affine part included
      const double vrx =
          (VX[j] + WY[j] * abz - WZ[j] * aby) - (VX[i] + WY[i] * aaz - WZ[i] * aay) + ed[0] * Dx;
      const double vry =
          (VY[j] + WZ[j] * abx - WX[j] * abz) - (VY[i] + WZ[i] * aax - WX[i] * aaz) + ed[1] * Dy;
      const double vrz =
          (VZ[j] + WX[j] * aby - WY[j] * abx) - (VZ[i] + WX[i] * aay - WY[i] * aax) + ed[2] * Dz;
      const double vn = vrx * nx + vry * ny + vrz * nz;
      // rotate the previous tangential force into the new tangent plane, keep its magnitude
      double tx = c.ft[0], ty = c.ft[1], tz = c.ft[2];
      const double t2 = tx * tx + ty * ty + tz * tz;
      if (t2 > 0.0) {
        const double tn = tx * nx + ty * ny + tz * nz;
        tx -= tn * nx;
        ty -= tn * ny;
        tz -= tn * nz;
        const double u2 = tx * tx + ty * ty + tz * tz;
        if (u2 > 0.0) {
          const double s = std::sqrt(t2 / u2);
          tx *= s;
          ty *= s;
          tz *= s;
        }
      }
      tx += kt * (vrx - vn * nx) * h;
      ty += kt * (vry - vn * ny) * h;
      tz += kt * (vrz - vn * nz) * h;
      const double cap = mu * fn;
      const double f2 = tx * tx + ty * ty + tz * tz;
      std::uint8_t sl = 0;
      if (f2 > cap * cap) {
        const double s = f2 > 0.0 ? cap / std::sqrt(f2) : 0.0;
        tx *= s;
        ty *= s;
        tz *= s;
        sl = 1;
      }
      c.delta = delta;
      c.fn = fn;
      c.sliding = sl;
      c.n[0] = nx;
      c.n[1] = ny;
      c.n[2] = nz;
      c.ft[0] = tx;
      c.ft[1] = ty;
      c.ft[2] = tz;
      // force on a; sigma_ij = -(1/V) sum f_i D_j (compression positive)
      const double fx = -fn * nx + tx, fy = -fn * ny + ty, fz = -fn * nz + tz;
      s00 -= fx * Dx;
      s01 -= fx * Dy;
      s02 -= fx * Dz;
      s10 -= fy * Dx;
      s11 -= fy * Dy;
      s12 -= fy * Dz;
      s20 -= fz * Dx;
      s21 -= fz * Dy;
      s22 -= fz * Dz;
      c0 += kn * nx * nx * Dx * Dx;
      c1 += kn * ny * ny * Dy * Dy;
      c2 += kn * nz * nz * Dz * Dz;
      kmax = std::max(kmax, kn);
      ktmax = std::max(ktmax, kt);
      ovl = std::max(ovl, delta / std::min(ra, rb));
    }
    const double iv = 1.0 / cell.volume();
    stress = {s00 * iv, s01 * iv, s02 * iv, s10 * iv, s11 * iv,
              s12 * iv, s20 * iv, s21 * iv, s22 * iv};
    axis_stiffness = {c0 * iv, c1 * iv, c2 * iv};
    max_kn = kmax;
    max_kt = ktmax;
    contact_updates += static_cast<std::uint64_t>(np);
    if (!(ovl <= 0.1)) blow_up_overlap_(ovl);
    if (kmax > 0.0 && (step_count % 64 == 0)) {
      const double tc = critical_time_step(min_mass_cached_(), kmax, ktmax);
      if (dt > tc) {
        std::ostringstream os;
        os << "dem: step " << step_count << ": time step " << dt << " s is above the critical step "
           << tc << " s of the current contacts (kn_max = " << kmax << " N/m, lightest body "
           << min_mass_cached_() << " kg); reduce dt or the stress";
        throw run_error(os.str());
      }
    }
  }

  /// Net contact force and torque of every body (race-free: one body per iteration).
  void gather() {
    const bool clumps = bodies.clumps;
    const Contact* P = neighbors.pairs.data();
    const std::uint32_t* off = neighbors.body_offset.data();
    const std::uint32_t* ent = neighbors.body_entries.data();
    const double* R = spheres.radius.data();
    const std::int64_t nb = static_cast<std::int64_t>(bodies.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nb; ++i) {
      double Fx = 0, Fy = 0, Fz = 0, Tx = 0, Ty = 0, Tz = 0;
      for (std::uint32_t e = off[i]; e < off[i + 1]; ++e) {
        const Contact& c = P[ent[e] >> 1];
        if (c.delta <= 0.0) continue;
        const bool side_b = (ent[e] & 1u) != 0;
        const double sg = side_b ? -1.0 : 1.0;
        const double fx = sg * (-c.fn * c.n[0] + c.ft[0]);
        const double fy = sg * (-c.fn * c.n[1] + c.ft[1]);
        const double fz = sg * (-c.fn * c.n[2] + c.ft[2]);
        const std::uint32_t s = side_b ? c.b : c.a;
        const double l = sg * (R[s] - 0.5 * c.delta);
        double ax = l * c.n[0], ay = l * c.n[1], az = l * c.n[2];
        if (clumps) {
          ax += spheres.ox[s];
          ay += spheres.oy[s];
          az += spheres.oz[s];
        }
        Fx += fx;
        Fy += fy;
        Fz += fz;
        Tx += ay * fz - az * fy;
        Ty += az * fx - ax * fz;
        Tz += ax * fy - ay * fx;
      }
      bodies.fx[i] = Fx;
      bodies.fy[i] = Fy;
      bodies.fz[i] = Fz;
      bodies.tx[i] = Tx;
      bodies.ty[i] = Ty;
      bodies.tz[i] = Tz;
    }
  }

  /// Leapfrog with local damping; deforms the cell; updates clump orientations and offsets.
  void integrate() {
    const double h = dt, al = local_damping;
    const auto ed = cell.strain_rate;
    const std::int64_t nb = static_cast<std::int64_t>(bodies.size());
    Bodies& B = bodies;
    const bool clumps = B.clumps;
    const double vlim = 0.05 * min_radius_cached_() / h;
    double vmax2 = 0.0;
    auto damp = [al](double f, double v) {
      return f - al * std::abs(f) * (v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0));
    };
#pragma omp parallel for schedule(static) reduction(max : vmax2)
    for (std::int64_t i = 0; i < nb; ++i) {
      const double im = B.inv_mass[i];
      B.vx[i] += damp(B.fx[i], B.vx[i]) * im * h;
      B.vy[i] += damp(B.fy[i], B.vy[i]) * im * h;
      B.vz[i] += damp(B.fz[i], B.vz[i]) * im * h;
      B.x[i] += (B.vx[i] + ed[0] * B.x[i]) * h;
      B.y[i] += (B.vy[i] + ed[1] * B.y[i]) * h;
      B.z[i] += (B.vz[i] + ed[2] * B.z[i]) * h;
      const double tx = damp(B.tx[i], B.wx[i]), ty = damp(B.ty[i], B.wy[i]),
                   tz = damp(B.tz[i], B.wz[i]);
      if (!clumps || B.sphere_count[i] == 1) {
        const double ii = clumps ? B.inv_inertia_principal[3 * i] : B.inv_inertia[i];
        B.wx[i] += tx * ii * h;
        B.wy[i] += ty * ii * h;
        B.wz[i] += tz * ii * h;
      } else {
        rotate_clump_(i, tx, ty, tz, h);
      }
      const double v2 = B.vx[i] * B.vx[i] + B.vy[i] * B.vy[i] + B.vz[i] * B.vz[i];
      vmax2 = std::max(vmax2, std::isfinite(v2) ? v2 : std::numeric_limits<double>::infinity());
    }
    cell.advance(h);
    if (clumps) update_offsets();
    if (!(vmax2 <= vlim * vlim)) blow_up_velocity_(vlim);
  }

  /// World offsets of clump spheres from the body orientations.
  void update_offsets() {
    Bodies& B = bodies;
    Spheres& S = spheres;
    const std::int64_t nb = static_cast<std::int64_t>(B.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nb; ++i) {
      if (B.sphere_count[i] == 1) continue;
      double Rm[9];
      rotation_(i, Rm);
      for (std::uint32_t s = B.sphere_begin[i]; s < B.sphere_begin[i] + B.sphere_count[i]; ++s) {
        S.ox[s] = Rm[0] * S.lx[s] + Rm[1] * S.ly[s] + Rm[2] * S.lz[s];
        S.oy[s] = Rm[3] * S.lx[s] + Rm[4] * S.ly[s] + Rm[5] * S.lz[s];
        S.oz[s] = Rm[6] * S.lx[s] + Rm[7] * S.ly[s] + Rm[8] * S.lz[s];
      }
    }
  }

  /// Forget cached mass/radius (radii or masses changed) and rebuild the list at the next step,
  /// keeping the contact state.
  void geometry_changed() {
    min_mass_ = -1.0;
    min_radius_ = -1.0;
    neighbors.dirty = true;
  }

  /// Invalidate cached mass/radius after adding or removing bodies; forces a list rebuild and drops
  /// the contact state (pair indices are no longer valid).
  void invalidate() {
    min_mass_ = -1.0;
    min_radius_ = -1.0;
    neighbors.builds = 0;
    neighbors.pairs.clear();
  }

  /// Kinetic energy (translational + rotational) of the fluctuating motion, J.
  [[nodiscard]] double kinetic_energy() const {
    double e = 0.0;
    const Bodies& B = bodies;
    for (std::size_t i = 0; i < B.size(); ++i) {
      e += 0.5 / B.inv_mass[i] * (B.vx[i] * B.vx[i] + B.vy[i] * B.vy[i] + B.vz[i] * B.vz[i]);
      if (!B.clumps || B.sphere_count[i] == 1) {
        const double ii = B.clumps ? B.inv_inertia_principal[3 * i] : B.inv_inertia[i];
        e += 0.5 / ii * (B.wx[i] * B.wx[i] + B.wy[i] * B.wy[i] + B.wz[i] * B.wz[i]);
      } else {
        double Rm[9];
        rotation_(static_cast<std::int64_t>(i), Rm);
        const double w[3] = {B.wx[i], B.wy[i], B.wz[i]};
        for (int k = 0; k < 3; ++k) {
          const double wb = Rm[k] * w[0] + Rm[3 + k] * w[1] + Rm[6 + k] * w[2];
          e += 0.5 / B.inv_inertia_principal[3 * i + k] * wb * wb;
        }
      }
    }
    return e;
  }

  /// Elastic energy of the contacts: Hertz normal plus the tangential spring |Ft|^2 / (2 kt).
  [[nodiscard]] double elastic_energy() const {
    const HertzMindlin hm(material);
    double e = 0.0;
    for (const auto& c : neighbors.pairs) {
      if (c.delta <= 0.0) continue;
      const double Rs = HertzMindlin::effective_radius(spheres.radius[c.a], spheres.radius[c.b]);
      e += hm.normal_energy(Rs, c.delta);
      const double kt = hm.tangential_stiffness(Rs, c.delta);
      e += 0.5 * (c.ft[0] * c.ft[0] + c.ft[1] * c.ft[1] + c.ft[2] * c.ft[2]) / kt;
    }
    return e;
  }

 private:
  double min_mass_ = -1.0, min_radius_ = -1.0;
  double min_mass_cached_() {
    if (min_mass_ < 0) min_mass_ = min_mass();
    return min_mass_;
  }
  double min_radius_cached_() {
    if (min_radius_ < 0) min_radius_ = min_radius();
    return min_radius_;
  }

  void rotation_(std::int64_t i, double* Rm) const {
    const double w = bodies.qw[i], x = bodies.qx[i], y = bodies.qy[i], z = bodies.qz[i];
    Rm[0] = 1 - 2 * (y * y + z * z);
    Rm[1] = 2 * (x * y - w * z);
    Rm[2] = 2 * (x * z + w * y);
    Rm[3] = 2 * (x * y + w * z);
    Rm[4] = 1 - 2 * (x * x + z * z);
    Rm[5] = 2 * (y * z - w * x);
    Rm[6] = 2 * (x * z - w * y);
    Rm[7] = 2 * (y * z + w * x);
    Rm[8] = 1 - 2 * (x * x + y * y);
  }

  void rotate_clump_(std::int64_t i, double tx, double ty, double tz, double h) {
    Bodies& B = bodies;
    double Rm[9];
    rotation_(i, Rm);
    // torque to the body frame, divide by principal inertia, back to world
    const double tb[3] = {Rm[0] * tx + Rm[3] * ty + Rm[6] * tz,
                          Rm[1] * tx + Rm[4] * ty + Rm[7] * tz,
                          Rm[2] * tx + Rm[5] * ty + Rm[8] * tz};
    // Euler's equations in the body frame: I dw_b/dt = T_b - w_b x (I w_b)
    const double wb[3] = {Rm[0] * B.wx[i] + Rm[3] * B.wy[i] + Rm[6] * B.wz[i],
                          Rm[1] * B.wx[i] + Rm[4] * B.wy[i] + Rm[7] * B.wz[i],
                          Rm[2] * B.wx[i] + Rm[5] * B.wy[i] + Rm[8] * B.wz[i]};
    const double* inv_I = &B.inv_inertia_principal[3 * i];
    const double Lb[3] = {wb[0] / inv_I[0], wb[1] / inv_I[1], wb[2] / inv_I[2]};
    const double gyro[3] = {wb[1] * Lb[2] - wb[2] * Lb[1], wb[2] * Lb[0] - wb[0] * Lb[2],
                            wb[0] * Lb[1] - wb[1] * Lb[0]};
    double ab[3];
    for (int k = 0; k < 3; ++k) ab[k] = (tb[k] - gyro[k]) * inv_I[k];
    B.wx[i] += (Rm[0] * ab[0] + Rm[1] * ab[1] + Rm[2] * ab[2]) * h;
    B.wy[i] += (Rm[3] * ab[0] + Rm[4] * ab[1] + Rm[5] * ab[2]) * h;
    B.wz[i] += (Rm[6] * ab[0] + Rm[7] * ab[1] + Rm[8] * ab[2]) * h;
    // q <- q + h/2 (0, w) q, normalised
    const double w = B.qw[i], x = B.qx[i], y = B.qy[i], z = B.qz[i];
    const double ox = B.wx[i], oy = B.wy[i], oz = B.wz[i];
    double nw = w + 0.5 * h * (-ox * x - oy * y - oz * z);
    double nx = x + 0.5 * h * (ox * w + oy * z - oz * y);
    double ny = y + 0.5 * h * (oy * w + oz * x - ox * z);
    double nz = z + 0.5 * h * (oz * w + ox * y - oy * x);
    const double s = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    B.qw[i] = nw * s;
    B.qx[i] = nx * s;
    B.qy[i] = ny * s;
    B.qz[i] = nz * s;
  }

  [[noreturn]] void blow_up_velocity_(double vlim) const {
    std::size_t worst = 0;
    double w = -1.0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const double v2 =
          bodies.vx[i] * bodies.vx[i] + bodies.vy[i] * bodies.vy[i] + bodies.vz[i] * bodies.vz[i];
      if (!std::isfinite(v2)) {
        worst = i;
        w = v2;
        break;
      }
      if (v2 > w) {
        w = v2;
        worst = i;
      }
    }
    std::ostringstream os;
    os << "dem: step " << step_count << ": body " << worst << ": ";
    if (!std::isfinite(w))
      os << "non-finite velocity (NaN/Inf)";
    else
      os << "energy blow-up: speed " << std::sqrt(w) << " m/s moves it more than 5 % of the "
         << "smallest radius in one step (limit " << vlim << " m/s)";
    throw run_error(os.str());
  }

  [[noreturn]] void blow_up_overlap_(double ovl) const {
    std::size_t worst = 0;
    double w = -1.0;
    for (std::size_t p = 0; p < neighbors.pairs.size(); ++p) {
      const auto& c = neighbors.pairs[p];
      const double r = c.delta / std::min(spheres.radius[c.a], spheres.radius[c.b]);
      if (!(r <= w)) {
        w = r;
        worst = p;
        if (!std::isfinite(r)) break;
      }
    }
    const auto& c = neighbors.pairs[worst];
    std::ostringstream os;
    os << "dem: step " << step_count << ": body " << spheres.body[c.a] << " (sphere " << c.a
       << ") and body " << spheres.body[c.b] << " (sphere " << c.b << "): ";
    if (!std::isfinite(ovl))
      os << "non-finite overlap (NaN)";
    else
      os << "overlap " << ovl << " of the smaller radius exceeds 0.1 (energy blow-up)";
    throw run_error(os.str());
  }
};

}  // namespace gapstiff::dem
