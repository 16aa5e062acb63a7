/// @file
/// The contact network of the static probe (issue 5) in 6x6 body blocks, and the solver that makes
/// the probe cheap: block-Jacobi preconditioned conjugate gradients on all six strain columns at
/// once, stopped by an estimate of the energy-norm error instead of the residual.
///
/// Why energy: the probe needs C = (K_ee - K_eb K_bb^-1 K_be) / V, a quadratic quantity. For any
/// approximation X of X* = K_bb^-1 K_be the Galerkin form
///   C(X) = (K_ee - K_eb X - X^T K_be + X^T K_bb X) / V = C + E^T K_bb E / V,  E = X - X*,
/// exceeds the exact tensor by a positive semi-definite matrix of second order in E: the column
/// error in the energy norm, ||e_i||^2 = e_i^T K_bb e_i, is exactly V (C(X)_ii - C_ii), and every
/// entry is bounded by Cauchy-Schwarz, |C(X)_ij - C_ij| <= sqrt(||e_i||^2 ||e_j||^2) / V. CG
/// minimises ||e||_K over its Krylov space, and the decrease of ||e||^2 from iteration j to j+1 is
/// alpha_j r_j^T z_j (Hestenes-Stiefel; the delayed error estimate of Strakos and Tichy). The
/// solver sums that decrease over the last `window` iterations (about the error `window`
/// iterations ago, so an upper estimate of the present one; larger if the ratio of the last two
/// window sums says the decay is slow), and stops when that estimate is below `tolerance` x
/// V C(X)_ii for every column (measured on 2,500 fines: the true error 2-40x below the estimate).
/// A residual test would demand ||r|| / ||b|| far below what the tensor needs: at 2,000 fines a
/// relative residual of 1e-8 took 1,300-1,700 iterations of incomplete-Cholesky CG; the energy
/// test takes 30-50 block-Jacobi iterations for a tensor to 1e-4 - 1e-6.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "gapstiff/dem/measure.hpp"

