/// @file
/// The DEM time stepper: contact forces (Eq. 6) per pair in parallel, a race-free gather of forces
/// and torques per body through the body->contact incidence list, local (non-viscous) damping
/// F_k - alpha |F_k| sign(v_k), leapfrog integration, the cell deformed by the servo.
/// Positions follow X += (v + edot (.) X) dt: v is the fluctuation about the affine field.
/// Rotations of clumps follow Euler's equations in the body (principal) frame,
/// I dw/dt = T - w x (I w), the gyroscopic term taken at the previous half step (explicit);
/// the orientation is a unit quaternion advanced by the new angular velocity.
///
/// The contact forces come from the one contact law (contact_law.hpp: update_contact in the force
/// loop, contact_action in the gather); the clump rotations from rotation.hpp. The step evaluates
/// them with the streamed loop (streamed_forces.hpp: one pass over the pairs in space-filling-curve
/// order); compute_forces then gather is the reference loop it is tested against (same law, same
/// sums, in the pairs' and the bodies' own order).
///
/// Robustness: gapstiff::run_error stops the run at once naming the step, the body and the cause (a
/// non-finite velocity, a body moving more than 5 % of the smallest radius in one step, an overlap
/// above overlap_limit (10 %) of the smaller radius, or a time step above the critical one of the
/// current contacts). A stage that starts with large overlaps on purpose (the paper's insertion,
/// aggregates.hpp) raises overlap_limit and sets speed_cap, the energy limit of that stage.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/cell.hpp"
#include "gapstiff/dem/contact_law.hpp"
#include "gapstiff/dem/fire.hpp"
#include "gapstiff/dem/neighbors.hpp"
#include "gapstiff/dem/particles.hpp"
#include "gapstiff/dem/rotation.hpp"
#include "gapstiff/dem/servo.hpp"
#include "gapstiff/dem/simd.hpp"
#include "gapstiff/dem/streamed_forces.hpp"
#include "gapstiff/dem/tensor.hpp"
#include "gapstiff/dem/threads.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem {

/// Critical time step of a contact of normal stiffness kn on bodies of the smallest mass m_min
/// (spheres): normal mode 2 sqrt(m*/kn) with m* = m/2, and the tangential-rolling mode of two
/// spheres, 2 sqrt(m/(7 kt)) (each sphere's tangential contact inertia is m/3.5).
inline double critical_time_step(double m_min, double kn, double kt) {
  const double tn = 2.0 * std::sqrt(0.5 * m_min / kn);
  const double tt = kt > 0.0 ? 2.0 * std::sqrt(m_min / (7.0 * kt)) : tn;
  return std::min(tn, tt);
}

