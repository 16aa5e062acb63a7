/// @file
/// Quantities measured from the particles (never from targets), per state:
///  - e, e_m, phi_a, psi_a from the actual solid volumes and the cell volume (Eqs 1-3),
///  - phase stresses by the volume-average scheme (Eq. 5) from per-body Love sums
///    s_p = sum_c (x_c - x_p) (x) f_c, so that sigma = (1 - phi_a) sigma_m + phi_a sigma_a exactly,
///    and mu_sigma = sigma3_m / sigma3,
///  - coordination numbers (total 2 Nc / (N_f + N_a), fine-fine 2 N_ff / N_f, fine-coarse
///    N_fa / N_f), sliding-contact percentage, contact anisotropy beta (Eqs 8-9), unbalanced force,
///  - the rattlers (bodies held by fewer than two contacts, removed repeatedly),
///  - the geometry and stiffness of one contact for the static probe's network.
/// Forces and arms of the contacts come from the contact law (contact_law.hpp).
/// Stresses: compression positive, sigma_ij = -(1/V) sum f_i d_j; "sigma3" is the mean of the two
/// lateral (x, y) normal stresses, the axial direction of the probe being z.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "gapstiff/dem/contact_law.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/dem/tensor.hpp"
#include "gapstiff/phase.hpp"

