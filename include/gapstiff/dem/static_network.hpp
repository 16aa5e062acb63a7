/// @file
/// The contact network of the static probe (static_probe.hpp) as a linear system in 6x6 body
/// blocks: per contact the element stiffness of Eq. (6)'s tangents in the unknowns of its two
/// bodies (u, theta) and the six macro-strain DOFs of the cell, assembled into K_bb (a
/// block-sparse symmetric matrix, linalg/block_sparse.hpp), K_be (one block per body) and K_ee.
/// The relaxed tensor C = (K_ee - K_eb K_bb^-1 K_be) / V is the Schur complement that
/// linalg/schur_pcg.hpp (iterative) or the direct solvers of static_probe.hpp compute.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

#include "gapstiff/dem/linalg/block_sparse.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/elasticity.hpp"

namespace gapstiff::dem {

namespace network_detail {

/// S(v) theta = v x theta.
inline Eigen::Matrix3d cross_matrix(const double* v) {
  Eigen::Matrix3d S;
  S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return S;
}

/// The stiffness of one contact in the unknowns [u_a, theta_a], [u_b, theta_b] and E (the Voigt
/// macro strain, engineering shear): Delta = B_a q_a + B_b q_b + B_e E with
/// B_a = [-I, S(r_a)], B_b = [I, -S(r_b)], (B_e E) = E D; f = K_c Delta with
/// K_c = kn n n^T + kt (I - n n^T) (Eq. 6 tangents), optionally minus the geometric term
/// fn / l (I - n n^T). The blocks are B_p^T K_c B_q (6x6 each), written out in 3x3 pieces with
/// S^T = -S (half the flops of the six dense products, which took 0.6 us per contact; a test
/// compares them with those products):
///   aa = [K, -K S_a; -(K S_a)^T, -S_a K S_a],  ab = [-K, K S_b; (K S_a)^T, S_a K S_b],
///   bb = [K, -K S_b; -(K S_b)^T, -S_b K S_b],  ae = [-K B_e; -S_a K B_e],  be = [K B_e; S_b K
///   B_e].
struct ContactElement {
  Tangent6<double> aa, ab, bb, ae, be, ee;
};

inline ContactElement contact_element(const ContactGeometry& g, double l, bool geometric) {
  const Eigen::Vector3d n(g.n[0], g.n[1], g.n[2]);
  const double kt = geometric ? g.kt - g.fn / l : g.kt;  // K_c = kt I + (kn - kt) n n^T
  Eigen::Matrix3d K = (g.kn - kt) * (n * n.transpose());
  K.diagonal().array() += kt;
  const Eigen::Matrix3d Sa = cross_matrix(g.arm_a), Sb = cross_matrix(g.arm_b);
  const Eigen::Matrix3d KSa = K * Sa, KSb = K * Sb;
  using M36 = Eigen::Matrix<double, 3, 6>;
  M36 Be = M36::Zero();
  const double* D = g.branch;
  Be(0, 0) = D[0];
  Be(1, 1) = D[1];
  Be(2, 2) = D[2];
  Be(1, 3) = 0.5 * D[2];
  Be(2, 3) = 0.5 * D[1];
  Be(0, 4) = 0.5 * D[2];
  Be(2, 4) = 0.5 * D[0];
  Be(0, 5) = 0.5 * D[1];
  Be(1, 5) = 0.5 * D[0];
  const M36 KBe = K * Be;
  ContactElement e;
  // B_a^T = [-I; -S_a], B_b^T = [I; S_b]
  e.aa << K, -KSa, -KSa.transpose(), -Sa * KSa;
  e.ab << -K, KSb, KSa.transpose(), Sa * KSb;
  e.bb << K, -KSb, -KSb.transpose(), -Sb * KSb;
  e.ae << -KBe, -Sa * KBe;
  e.be << KBe, Sb * KBe;
  e.ee.noalias() = Be.transpose() * KBe;
  return e;
}

}  // namespace network_detail

/// The network of the active bodies: K_bb (rows and columns of a body block: u (3), theta (3)),
/// K_be per body, K_ee, and the contact counts.
struct BlockNetwork {
  linalg::BlockSymmetricMatrix K;                   ///< K_bb: one block row per active body
  linalg::BlockVector kbe;                          ///< K_be, per body
  Tangent6<double> kee = Tangent6<double>::Zero();  ///< K_ee
  std::size_t contacts = 0, contacts_active = 0, sliding_contacts = 0;
};

/// Assembles the network of the active bodies (`index`: active number of each body, or -1).
inline BlockNetwork assemble_block_network(const Simulation& sim, const std::vector<char>& active,
                                           const std::vector<std::int64_t>& index, std::size_t m,
                                           bool geometric) {
  BlockNetwork N;
  N.K.size = m;
  N.K.diag.assign(m, Tangent6<double>::Zero());
  N.kbe.assign(m, Tangent6<double>::Zero());
  const auto& SB = sim.spheres.body;
  const auto& R = sim.spheres.radius;
  std::size_t touching = 0;
  for (const auto& c : sim.neighbors.pairs) touching += c.delta > 0.0;
  N.K.pair.reserve(touching);
  N.K.off.reserve(touching);
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0.0) continue;
    const auto a = SB[c.a], b = SB[c.b];
    if (a == b) continue;
    ++N.contacts;
    if (!active[a] || !active[b]) continue;
    ++N.contacts_active;
    N.sliding_contacts += c.sliding;
    const ContactGeometry g = contact_geometry(sim, c);
    const auto e = network_detail::contact_element(g, R[c.a] + R[c.b] - c.delta, geometric);
    const auto ia = static_cast<std::uint32_t>(index[a]), ib = static_cast<std::uint32_t>(index[b]);
    N.K.diag[ia] += e.aa;
    N.K.diag[ib] += e.bb;
    N.K.pair.push_back(std::array<std::uint32_t, 2>{ia, ib});
    N.K.off.push_back(e.ab);
    N.kbe[ia] += e.ae;
    N.kbe[ib] += e.be;
    N.kee += e.ee;
  }
  return N;
}

}  // namespace gapstiff::dem