/// Which loop a step evaluates the contact forces with.
enum class ForceLoop : std::uint8_t {
  streamed,   ///< StreamedForces: one pass, rank-ordered records, AVX2 where the CPU has it
  reference,  ///< compute_forces() then gather(): the scalar loop the streamed one is tested on
};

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
  /// Stress of the last force update (Love sum over contacts, compression positive).
  Tensor3 stress{};
  std::array<double, 3> axis_stiffness{};  ///< affine C_kk of the last force update, Pa
  double max_kn = 0.0, max_kt = 0.0;       ///< stiffest contact of the last force update
  double max_overlap = 0.0;  ///< largest overlap / smaller radius of the last force update
  /// An overlap above this fraction of the smaller radius stops the run (an energy blow-up).
  double overlap_limit = 0.1;
  /// > 0: each body's speed is clamped to speed_cap (m/s) and its spin to speed_cap / the
  /// smallest radius after every velocity update; 0: no clamp (dynamics as they are).
  double speed_cap = 0.0;
  /// FIRE (fire.hpp) in place of local damping while fire.on: begin_fire() ... end_fire().
  FireSettings fire_settings;
  FireState fire;
  std::uint64_t contact_updates = 0;  ///< pair force evaluations so far (speed figures)
  /// The streamed loop by default; the reference loop is its test oracle. From one state both
  /// give the same probed G, e and steps (to round-off); over a whole preparation their round-off
  /// in the stress sums grows into another jammed state of the same ensemble.
  ForceLoop force_loop = ForceLoop::streamed;
  StreamedForces streamed;  ///< the streamed loop's records (rebuilt with the neighbour list)
  /// Sphere scenes without a speed cap integrate four bodies at a time where the CPU has AVX2
  /// (the same bits); false: one at a time.
  bool integrate_in_lanes = true;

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

  /// From the next step on, relax with FIRE from the current step (the stage's).
  void begin_fire() { fire.start(dt, fire_settings); }
  /// Back to local damping and the stage's step.
  void end_fire() {
    if (!fire.on) return;
    fire.on = false;
    dt = fire.dt_stage;
  }

  void step() {
    if (neighbors.needs_rebuild(cell, bodies, spheres)) rebuild_neighbors();
    forces();
    if (fire.on) fire_control();
    const std::array<double, 3> sd{stress[0], stress[4], stress[8]};
    cell.strain_rate = servo.rates(sd, axis_stiffness, dt);
    integrate();
    ++step_count;
    time += dt;
  }

  /// Rebuilds the neighbour list and splits it into the streamed loop's shares for the threads it
  /// will use (NeighborList::split_into_shares: in a renumbered scene each share's ghosts first).
  void rebuild_neighbors() {
    neighbors.build(cell, bodies, spheres);
    const int threads = streamed.threads_for(neighbors.pairs.size());
    neighbors.split_into_shares(bodies, spheres, static_cast<std::size_t>(threads));
  }

  /// Contact forces and torques of every body and the contact state for the current positions, by
  /// the loop force_loop names; updates stress, axis_stiffness, max_kn, max_kt.
  void forces() {
    if (force_loop == ForceLoop::reference) {
      compute_forces();
      gather();
      return;
    }
    if (neighbors.body_rank.size() != bodies.size()) rebuild_neighbors();
    const ForceSums f = streamed.compute(cell, bodies, spheres, neighbors, material, dt);
    stress = f.stress;
    axis_stiffness = f.axis_stiffness;
    max_kn = f.max_kn;
    max_kt = f.max_kt;
    max_overlap = f.max_overlap;
    contact_updates += static_cast<std::uint64_t>(neighbors.pairs.size());
    check_contacts(f.max_overlap);
  }

  /// Contact forces for the current positions (ContactLaw::update_contact per pair); updates
  /// stress, axis_stiffness, max_kn, max_kt. The reference loop (see forces()).
  void compute_forces() {
    const ContactLaw law(material);
    const auto L = cell.length;
    const auto ed = cell.strain_rate;
    const double h = dt;
    const bool clumps = bodies.clumps;
    Contact* P = neighbors.pairs.data();
    const auto np = static_cast<std::int64_t>(neighbors.pairs.size());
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
    double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
    double c0 = 0, c1 = 0, c2 = 0, kmax = 0, ktmax = 0, ovl = 0;
#pragma omp parallel for schedule(static) reduction(+ : s00, s01, s02, s10, s11, s12, s20, s21, s22, c0, c1, c2) reduction(max : kmax, ktmax, ovl)
    for (std::int64_t p = 0; p < np; ++p) {
      Contact& c = P[p];
      const std::uint32_t a = c.a, b = c.b, i = SB[a], j = SB[b];
      PairKinematics k;
      k.branch = contact_branch(c, {X[i], Y[i], Z[i]}, {X[j], Y[j], Z[j]}, L);
      double oa[3], ob[3];
      k.offset_a = sphere_offset(spheres, clumps, a, oa);
      k.offset_b = sphere_offset(spheres, clumps, b, ob);
      k.radius_a = R[a];
      k.radius_b = R[b];
      k.velocity_a = {VX[i], VY[i], VZ[i]};
      k.spin_a = {WX[i], WY[i], WZ[i]};
      k.velocity_b = {VX[j], VY[j], VZ[j]};
      k.spin_b = {WX[j], WY[j], WZ[j]};
      k.strain_rate = ed;
      const PairForce f = law.update_contact(k, h, c);
      if (!f.touching) continue;
      // sigma_ij = -(1/V) sum f_i D_j with f the force on a (compression positive)
      const Vector3& D = k.branch;
      const Vector3& F = f.on_a;
      s00 -= F[0] * D[0];
      s01 -= F[0] * D[1];
      s02 -= F[0] * D[2];
      s10 -= F[1] * D[0];
      s11 -= F[1] * D[1];
      s12 -= F[1] * D[2];
      s20 -= F[2] * D[0];
      s21 -= F[2] * D[1];
      s22 -= F[2] * D[2];
      const double kn = f.stiffness.kn;
      c0 += kn * c.n[0] * c.n[0] * D[0] * D[0];
      c1 += kn * c.n[1] * c.n[1] * D[1] * D[1];
      c2 += kn * c.n[2] * c.n[2] * D[2] * D[2];
      kmax = std::max(kmax, kn);
      ktmax = std::max(ktmax, f.stiffness.kt);
      ovl = std::max(ovl, f.delta / std::min(R[a], R[b]));
    }
    const double iv = 1.0 / cell.volume();
    stress = {s00 * iv, s01 * iv, s02 * iv, s10 * iv, s11 * iv,
              s12 * iv, s20 * iv, s21 * iv, s22 * iv};
    axis_stiffness = {c0 * iv, c1 * iv, c2 * iv};
    max_kn = kmax;
    max_kt = ktmax;
    max_overlap = ovl;
    contact_updates += static_cast<std::uint64_t>(np);
    check_contacts(ovl);
  }

  /// The critical time step of the stiffest contact of the last force update (max_kn, max_kt)
  /// on the lightest body; infinite without contacts.
  [[nodiscard]] double contacts_critical_step() {
    return max_kn > 0.0 ? critical_time_step(cached_min_mass(), max_kn, max_kt)
                        : std::numeric_limits<double>::infinity();
  }

  /// Stops the run at an overlap above overlap_limit of the smaller radius, or (every 64 steps) at
  /// a time step above the critical one of the stiffest contact (max_kn, max_kt, set first).
  void check_contacts(double ovl) {
    if (!(ovl <= overlap_limit)) throw_overlap_blow_up(ovl);
    if (max_kn > 0.0 && (step_count % 64 == 0)) {
      const double tc = contacts_critical_step();
      if (dt > tc) {
        std::ostringstream os;
        os << "dem: step " << step_count << ": time step " << dt << " s is above the critical step "
           << tc << " s of the current contacts (kn_max = " << max_kn << " N/m, lightest body "
           << cached_min_mass() << " kg); reduce dt or the stress";
        throw run_error(os.str());
      }
    }
  }

  /// Net contact force and torque of every body (race-free: one body per iteration), each
  /// contact's share from contact_action. The reference loop (see forces()).
  void gather() {
    neighbors.index_by_body(spheres, bodies.size());
    const bool clumps = bodies.clumps;
    const Contact* P = neighbors.pairs.data();
    const std::uint32_t* off = neighbors.body_offset.data();
    const std::uint32_t* ent = neighbors.body_entries.data();
    const double* R = spheres.radius.data();
    const auto nb = static_cast<std::int64_t>(bodies.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nb; ++i) {
      double Fx = 0, Fy = 0, Fz = 0, Tx = 0, Ty = 0, Tz = 0;
      const auto bi = static_cast<std::size_t>(i);
      for (std::uint32_t e = off[bi]; e < off[bi + 1]; ++e) {
        const Contact& c = P[ent[e] >> 1];
        if (c.delta <= 0.0) continue;
        const bool side_b = (ent[e] & 1u) != 0;
        const std::uint32_t s = side_b ? c.b : c.a;
        double o[3];
        const ContactAction act =
            contact_action(c, side_b, R[s], sphere_offset(spheres, clumps, s, o));
        const Vector3& f = act.force;
        const Vector3& a = act.arm;
        Fx += f[0];
        Fy += f[1];
        Fz += f[2];
        Tx += a[1] * f[2] - a[2] * f[1];
        Ty += a[2] * f[0] - a[0] * f[2];
        Tz += a[0] * f[1] - a[1] * f[0];
      }
      bodies.fx[bi] = Fx;
      bodies.fy[bi] = Fy;
      bodies.fz[bi] = Fz;
      bodies.tx[bi] = Tx;
      bodies.ty[bi] = Ty;
      bodies.tz[bi] = Tz;
    }
  }

  /// Bodies below which the per-body loops of a step (integrate, clump offsets) run on one
  /// thread: starting the others costs more than their share of the work. Their results do not
  /// depend on the thread count.
  static constexpr std::int64_t parallel_min_bodies = 4096;

  /// FIRE's control for this step, between the forces and the velocity update: the power of the
  /// undamped forces sets the step and alpha (FireState::control); a negative power stops the
  /// motion (positions back half a step); the mixing coefficients of integrate() follow from the
  /// norms of the predicted velocities v + a dt and of the accelerations a. The step stays within
  /// 0.6 of the critical step of the current stiffest contact.
  void fire_control() {
    Bodies& B = bodies;
    const auto nb = static_cast<std::int64_t>(B.size());
    double P = 0.0, vv = 0.0, va = 0.0, aa = 0.0;
    // one thread, in the bodies' order: the sums and so the run do not depend on the threads
    for (std::int64_t ii = 0; ii < nb; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double im = B.inv_mass[i];
      P += B.fx[i] * B.vx[i] + B.fy[i] * B.vy[i] + B.fz[i] * B.vz[i] + B.tx[i] * B.wx[i] +
           B.ty[i] * B.wy[i] + B.tz[i] * B.wz[i];
      const double ax = B.fx[i] * im, ay = B.fy[i] * im, az = B.fz[i] * im;
      vv += B.vx[i] * B.vx[i] + B.vy[i] * B.vy[i] + B.vz[i] * B.vz[i];
      va += B.vx[i] * ax + B.vy[i] * ay + B.vz[i] * az;
      aa += ax * ax + ay * ay + az * az;
    }
    const bool stop = fire.control(P, fire_settings);
    const double h = std::min(fire.dt_stage * fire.scale, 0.6 * contacts_critical_step());
    if (stop) {
      const double back = 0.5 * dt;
#pragma omp parallel for schedule(static) if (nb >= parallel_min_bodies)
      for (std::int64_t ii = 0; ii < nb; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        B.x[i] -= back * B.vx[i];
        B.y[i] -= back * B.vy[i];
        B.z[i] -= back * B.vz[i];
        B.vx[i] = B.vy[i] = B.vz[i] = 0.0;
        B.wx[i] = B.wy[i] = B.wz[i] = 0.0;
      }
      vv = va = 0.0;
    }
    dt = h;
    const double v2 = std::max(0.0, vv + 2.0 * h * va + h * h * aa);
    fire_keep_ = aa > 0.0 ? 1.0 - fire.alpha : 1.0;
    fire_mix_ = aa > 0.0 ? fire.alpha * std::sqrt(v2 / aa) : 0.0;
  }

  /// Leapfrog with local damping (with FIRE: undamped, the velocities mixed by fire_control's
  /// coefficients); deforms the cell; updates clump orientations and offsets.
  void integrate() {
    const double h = dt, al = fire.on ? 0.0 : local_damping;
    const double vlim = 0.05 * cached_min_radius() / h;
    double vmax2 = 0.0;
    if (!bodies.clumps && !(speed_cap > 0.0))
      vmax2 = fire.on ? advance_spheres<true>(h, al) : advance_spheres<false>(h, al);
    else
      vmax2 = advance_bodies(h, al);
    cell.advance(h);
    if (bodies.clumps) update_offsets();
    if (!(vmax2 <= vlim * vlim)) throw_velocity_blow_up(vlim);
  }

  /// Local damping of the force or torque component f on a body moving at v: f - al |f| sign(v),
  /// without a branch on the sign: a random packing gives the CPU no pattern to predict it by.
  static double damped(double f, double v, double al) noexcept {
    const double d = al * std::abs(f);
    return f - d * static_cast<double>((v > 0.0) - (v < 0.0));
  }

  /// The speed integrate() compares with its limit: v^2, infinite where v is not finite.
  static double checked_speed2(double vx, double vy, double vz) noexcept {
    const double v2 = vx * vx + vy * vy + vz * vz;
    return std::isfinite(v2) ? v2 : std::numeric_limits<double>::infinity();
  }

  /// The arrays integrate() reads and writes for a sphere scene.
  struct SphereMotion {
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
    const double *fx, *fy, *fz, *tx, *ty, *tz, *inv_m, *inv_i;
  };
  [[nodiscard]] SphereMotion sphere_motion() noexcept {
    Bodies& B = bodies;
    return {B.x.data(),        B.y.data(),          B.z.data(),  B.vx.data(), B.vy.data(),
            B.vz.data(),       B.wx.data(),         B.wy.data(), B.wz.data(), B.fx.data(),
            B.fy.data(),       B.fz.data(),         B.tx.data(), B.ty.data(), B.tz.data(),
            B.inv_mass.data(), B.inv_inertia.data()};
  }
  /// The coefficients of one velocity update: step h, local damping al, FIRE's mixing (keep, mix)
  /// and the cell's strain rate.
  struct MotionStep {
    double h, al, keep, mix;
    std::array<double, 3> ed;
  };

  /// Body i's update by advance_spheres; returns its v^2 (checked_speed2).
  template <bool Mixing>
  [[gnu::always_inline]] static double advance_sphere(const SphereMotion& M, const MotionStep& c,
                                                      std::size_t i) noexcept {
    const double im = M.inv_m[i], h = c.h, al = c.al;
    double ux = M.vx[i] + damped(M.fx[i], M.vx[i], al) * im * h;
    double uy = M.vy[i] + damped(M.fy[i], M.vy[i], al) * im * h;
    double uz = M.vz[i] + damped(M.fz[i], M.vz[i], al) * im * h;
    if constexpr (Mixing) {
      ux = c.keep * ux + c.mix * M.fx[i] * im;
      uy = c.keep * uy + c.mix * M.fy[i] * im;
      uz = c.keep * uz + c.mix * M.fz[i] * im;
    }
    M.vx[i] = ux;
    M.vy[i] = uy;
    M.vz[i] = uz;
    M.x[i] += (ux + c.ed[0] * M.x[i]) * h;
    M.y[i] += (uy + c.ed[1] * M.y[i]) * h;
    M.z[i] += (uz + c.ed[2] * M.z[i]) * h;
    const double ii = M.inv_i[i];
    M.wx[i] += damped(M.tx[i], M.wx[i], al) * ii * h;
    M.wy[i] += damped(M.ty[i], M.wy[i], al) * ii * h;
    M.wz[i] += damped(M.tz[i], M.wz[i], al) * ii * h;
    return checked_speed2(ux, uy, uz);
  }