namespace gapstiff::dem {

struct PhaseVolumes {
  double cell = 0, fines = 0, coarse = 0;  ///< m^3
  std::size_t n_fines = 0, n_coarse = 0;
  [[nodiscard]] double voids() const noexcept { return cell - fines - coarse; }
  [[nodiscard]] double void_ratio() const noexcept { return voids() / (fines + coarse); }
  /// e_m = V_v / V_f (Eq. 3's matrix void ratio, from volumes)
  [[nodiscard]] double matrix_void_ratio() const noexcept { return voids() / fines; }
  /// phi_a (Eq. 2 from volumes); refuses volumes out of range (gapstiff::invalid_state).
  [[nodiscard]] double coarse_volume_fraction() const {
    return gapstiff::coarse_volume_fraction_from_volumes(coarse, fines, voids());
  }
  /// psi_a: mass fraction of the aggregates (one density for all particles).
  [[nodiscard]] double coarse_mass_fraction() const noexcept { return coarse / (coarse + fines); }
};

inline PhaseVolumes phase_volumes(const Simulation& sim) {
  PhaseVolumes v;
  v.cell = sim.cell.volume();
  for (std::size_t i = 0; i < sim.bodies.size(); ++i) {
    if (sim.bodies.phase[i] == Phase::coarse) {
      v.coarse += sim.bodies.volume[i];
      ++v.n_coarse;
    } else {
      v.fines += sim.bodies.volume[i];
      ++v.n_fines;
    }
  }
  return v;
}

/// Per-phase Love sums S_phase = sum_{p in phase} sum_c (x_c - x_p) (x) f_c (row i: force, col j:
/// arm), and the resulting stresses (compression positive).
struct PhaseStress {
  Tensor3 total{}, matrix{}, aggregates{};  ///< Pa
  double phi_a = 0.0;
  [[nodiscard]] double mu_sigma() const noexcept {
    return lateral_mean(matrix) / lateral_mean(total);
  }
};

inline PhaseStress phase_stress(const Simulation& sim) {
  const auto& B = sim.bodies;
  const auto& S = sim.spheres;
  const auto& NL = sim.neighbors;
  Tensor3 sf{}, sa{};
  for (const Contact& c : NL.pairs) {
    if (c.delta <= 0.0) continue;
    for (const bool side_b : {false, true}) {  // the contact's share in each of its two bodies
      const std::uint32_t s = side_b ? c.b : c.a;
      Tensor3& acc = (B.phase[S.body[s]] == Phase::coarse) ? sa : sf;
      double o[3];
      const ContactAction act =
          contact_action(c, side_b, S.radius[s], sphere_offset(S, B.clumps, s, o));
      for (std::size_t r = 0; r < 3; ++r)
        for (std::size_t q = 0; q < 3; ++q) acc[3 * r + q] += act.force[r] * act.arm[q];
    }
  }
  const PhaseVolumes v = phase_volumes(sim);
  PhaseStress out;
  out.phi_a = v.coarse / v.cell;
  for (std::size_t k = 0; k < 9; ++k) {
    out.total[k] = -(sf[k] + sa[k]) / v.cell;
    out.matrix[k] = -sf[k] / (v.cell - v.coarse);
    out.aggregates[k] = v.coarse > 0.0 ? -sa[k] / v.coarse : 0.0;
  }
  return out;
}

struct ContactStatistics {
  std::size_t n_contacts = 0, n_ff = 0, n_fa = 0, n_aa = 0, n_sliding = 0;
  double cn_total = 0, cn_ff = 0, cn_fa = 0;  ///< coordination numbers (definitions above)
  double sliding_percent = 0;
  double beta_total = 0, beta_ff = 0, beta_fa = 0;  ///< Eq. (8) anisotropy
};

/// Eq. (8): beta = sign(a : sigma') sqrt(3/2 a : a), a = 15/2 phi', phi = <n n> (Eq. 9).
inline double contact_anisotropy(const Tensor3& fabric_sum, std::size_t n, const Tensor3& stress) {
  if (n == 0) return 0.0;
  Tensor3 a{}, sd = stress;
  const double tr = (fabric_sum[0] + fabric_sum[4] + fabric_sum[8]) / static_cast<double>(n);
  const double ps = (stress[0] + stress[4] + stress[8]) / 3.0;
  for (std::size_t k = 0; k < 9; ++k) a[k] = 7.5 * fabric_sum[k] / static_cast<double>(n);
  for (const std::size_t k : {std::size_t{0}, std::size_t{4}, std::size_t{8}}) {
    a[k] -= 7.5 * tr / 3.0;
    sd[k] -= ps;
  }
  double aa = 0, as = 0;
  for (std::size_t k = 0; k < 9; ++k) {
    aa += a[k] * a[k];
    as += a[k] * sd[k];
  }
  const double mag = std::sqrt(1.5 * aa);
  return as < 0.0 ? -mag : mag;
}

inline ContactStatistics contact_statistics(const Simulation& sim) {
  const auto& B = sim.bodies;
  const auto& S = sim.spheres;
  ContactStatistics st;
  Tensor3 ft{}, fff{}, ffa{};
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0.0) continue;
    ++st.n_contacts;
    if (c.sliding) ++st.n_sliding;
    const bool ca = B.phase[S.body[c.a]] == Phase::coarse,
               cb = B.phase[S.body[c.b]] == Phase::coarse;
    Tensor3* dst = nullptr;
    if (!ca && !cb) {
      ++st.n_ff;
      dst = &fff;
    } else if (ca != cb) {
      ++st.n_fa;
      dst = &ffa;
    } else
      ++st.n_aa;
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t q = 0; q < 3; ++q) {
        const double v = c.n[r] * c.n[q];
        ft[3 * r + q] += v;
        if (dst) (*dst)[3 * r + q] += v;
      }
  }
  const PhaseVolumes v = phase_volumes(sim);
  const auto nb = static_cast<double>(v.n_fines + v.n_coarse);
  // coordination counts bodies, not clump members: contacts between two bodies through several
  // sphere pairs count once per sphere pair (as PFC's clump contacts do)
  const auto nf = static_cast<double>(v.n_fines);
  st.cn_total = nb > 0 ? 2.0 * static_cast<double>(st.n_contacts) / nb : 0.0;
  st.cn_ff = v.n_fines > 0 ? 2.0 * static_cast<double>(st.n_ff) / nf : 0.0;
  st.cn_fa = v.n_fines > 0 ? static_cast<double>(st.n_fa) / nf : 0.0;
  st.sliding_percent =
      st.n_contacts ? 100.0 * static_cast<double>(st.n_sliding) / static_cast<double>(st.n_contacts)
                    : 0.0;
  const Tensor3& sg = sim.stress;
  st.beta_total = contact_anisotropy(ft, st.n_contacts, sg);
  st.beta_ff = contact_anisotropy(fff, st.n_ff, sg);
  st.beta_fa = contact_anisotropy(ffa, st.n_fa, sg);
  return st;
}

/// Mean |net force| on bodies over mean |contact force|: 0 in static equilibrium.
inline double unbalanced_force_ratio(const Simulation& sim) {
  const auto& B = sim.bodies;
  double fb = 0.0;
  for (std::size_t i = 0; i < B.size(); ++i)
    fb += std::sqrt(B.fx[i] * B.fx[i] + B.fy[i] * B.fy[i] + B.fz[i] * B.fz[i]);
  double fc = 0.0;
  std::size_t nc = 0;
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0.0) continue;
    fc += std::sqrt(c.fn * c.fn + c.ft[0] * c.ft[0] + c.ft[1] * c.ft[1] + c.ft[2] * c.ft[2]);
    ++nc;
  }
  if (nc == 0) return 1.0;
  return (fb / static_cast<double>(B.size())) / (fc / static_cast<double>(nc));
}