namespace gapstiff::dem {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

namespace static_detail {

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
/// fn / l (I - n n^T). The blocks are B_p^T K_c B_q (6x6 each).
struct ContactElement {
  Matrix6 aa, ab, bb, ae, be, ee;
};

inline ContactElement contact_element(const ContactGeometry& g, double l, bool geometric) {
  const Eigen::Vector3d n(g.n[0], g.n[1], g.n[2]);
  const Eigen::Matrix3d nn = n * n.transpose();
  const Eigen::Matrix3d Pt = Eigen::Matrix3d::Identity() - nn;
  Eigen::Matrix3d Kc = g.kn * nn + g.kt * Pt;
  if (geometric) Kc -= g.fn / l * Pt;
  using M36 = Eigen::Matrix<double, 3, 6>;
  M36 Ba, Bb, Be = M36::Zero();
  Ba << -Eigen::Matrix3d::Identity(), cross_matrix(g.arm_a);
  Bb << Eigen::Matrix3d::Identity(), -cross_matrix(g.arm_b);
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
  const M36 KBa = Kc * Ba, KBb = Kc * Bb, KBe = Kc * Be;
  ContactElement e;
  e.aa.noalias() = Ba.transpose() * KBa;
  e.ab.noalias() = Ba.transpose() * KBb;
  e.bb.noalias() = Bb.transpose() * KBb;
  e.ae.noalias() = Ba.transpose() * KBe;
  e.be.noalias() = Bb.transpose() * KBe;
  e.ee.noalias() = Be.transpose() * KBe;
  return e;
}

}  // namespace static_detail

/// K_bb in 6x6 blocks (one diagonal block per active body, one off-diagonal block per contact
/// between two bodies), K_be per body, K_ee. Rows and columns of a body block: u (3), theta (3).
struct BlockNetwork {
  std::size_t bodies = 0;                          ///< active bodies m
  std::vector<Matrix6> diag;                       ///< K_aa
  std::vector<std::array<std::uint32_t, 2>> pair;  ///< (a, b) of each off-diagonal block
  std::vector<Matrix6> off;                        ///< K_ab (K_ba = K_ab^T)
  std::vector<Matrix6> kbe;                        ///< K_ae, per body
  Matrix6 kee = Matrix6::Zero();
  std::size_t contacts = 0, contacts_active = 0, sliding_contacts = 0;
  /// Adds (shift_t, shift_t, shift_t, shift_r, shift_r, shift_r) to every diagonal block.
  void add_to_diagonal(double shift_t, double shift_r) {
    for (auto& D : diag)
      for (int i = 0; i < 6; ++i) D(i, i) += i < 3 ? shift_t : shift_r;
  }
  /// Mean translational and rotational diagonal entries of K_bb.
  [[nodiscard]] std::array<double, 2> mean_diagonal() const {
    double t = 0, r = 0;
    for (const auto& D : diag)
      for (int i = 0; i < 3; ++i) {
        t += D(i, i);
        r += D(i + 3, i + 3);
      }
    const double m = 3.0 * static_cast<double>(std::max<std::size_t>(1, diag.size()));
    return {t / m, r / m};
  }
  /// Y = K_bb X for six columns at once (X, Y per body: rows the body's DOFs, columns the RHS).
  /// (A matrix-free product from n, the arms and kn, kt per contact, half the flops, took the
  /// same 9-10 ms per product at 20,000 bodies on this project's machine, so the blocks stay.)
  void multiply(const std::vector<Matrix6>& X, std::vector<Matrix6>& Y) const {
    Y.resize(bodies);
    for (std::size_t b = 0; b < bodies; ++b) Y[b].noalias() = diag[b] * X[b];
    add_off_diagonal(X, Y);
  }
  /// Y += (K_bb - diagonal blocks) X; returns the column sums of X .* that product, i.e. the
  /// off-diagonal part of diag(X^T K_bb X) (each contact block counted for both of its bodies).
  Eigen::Matrix<double, 1, 6> add_off_diagonal(const std::vector<Matrix6>& X,
                                               std::vector<Matrix6>& Y) const {
    Eigen::Matrix<double, 1, 6> xkx = Eigen::Matrix<double, 1, 6>::Zero();
    for (std::size_t c = 0; c < off.size(); ++c) {
      const auto a = pair[c][0], b = pair[c][1];
      const Matrix6 KX = off[c] * X[b];
      Y[a] += KX;
      Y[b].noalias() += off[c].transpose() * X[a];
      xkx += X[a].cwiseProduct(KX).colwise().sum();  // x_a^T K_ab x_b = x_b^T K_ba x_a
    }
    return 2.0 * xkx;
  }
};

/// Assembles the network of the active bodies (`index`: active number of each body, or -1).
inline BlockNetwork assemble_block_network(const Simulation& sim, const std::vector<char>& active,
                                           const std::vector<std::int64_t>& index, std::size_t m,
                                           bool geometric) {
  BlockNetwork N;
  N.bodies = m;
  N.diag.assign(m, Matrix6::Zero());
  N.kbe.assign(m, Matrix6::Zero());
  const auto& SB = sim.spheres.body;
  const auto& R = sim.spheres.radius;
  std::size_t touching = 0;
  for (const auto& c : sim.neighbors.pairs) touching += c.delta > 0.0;
  N.pair.reserve(touching);
  N.off.reserve(touching);
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0.0) continue;
    const auto a = SB[c.a], b = SB[c.b];
    if (a == b) continue;
    ++N.contacts;
    if (!active[a] || !active[b]) continue;
    ++N.contacts_active;
    N.sliding_contacts += c.sliding;
    const ContactGeometry g = contact_geometry(sim, c);
    const auto e = static_detail::contact_element(g, R[c.a] + R[c.b] - c.delta, geometric);
    const auto ia = static_cast<std::uint32_t>(index[a]), ib = static_cast<std::uint32_t>(index[b]);
    N.diag[ia] += e.aa;
    N.diag[ib] += e.bb;
    N.pair.push_back(std::array<std::uint32_t, 2>{ia, ib});
    N.off.push_back(e.ab);
    N.kbe[ia] += e.ae;
    N.kbe[ib] += e.be;
    N.kee += e.ee;
  }
  return N;
}

struct NetworkPcgSettings {
  double tolerance = 1e-4;  ///< relative energy-norm error of every column (see the file comment)
  int max_iterations = 5000;
  int window = 10;  ///< iterations summed by the delayed error estimate
};

struct NetworkPcgResult {
  std::vector<Matrix6> X;               ///< K_bb^-1 K_be, per body
  Matrix6 C_times_V = Matrix6::Zero();  ///< the Galerkin form V C(X) (symmetric)
  int iterations = 0;
  double error_estimate = std::numeric_limits<double>::infinity();  ///< max_i ||e_i||^2 / (V C_ii)
  bool converged = false;
};