#ifdef GAPSTIFF_DEM_AVX2
  /// damped() on four lanes: f - al |f| sign(v), the same operations.
  [[gnu::always_inline]] __attribute__((target("avx2"))) static simd::v4 damped_lanes(
      simd::v4 f, simd::v4 v, simd::v4 al) noexcept {
    using simd::v4;
    const v4 zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};
    const v4 d = al * v4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), f));
    const v4 sign = (v > zero ? one : zero) - (v < zero ? one : zero);
    return f - d * sign;
  }

  /// advance_sphere for the bodies i .. i+3 at once (AVX2), the same operations in the same
  /// order; returns the largest of their v^2.
  template <bool Mixing>
  [[gnu::always_inline]] __attribute__((target("avx2"))) static double advance_four_spheres(
      const SphereMotion& M, const MotionStep& c, std::size_t i) noexcept {
    using simd::v4;
    const v4 h = {c.h, c.h, c.h, c.h}, al = {c.al, c.al, c.al, c.al};
    const v4 im = _mm256_loadu_pd(M.inv_m + i);
    const v4 vx = _mm256_loadu_pd(M.vx + i), vy = _mm256_loadu_pd(M.vy + i),
             vz = _mm256_loadu_pd(M.vz + i);
    const v4 fx = _mm256_loadu_pd(M.fx + i), fy = _mm256_loadu_pd(M.fy + i),
             fz = _mm256_loadu_pd(M.fz + i);
    v4 ux = vx + damped_lanes(fx, vx, al) * im * h;
    v4 uy = vy + damped_lanes(fy, vy, al) * im * h;
    v4 uz = vz + damped_lanes(fz, vz, al) * im * h;
    if constexpr (Mixing) {
      ux = c.keep * ux + c.mix * fx * im;
      uy = c.keep * uy + c.mix * fy * im;
      uz = c.keep * uz + c.mix * fz * im;
    }
    _mm256_storeu_pd(M.vx + i, ux);
    _mm256_storeu_pd(M.vy + i, uy);
    _mm256_storeu_pd(M.vz + i, uz);
    const v4 x = _mm256_loadu_pd(M.x + i), y = _mm256_loadu_pd(M.y + i),
             z = _mm256_loadu_pd(M.z + i);
    _mm256_storeu_pd(M.x + i, x + (ux + c.ed[0] * x) * h);
    _mm256_storeu_pd(M.y + i, y + (uy + c.ed[1] * y) * h);
    _mm256_storeu_pd(M.z + i, z + (uz + c.ed[2] * z) * h);
    const v4 ii = _mm256_loadu_pd(M.inv_i + i);
    const v4 wx = _mm256_loadu_pd(M.wx + i), wy = _mm256_loadu_pd(M.wy + i),
             wz = _mm256_loadu_pd(M.wz + i);
    _mm256_storeu_pd(M.wx + i, wx + damped_lanes(_mm256_loadu_pd(M.tx + i), wx, al) * ii * h);
    _mm256_storeu_pd(M.wy + i, wy + damped_lanes(_mm256_loadu_pd(M.ty + i), wy, al) * ii * h);
    _mm256_storeu_pd(M.wz + i, wz + damped_lanes(_mm256_loadu_pd(M.tz + i), wz, al) * ii * h);
    const v4 v2 = ux * ux + uy * uy + uz * uz;  // checked_speed2: infinite where not finite
    const v4 inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
    const v4 s = v4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), v2)) < inf ? v2 : inf;
    return std::max(std::max(s[0], s[1]), std::max(s[2], s[3]));
  }

  /// The bodies [begin, begin + 4 fours) by advance_four_spheres; returns their largest v^2.
  template <bool Mixing>
  __attribute__((target("avx2"))) static double advance_in_lanes(const SphereMotion& M,
                                                                 const MotionStep& c,
                                                                 std::size_t begin,
                                                                 std::size_t fours) noexcept {
    double vmax2 = 0.0;
    for (std::size_t g = 0; g < fours; ++g)
      vmax2 = std::max(vmax2, advance_four_spheres<Mixing>(M, c, begin + 4 * g));
    return vmax2;
  }