/// Mean normal stress (compression positive) of the last force update.
inline double mean_stress(const Simulation& sim) { return normal_mean(sim.stress); }

/// The rattlers of a packing: bodies with fewer than two touching contacts to other bodies,
/// removed repeatedly (removing one lowers its partners' counts), and what is left.
struct Rattlers {
  std::vector<char> kept;         ///< per body: 1 if it stays in the network
  std::size_t removed = 0;        ///< bodies removed
  std::size_t contacts_kept = 0;  ///< touching sphere pairs between two kept bodies
  /// Mean coordination 2 N_c / N of the kept bodies (0 if none is left).
  [[nodiscard]] double coordination_kept() const {
    const std::size_t n = kept.size() - removed;
    return n > 0 ? 2.0 * static_cast<double>(contacts_kept) / static_cast<double>(n) : 0.0;
  }
};

inline Rattlers find_rattlers(const Simulation& sim) {
  const std::size_t nb = sim.bodies.size();
  const auto& SB = sim.spheres.body;
  Rattlers r;
  r.kept.assign(nb, 1);
  std::vector<int> deg(nb, 0);
  auto count = [&] {
    std::fill(deg.begin(), deg.end(), 0);
    r.contacts_kept = 0;
    for (const auto& c : sim.neighbors.pairs) {
      if (c.delta <= 0.0) continue;
      const auto a = SB[c.a], b = SB[c.b];
      if (a == b || !r.kept[a] || !r.kept[b]) continue;
      ++deg[a];
      ++deg[b];
      ++r.contacts_kept;
    }
  };
  count();
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < nb; ++i)
      if (r.kept[i] && deg[i] < 2) {
        r.kept[i] = 0;
        ++r.removed;
        changed = true;
      }
    if (changed) count();
  }
  return r;
}

/// Everything a static (network) stiffness probe needs about one touching contact: the two bodies,
/// the branch vector between their centres (image included), the arms from each centre to the
/// contact point, the normal, the overlap, the forces and the tangent stiffnesses of Eq. (6).
struct ContactGeometry {
  std::uint32_t body_a = 0, body_b = 0;
  double branch[3] = {0, 0, 0};                       ///< X_b (image) - X_a, m
  double arm_a[3] = {0, 0, 0}, arm_b[3] = {0, 0, 0};  ///< contact point - body centre, m
  double n[3] = {0, 0, 0};                            ///< unit normal from a to b
  double delta = 0, fn = 0, kn = 0, kt = 0;
  double ft[3] = {0, 0, 0};  ///< tangential force on a, N
};

/// The geometry of contact c at the last force update (its overlap, normal and forces) with the
/// branch between the present body centres (contact_branch), the arms (contact_arm) and the
/// tangents kn, kt of Eq. (6) (HertzMindlin::stiffness).
inline ContactGeometry contact_geometry(const Simulation& sim, const Contact& c) {
  ContactGeometry g;
  const auto& B = sim.bodies;
  const auto& S = sim.spheres;
  g.body_a = S.body[c.a];
  g.body_b = S.body[c.b];
  const Vector3 D = contact_branch(c, {B.x[g.body_a], B.y[g.body_a], B.z[g.body_a]},
                                   {B.x[g.body_b], B.y[g.body_b], B.z[g.body_b]}, sim.cell.length);
  double oa[3], ob[3];
  const Vector3 arm_a =
      contact_arm(S.radius[c.a] - 0.5 * c.delta, c.n, sphere_offset(S, B.clumps, c.a, oa));
  const Vector3 arm_b =
      contact_arm(-(S.radius[c.b] - 0.5 * c.delta), c.n, sphere_offset(S, B.clumps, c.b, ob));
  for (std::size_t k = 0; k < 3; ++k) {
    g.branch[k] = D[k];
    g.arm_a[k] = arm_a[k];
    g.arm_b[k] = arm_b[k];
    g.n[k] = c.n[k];
    g.ft[k] = c.ft[k];
  }
  g.delta = c.delta;
  g.fn = c.fn;
  if (c.delta > 0) {
    const ContactStiffness k =
        HertzMindlin(sim.material)
            .stiffness(HertzMindlin::effective_radius(S.radius[c.a], S.radius[c.b]), c.delta);
    g.kn = k.kn;
    g.kt = k.kt;
  }
  return g;
}

}  // namespace gapstiff::dem