/// Six simultaneous block-Jacobi PCG solves of K_bb X = K_be (N's diagonal already holding any
/// regularisation). The preconditioner inverts each body's diagonal block shifted by
/// `precond_shift` (t, r) so that a block singular on its own (a sphere with two contacts has a
/// free spin) stays invertible.
inline NetworkPcgResult solve_network_pcg(const BlockNetwork& N,
                                          std::array<double, 2> precond_shift,
                                          const NetworkPcgSettings& st = {}) {
  const std::size_t m = N.bodies;
  NetworkPcgResult out;
  out.X.assign(m, Matrix6::Zero());
  using Row6 = Eigen::Matrix<double, 1, 6>;
  std::vector<Matrix6> Minv(m);
  for (std::size_t b = 0; b < m; ++b) {
    Matrix6 D = N.diag[b];
    for (int i = 0; i < 6; ++i) D(i, i) += i < 3 ? precond_shift[0] : precond_shift[1];
    Eigen::LDLT<Matrix6> ldlt(D);
    Minv[b] = ldlt.solve(Matrix6::Identity());
    if (!Minv[b].allFinite())
      Minv[b] = Matrix6::Identity() / std::max(D.diagonal().maxCoeff(), 1e-300);
  }
  auto column_dot = [m](const std::vector<Matrix6>& A, const std::vector<Matrix6>& B) {
    Row6 s = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) s += A[b].cwiseProduct(B[b]).colwise().sum();
    return s;
  };
  std::vector<Matrix6> R = N.kbe, Z(m), P(m, Matrix6::Zero()), Q(m);
  for (std::size_t b = 0; b < m; ++b) Z[b].noalias() = Minv[b] * R[b];
  Row6 rho = column_dot(R, Z);
  Row6 beta = Row6::Zero();  // P = Z + P beta, applied in the first pass of the next iteration
  const Row6 kee_diag = N.kee.diagonal().transpose();
  const int w = std::max(2, st.window);
  std::vector<Row6> decrease;  // alpha_j rho_j per iteration
  Row6 solved = Row6::Zero();  // their sum
  decrease.reserve(256);
  constexpr double inf = std::numeric_limits<double>::infinity();
  // columns still iterating (a zero right-hand side never does)
  std::array<bool, 6> active{true, true, true, true, true, true};
  auto any_active = [&active] {
    return std::any_of(active.begin(), active.end(), [](bool a) { return a; });
  };
  Row6 column_error = Row6::Constant(inf);
  for (int i = 0; i < 6; ++i)
    if (!(rho[i] > 0)) {
      active[static_cast<std::size_t>(i)] = false;
      column_error[i] = 0;
    }
  for (int it = 0; it < st.max_iterations && any_active(); ++it) {
    // Q = K_bb P and p^T K_bb p per column, the direction update fused into the first pass
    // (the loops are memory-bound at scale: one pass fewer over P, Q per iteration)
    Row6 pq = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {
      P[b] = Z[b] + P[b] * beta.asDiagonal();
      Q[b].noalias() = N.diag[b] * P[b];
      pq += P[b].cwiseProduct(Q[b]).colwise().sum();
    }
    pq += N.add_off_diagonal(P, Q);
    Row6 alpha;
    for (int i = 0; i < 6; ++i)
      alpha[i] = active[static_cast<std::size_t>(i)] && pq[i] > 0 ? rho[i] / pq[i] : 0.0;
    Row6 rho_new = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {  // one pass: the vectors are memory-bound at scale
      out.X[b].noalias() += P[b] * alpha.asDiagonal();
      R[b].noalias() -= Q[b] * alpha.asDiagonal();
      Z[b].noalias() = Minv[b] * R[b];
      rho_new += R[b].cwiseProduct(Z[b]).colwise().sum();
    }
    decrease.emplace_back(alpha.cwiseProduct(rho));
    solved += decrease.back();
    for (int i = 0; i < 6; ++i)
      beta[i] = active[static_cast<std::size_t>(i)] && rho[i] > 0 ? rho_new[i] / rho[i] : 0.0;
    rho = rho_new;
    out.iterations = it + 1;
    const int k = static_cast<int>(decrease.size());
    if (k < 2 * w) continue;
    // the column energies V C(X)_ii = K_ee,ii - b_i^T x_i (Galerkin: x^T K x = b^T x, and
    // b^T x_k = sum_j alpha_j rho_j for CG started from zero)
    const Row6 energy = kee_diag - solved;
    const double emax = energy.maxCoeff();
    Row6 last = Row6::Zero(), before = Row6::Zero();
    for (int j = k - w; j < k; ++j) last += decrease[static_cast<std::size_t>(j)];
    for (int j = k - 2 * w; j < k - w; ++j) before += decrease[static_cast<std::size_t>(j)];
    for (int i = 0; i < 6; ++i) {
      if (!active[static_cast<std::size_t>(i)]) continue;
      // ||e_{k-w}||^2 = last + ||e_k||^2 >= ||e_k||^2, so `last` is about an upper bound once
      // the decrease is itself decreasing (q < 0.9: not a plateau); a geometric decay q per
      // window would leave last q / (1 - q), which exceeds `last` for q > 1/2: the larger of the
      // two
      const double q = before[i] > 0 ? last[i] / before[i] : 1.0;
      const double left = q < 0.9 ? last[i] * std::max(1.0, q / (1.0 - q)) : inf;
      column_error[i] = left / std::max(energy[i], 1e-12 * emax);
      if (column_error[i] < st.tolerance) active[static_cast<std::size_t>(i)] = false;
    }
  }
  out.converged = !any_active();
  out.error_estimate = column_error.maxCoeff();
  // the Galerkin (variational) tensor: K_ee - B^T X - X^T B + X^T K X
  N.multiply(out.X, Q);
  Matrix6 BX = Matrix6::Zero(), XKX = Matrix6::Zero();
  for (std::size_t b = 0; b < m; ++b) {
    BX.noalias() += N.kbe[b].transpose() * out.X[b];
    XKX.noalias() += out.X[b].transpose() * Q[b];
  }
  out.C_times_V = N.kee - BX - BX.transpose() + XKX;
  out.C_times_V = 0.5 * (out.C_times_V + out.C_times_V.transpose());
  return out;
}

}  // namespace gapstiff::dem