#endif

  /// integrate()'s update of sphere scenes without a speed cap, Mixing with FIRE's coefficients;
  /// returns the largest v^2. The same operations per body as advance_bodies; four bodies at a
  /// time where the CPU has AVX2 (integrate_in_lanes). Each thread moves a near-equal run of
  /// the bodies (thread_range): in a scene numbered along the curve, those whose forces it has
  /// unpacked (StreamedForces).
  template <bool Mixing>
  double advance_spheres(double h, double al) {
    const SphereMotion M = sphere_motion();
    const MotionStep c{h, al, fire_keep_, fire_mix_, cell.strain_rate};
    const std::size_t nb = bodies.size();
    bool lanes = false;
#ifdef GAPSTIFF_DEM_AVX2
    lanes = integrate_in_lanes && simd::cpu_has_avx2();
#endif
    double vmax2 = 0.0;
#pragma omp parallel reduction(max : vmax2) if (nb >= parallel_min_bodies)
    {
      const ThreadRange mine = thread_range(nb);
      std::size_t i = mine.begin;
#ifdef GAPSTIFF_DEM_AVX2
      if (lanes) {
        const std::size_t fours = (mine.end - mine.begin) / 4;
        vmax2 = std::max(vmax2, advance_in_lanes<Mixing>(M, c, i, fours));
        i += 4 * fours;
      }
#endif
      for (; i < mine.end; ++i) vmax2 = std::max(vmax2, advance_sphere<Mixing>(M, c, i));
    }
    return vmax2;
  }

  /// integrate()'s update of every scene (clumps, a speed cap); returns the largest v^2.
  double advance_bodies(double h, double al) {
    const bool mixing = fire.on;
    const double keep = fire_keep_, mix = fire_mix_;
    const auto ed = cell.strain_rate;
    const auto nb = static_cast<std::int64_t>(bodies.size());
    Bodies& B = bodies;
    const bool clumps = B.clumps;
    double vmax2 = 0.0;
    const bool capped = speed_cap > 0.0;
    const double vcap = speed_cap, wcap = speed_cap / cached_min_radius();
#pragma omp parallel for schedule(static) reduction(max : vmax2) if (nb >= parallel_min_bodies)
    for (std::int64_t ii = 0; ii < nb; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double im = B.inv_mass[i];
      B.vx[i] += damped(B.fx[i], B.vx[i], al) * im * h;
      B.vy[i] += damped(B.fy[i], B.vy[i], al) * im * h;
      B.vz[i] += damped(B.fz[i], B.vz[i], al) * im * h;
      if (mixing) {
        B.vx[i] = keep * B.vx[i] + mix * B.fx[i] * im;
        B.vy[i] = keep * B.vy[i] + mix * B.fy[i] * im;
        B.vz[i] = keep * B.vz[i] + mix * B.fz[i] * im;
      }
      if (capped) clamp_norm(B.vx[i], B.vy[i], B.vz[i], vcap);
      B.x[i] += (B.vx[i] + ed[0] * B.x[i]) * h;
      B.y[i] += (B.vy[i] + ed[1] * B.y[i]) * h;
      B.z[i] += (B.vz[i] + ed[2] * B.z[i]) * h;
      const double tx = damped(B.tx[i], B.wx[i], al), ty = damped(B.ty[i], B.wy[i], al),
                   tz = damped(B.tz[i], B.wz[i], al);
      if (!clumps || B.sphere_count[i] == 1) {
        const double inv_i = clumps ? B.inv_inertia_principal[3 * i] : B.inv_inertia[i];
        B.wx[i] += tx * inv_i * h;
        B.wy[i] += ty * inv_i * h;
        B.wz[i] += tz * inv_i * h;
        if (capped) clamp_norm(B.wx[i], B.wy[i], B.wz[i], wcap);
      } else {
        rotate_clump(i, tx, ty, tz, h, capped ? wcap : 0.0);
      }
      vmax2 = std::max(vmax2, checked_speed2(B.vx[i], B.vy[i], B.vz[i]));
    }
    return vmax2;
  }

  /// World offsets of clump spheres from the body orientations.
  void update_offsets() {
    Bodies& B = bodies;
    Spheres& S = spheres;
    const auto nb = static_cast<std::int64_t>(B.size());
#pragma omp parallel for schedule(static) if (nb >= parallel_min_bodies)
    for (std::int64_t ii = 0; ii < nb; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      if (B.sphere_count[i] == 1) continue;
      const Tensor3 Rm = rotation(i);
      for (std::uint32_t s = B.sphere_begin[i]; s < B.sphere_begin[i] + B.sphere_count[i]; ++s) {
        const Vector3 o = to_world(Rm, S.lx[s], S.ly[s], S.lz[s]);
        S.ox[s] = o[0];
        S.oy[s] = o[1];
        S.oz[s] = o[2];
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
        const double inv_i = B.clumps ? B.inv_inertia_principal[3 * i] : B.inv_inertia[i];
        e += 0.5 / inv_i * (B.wx[i] * B.wx[i] + B.wy[i] * B.wy[i] + B.wz[i] * B.wz[i]);
      } else {
        const Vector3 wb = to_body(rotation(i), B.wx[i], B.wy[i], B.wz[i]);
        for (std::size_t k = 0; k < 3; ++k)
          e += 0.5 / B.inv_inertia_principal[3 * i + k] * wb[k] * wb[k];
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
  double fire_keep_ = 1.0, fire_mix_ = 0.0;  ///< this step's FIRE mixing (fire_control)
  double cached_min_mass() {
    if (min_mass_ < 0) min_mass_ = min_mass();
    return min_mass_;
  }
  double cached_min_radius() {
    if (min_radius_ < 0) min_radius_ = min_radius();
    return min_radius_;
  }

  [[nodiscard]] Tensor3 rotation(std::size_t i) const {
    return rotation_matrix({bodies.qw[i], bodies.qx[i], bodies.qy[i], bodies.qz[i]});
  }

  /// Scales (x, y, z) down to the length cap where it is longer.
  static void clamp_norm(double& x, double& y, double& z, double cap) {
    const double n2 = x * x + y * y + z * z;
    if (n2 <= cap * cap) return;
    const double s = cap / std::sqrt(n2);
    x *= s;
    y *= s;
    z *= s;
  }

  /// Euler's equations of clump i in its principal frame, I dw_b/dt = T_b - w_b x (I w_b), the
  /// damped torque (tx, ty, tz) given in the world; then its orientation. wcap > 0: the spin is
  /// clamped to it before the orientation advances.
  void rotate_clump(std::size_t i, double tx, double ty, double tz, double h, double wcap) {
    Bodies& B = bodies;
    const Tensor3 Rm = rotation(i);
    const Vector3 tb = to_body(Rm, tx, ty, tz);
    const Vector3 wb = to_body(Rm, B.wx[i], B.wy[i], B.wz[i]);
    const double* inv_I = &B.inv_inertia_principal[3 * i];
    const double Lb[3] = {wb[0] / inv_I[0], wb[1] / inv_I[1], wb[2] / inv_I[2]};
    const double gyro[3] = {wb[1] * Lb[2] - wb[2] * Lb[1], wb[2] * Lb[0] - wb[0] * Lb[2],
                            wb[0] * Lb[1] - wb[1] * Lb[0]};
    double ab[3];
    for (std::size_t k = 0; k < 3; ++k) ab[k] = (tb[k] - gyro[k]) * inv_I[k];
    const Vector3 aw = to_world(Rm, ab[0], ab[1], ab[2]);
    B.wx[i] += aw[0] * h;
    B.wy[i] += aw[1] * h;
    B.wz[i] += aw[2] * h;
    if (wcap > 0.0) clamp_norm(B.wx[i], B.wy[i], B.wz[i], wcap);
    const Quaternion q =
        advance_orientation({B.qw[i], B.qx[i], B.qy[i], B.qz[i]}, B.wx[i], B.wy[i], B.wz[i], h);
    B.qw[i] = q[0];
    B.qx[i] = q[1];
    B.qy[i] = q[2];
    B.qz[i] = q[3];
  }

  [[noreturn]] void throw_velocity_blow_up(double vlim) const {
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

  [[noreturn]] void throw_overlap_blow_up(double ovl) const {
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
      os << "overlap " << ovl << " of the smaller radius exceeds " << overlap_limit
         << " (energy blow-up)";
    throw run_error(os.str());
  }
};

}  // namespace gapstiff::dem
