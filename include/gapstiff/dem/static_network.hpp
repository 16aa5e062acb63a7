/// @file
/// The contact network of the static probe (issue 5) in 6x6 body blocks, and the solver that makes
/// the probe cheap: SSOR (or block-Jacobi) preconditioned conjugate gradients on all six strain
/// columns at once, stopped by an estimate of the energy-norm error instead of the residual.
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
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "gapstiff/dem/large_pages.hpp"
#include "gapstiff/dem/measure.hpp"

namespace gapstiff::dem {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
/// Per-body (or per-contact) 6x6 blocks, in large pages (see large_pages.hpp).
using BlockVector = LargeVector<Matrix6>;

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
/// fn / l (I - n n^T). The blocks are B_p^T K_c B_q (6x6 each), written out in 3x3 pieces with
/// S^T = -S (half the flops of the six dense products, which took 0.6 us per contact; a test
/// compares them with those products):
///   aa = [K, -K S_a; -(K S_a)^T, -S_a K S_a],  ab = [-K, K S_b; (K S_a)^T, S_a K S_b],
///   bb = [K, -K S_b; -(K S_b)^T, -S_b K S_b],  ae = [-K B_e; -S_a K B_e],  be = [K B_e; S_b K
///   B_e].
struct ContactElement {
  Matrix6 aa, ab, bb, ae, be, ee;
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

}  // namespace static_detail

/// K_bb in 6x6 blocks (one diagonal block per active body, one off-diagonal block per contact
/// between two bodies), K_be per body, K_ee. Rows and columns of a body block: u (3), theta (3).
struct BlockNetwork {
  std::size_t bodies = 0;                          ///< active bodies m
  BlockVector diag;                                ///< K_aa
  LargeVector<std::array<std::uint32_t, 2>> pair;  ///< (a, b) of each off-diagonal block
  BlockVector off;                                 ///< K_ab (K_ba = K_ab^T)
  BlockVector kbe;                                 ///< K_ae, per body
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
  void multiply(const BlockVector& X, BlockVector& Y) const {
    Y.resize(bodies);
    for (std::size_t b = 0; b < bodies; ++b) Y[b].noalias() = diag[b] * X[b];
    add_off_diagonal(X, Y);
  }
  /// Y += (K_bb - diagonal blocks) X; returns the column sums of X .* that product, i.e. the
  /// off-diagonal part of diag(X^T K_bb X) (each contact block counted for both of its bodies).
  Eigen::Matrix<double, 1, 6> add_off_diagonal(const BlockVector& X, BlockVector& Y) const {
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

enum class NetworkPreconditioner {
  ssor,         ///< symmetric block SOR in reverse Cuthill-McKee order (Eisenstat form)
  block_jacobi  ///< each body's 6x6 diagonal block
};

struct NetworkPcgSettings {
  double tolerance = 1e-4;  ///< relative energy-norm error of every column (see the file comment)
  int max_iterations = 5000;
  /// iterations summed by the delayed error estimate; 0: 5 for SSOR, 10 for block Jacobi. Against
  /// exact solves (2,500 and 20,000 fines, tolerances 1e-3 - 1e-6) the estimate exceeded the true
  /// error 3.4-35x for SSOR with 5 and 3-13x for block Jacobi with 10, while block Jacobi with 4
  /// or fewer and SSOR with 2 stopped above the tolerance.
  int window = 0;
  NetworkPreconditioner preconditioner = NetworkPreconditioner::ssor;
  double omega = 1.2;  ///< SSOR relaxation (1.0-1.2 measured best; 1.4 and 1.6 slower)
};

struct NetworkPcgResult {
  BlockVector X;                        ///< K_bb^-1 K_be, per body
  Matrix6 C_times_V = Matrix6::Zero();  ///< the Galerkin form V C(X) (symmetric)
  int iterations = 0;
  double error_estimate = std::numeric_limits<double>::infinity();  ///< max_i ||e_i||^2 / (V C_ii)
  bool converged = false;
};

namespace static_detail {

using Row6 = Eigen::Matrix<double, 1, 6>;

/// The stopping rule of both preconditioned solvers (see the file comment): per column the CG
/// energy decrease alpha_j rho_j summed over the last `window` iterations, raised when the ratio
/// of the last two window sums says the decay is slow, against tolerance x V C(X)_ii.
class EnergyStopping {
 public:
  EnergyStopping(const Row6& rho0, const Matrix6& kee, int window, double tolerance)
      : kee_diag_(kee.diagonal().transpose()), window_(std::max(2, window)), tol_(tolerance) {
    decrease_.reserve(256);
    for (int i = 0; i < 6; ++i)
      if (!(rho0[i] > 0)) {  // a zero right-hand side never iterates
        active_[static_cast<std::size_t>(i)] = false;
        column_error_[i] = 0;
      }
  }
  [[nodiscard]] bool active(int i) const { return active_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] bool any_active() const {
    return std::any_of(active_.begin(), active_.end(), [](bool a) { return a; });
  }
  [[nodiscard]] double error_estimate() const { return column_error_.maxCoeff(); }
  /// alpha per column of the new iterate (0 for stopped columns) and pq = p^T K p
  [[nodiscard]] Row6 step(const Row6& rho, const Row6& pq) const {
    Row6 alpha;
    for (int i = 0; i < 6; ++i) alpha[i] = active(i) && pq[i] > 0 ? rho[i] / pq[i] : 0.0;
    return alpha;
  }
  /// beta per column for the next direction
  [[nodiscard]] Row6 beta(const Row6& rho, const Row6& rho_new) const {
    Row6 b;
    for (int i = 0; i < 6; ++i) b[i] = active(i) && rho[i] > 0 ? rho_new[i] / rho[i] : 0.0;
    return b;
  }
  /// Ends an iteration: records it (see record), returns beta for the next direction and moves
  /// rho to rho_new.
  Row6 advance(const Row6& alpha, Row6& rho, const Row6& rho_new) {
    record(alpha, rho);
    const Row6 b = beta(rho, rho_new);
    rho = rho_new;
    return b;
  }
  /// Records an iteration's decrease alpha_j rho_j and stops the columns that have converged.
  void record(const Row6& alpha, const Row6& rho) {
    decrease_.emplace_back(alpha.cwiseProduct(rho));
    solved_ += decrease_.back();
    const int k = static_cast<int>(decrease_.size()), w = window_;
    if (k < 2 * w) return;
    // the column energies V C(X)_ii = K_ee,ii - b_i^T x_i (Galerkin: x^T K x = b^T x, and
    // b^T x_k = sum_j alpha_j rho_j for CG started from zero)
    const Row6 energy = kee_diag_ - solved_;
    const double emax = energy.maxCoeff();
    Row6 last = Row6::Zero(), before = Row6::Zero();
    for (int j = k - w; j < k; ++j) last += decrease_[static_cast<std::size_t>(j)];
    for (int j = k - 2 * w; j < k - w; ++j) before += decrease_[static_cast<std::size_t>(j)];
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 6; ++i) {
      if (!active(i)) continue;
      // ||e_{k-w}||^2 = last + ||e_k||^2 >= ||e_k||^2, so `last` is about an upper bound once
      // the decrease is itself decreasing (q < 0.9: not a plateau); a geometric decay q per
      // window would leave last q / (1 - q), which exceeds `last` for q > 1/2: the larger of the
      // two
      const double q = before[i] > 0 ? last[i] / before[i] : 1.0;
      const double left = q < 0.9 ? last[i] * std::max(1.0, q / (1.0 - q)) : inf;
      column_error_[i] = left / std::max(energy[i], 1e-12 * emax);
      if (column_error_[i] < tol_) active_[static_cast<std::size_t>(i)] = false;
    }
  }

 private:
  Row6 kee_diag_;
  int window_;
  double tol_;
  std::vector<Row6> decrease_;
  Row6 solved_ = Row6::Zero();
  std::array<bool, 6> active_{true, true, true, true, true, true};
  Row6 column_error_ = Row6::Constant(std::numeric_limits<double>::infinity());
};

/// The Galerkin (variational) tensor V C(X) = K_ee - B^T X - X^T B + X^T K X (scratch: m blocks).
inline Matrix6 galerkin_times_volume(const BlockNetwork& N, const BlockVector& X,
                                     BlockVector& scratch) {
  N.multiply(X, scratch);
  Matrix6 BX = Matrix6::Zero(), XKX = Matrix6::Zero();
  for (std::size_t b = 0; b < N.bodies; ++b) {
    BX.noalias() += N.kbe[b].transpose() * X[b];
    XKX.noalias() += X[b].transpose() * scratch[b];
  }
  const Matrix6 C = N.kee - BX - BX.transpose() + XKX;
  return 0.5 * (C + C.transpose());
}

/// D + diag(shift_t x 3, shift_r x 3): a body's block as the preconditioners invert it (a block
/// singular on its own, a sphere with two contacts has a free spin, stays invertible).
inline Matrix6 shifted_block(Matrix6 D, std::array<double, 2> shift) {
  for (int i = 0; i < 6; ++i) D(i, i) += i < 3 ? shift[0] : shift[1];
  return D;
}

/// D^-1 of a symmetric block by LDLT, symmetrised; a failed one becomes a scaled identity.
inline Matrix6 block_inverse(const Matrix6& D) {
  Matrix6 inv = Eigen::LDLT<Matrix6>(D).solve(Matrix6::Identity());
  if (!inv.allFinite()) inv = Matrix6::Identity() / std::max(D.diagonal().maxCoeff(), 1e-300);
  return 0.5 * (inv + inv.transpose());
}

/// The end of a solve: convergence, the estimate and the Galerkin tensor (scratch: m blocks).
inline void finish(NetworkPcgResult& out, const EnergyStopping& stop, const BlockNetwork& N,
                   BlockVector& scratch) {
  out.converged = !stop.any_active();
  out.error_estimate = stop.error_estimate();
  out.C_times_V = galerkin_times_volume(N, out.X, scratch);
}

inline void prefetch_block(const Matrix6* x) {
#if defined(__GNUC__) || defined(__clang__)
  const char* c = reinterpret_cast<const char*>(x);
  for (std::size_t o = 0; o < sizeof(Matrix6); o += 64) __builtin_prefetch(c + o);
  __builtin_prefetch(c + sizeof(Matrix6) - 1);
#else
  (void)x;
#endif
}

}  // namespace static_detail

/// Reverse Cuthill-McKee order of a contact graph of m bodies (`order[new] = old`): neighbours
/// get near numbers, so the SSOR sweeps read the blocks they have just written from cache.
template <class Pairs>
std::vector<std::uint32_t> reverse_cuthill_mckee(std::size_t m, const Pairs& pairs) {
  std::vector<std::uint32_t> ptr(m + 1, 0), adj(2 * pairs.size());
  for (const auto& p : pairs) {
    ++ptr[p[0] + 1];
    ++ptr[p[1] + 1];
  }
  for (std::size_t i = 0; i < m; ++i) ptr[i + 1] += ptr[i];
  std::vector<std::uint32_t> fill(ptr.begin(), ptr.end() - 1);
  for (const auto& p : pairs) {
    adj[fill[p[0]]++] = p[1];
    adj[fill[p[1]]++] = p[0];
  }
  auto degree = [&ptr](std::uint32_t i) { return ptr[i + 1] - ptr[i]; };
  // bodies by degree: each component starts from its unnumbered body of least degree
  std::vector<std::uint32_t> by_degree(m);
  for (std::size_t i = 0; i < m; ++i) by_degree[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(by_degree.begin(), by_degree.end(),
                   [&degree](std::uint32_t a, std::uint32_t b) { return degree(a) < degree(b); });
  std::vector<char> seen(m, 0);
  std::vector<std::uint32_t> order, next;
  order.reserve(m);
  for (const std::uint32_t start : by_degree) {
    if (seen[start]) continue;
    std::size_t head = order.size();
    order.push_back(start);
    seen[start] = 1;
    while (head < order.size()) {
      const std::uint32_t v = order[head++];
      next.clear();
      for (auto k = ptr[v]; k < ptr[v + 1]; ++k)
        if (!seen[adj[k]]) {
          seen[adj[k]] = 1;
          next.push_back(adj[k]);
        }
      std::sort(next.begin(), next.end(),
                [&degree](std::uint32_t a, std::uint32_t b) { return degree(a) < degree(b); });
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  std::reverse(order.begin(), order.end());
  return order;
}

/// Six simultaneous block-Jacobi PCG solves of K_bb X = K_be (N's diagonal already holding any
/// regularisation). The preconditioner inverts each body's diagonal block shifted by
/// `precond_shift` (t, r).
inline NetworkPcgResult solve_network_jacobi_pcg(const BlockNetwork& N,
                                                 std::array<double, 2> precond_shift,
                                                 const NetworkPcgSettings& st) {
  using static_detail::Row6;
  const std::size_t m = N.bodies;
  NetworkPcgResult out;
  out.X.assign(m, Matrix6::Zero());
  BlockVector Minv(m);
  for (std::size_t b = 0; b < m; ++b)
    Minv[b] = static_detail::block_inverse(static_detail::shifted_block(N.diag[b], precond_shift));
  BlockVector R = N.kbe, Z(m), P(m, Matrix6::Zero()), Q(m);
  Row6 rho = Row6::Zero();
  for (std::size_t b = 0; b < m; ++b) {
    Z[b].noalias() = Minv[b] * R[b];
    rho += R[b].cwiseProduct(Z[b]).colwise().sum();
  }
  static_detail::EnergyStopping stop(rho, N.kee, st.window > 0 ? st.window : 10, st.tolerance);
  Row6 beta = Row6::Zero();  // P = Z + P beta, applied in the first pass of the next iteration
  for (int it = 0; it < st.max_iterations && stop.any_active(); ++it) {
    // Q = K_bb P and p^T K_bb p per column, the direction update fused into the first pass
    // (the loops are memory-bound at scale: one pass fewer over P, Q per iteration)
    Row6 pq = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {
      P[b] = Z[b] + P[b] * beta.asDiagonal();
      Q[b].noalias() = N.diag[b] * P[b];
      pq += P[b].cwiseProduct(Q[b]).colwise().sum();
    }
    pq += N.add_off_diagonal(P, Q);
    const Row6 alpha = stop.step(rho, pq);
    Row6 rho_new = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {  // one pass: the vectors are memory-bound at scale
      out.X[b].noalias() += P[b] * alpha.asDiagonal();
      R[b].noalias() -= Q[b] * alpha.asDiagonal();
      Z[b].noalias() = Minv[b] * R[b];
      rho_new += R[b].cwiseProduct(Z[b]).colwise().sum();
    }
    beta = stop.advance(alpha, rho, rho_new);
    out.iterations = it + 1;
  }
  static_detail::finish(out, stop, N, Q);
  return out;
}

namespace static_detail {
/// The block-diagonal scaling of the SSOR solver: per body L_i^-1 with L_i L_i^T = D~_i =
/// (D_i + S_i) / omega (Cholesky), S_i = 0 where D_i alone is safely positive definite (every
/// pivot of its Cholesky factor at least 1e3 x the preconditioner shift) and the shift
/// diag(t, t, t, r, r, r) otherwise; and, for the shifted bodies only, F_i = L_i^-1 S_i L_i^-T.
struct SsorScaling {
  BlockVector inverse_factor;          ///< L_i^-1 (lower triangular)
  std::vector<std::uint32_t> shifted;  ///< bodies with S_i != 0
  std::vector<Matrix6> shift_term;     ///< F_i of those bodies, in the same order
};

inline SsorScaling ssor_scaling(const BlockNetwork& N, std::array<double, 2> shift, double omega) {
  SsorScaling out;
  out.inverse_factor.resize(N.bodies);
  const Matrix6 S = shifted_block(Matrix6::Zero(), shift);
  const double safe = 1e3 * std::min(shift[0], shift[1]);
  for (std::size_t b = 0; b < N.bodies; ++b) {
    Eigen::LLT<Matrix6> llt(N.diag[b] / omega);
    bool ok = llt.info() == Eigen::Success;
    if (ok) {
      const Matrix6& L = llt.matrixLLT();
      for (int k = 0; k < 6 && ok; ++k) ok = omega * L(k, k) * L(k, k) >= safe;
    }
    if (!ok) llt.compute((N.diag[b] + S) / omega);
    Matrix6 inv = Matrix6::Identity();
    if (llt.info() == Eigen::Success) {
      llt.matrixL().solveInPlace(inv);
    } else {  // not even the shifted block factors: a scaled identity
      inv /= std::sqrt(std::max(N.diag[b].diagonal().maxCoeff(), 1e-300) / omega);
    }
    if (!inv.allFinite()) inv = Matrix6::Identity();
    out.inverse_factor[b] = inv.triangularView<Eigen::Lower>();
    if (!ok) {
      out.shifted.push_back(static_cast<std::uint32_t>(b));
      out.shift_term.emplace_back(inv * S * inv.transpose());
    }
  }
  return out;
}
}  // namespace static_detail

/// Six simultaneous SSOR-preconditioned CG solves of K_bb X = K_be with Eisenstat's trick, so
/// that an iteration costs one backward and one forward block sweep instead of a product and two
/// sweeps, on the block-scaled system K' = L^-1 K L^-T (L L^T = D~ = (D + S) / omega per body,
/// see SsorScaling), whose preconditioner diagonal is the identity: no block products with D~ or
/// its inverse are left in the iteration (a third fewer products, and two block arrays less to
/// stream). With U' / L' = U'^T the blocks above / below the diagonal of K' and W = I + U', the
/// preconditioner is M = W^T W; CG runs on K^ = W^-T K' W^-1 unpreconditioned, and
/// K^ v = t + W^-T (v - (2 I - D') t) with t = W^-1 v and 2 I - D' = (2 - omega) I + F (F = 0 but
/// for the shifted bodies). The energy norm of the transformed error equals that of X, and
/// b'^T x' = b^T x, so the energy decrease and the stopping rule are those of block Jacobi; X' is
/// updated with alpha t and X = L^-T X' at the end. The forward sweep runs over the rows of U'
/// (row i of U' is column i of L'), so the off-diagonal blocks are stored once.
/// Measured on one core against block Jacobi (tolerance 1e-4, each with its window): 2,500 fines
/// 14 against 32 iterations, 0.65-0.9x the time; 20,000 fines 17 against 38 iterations, and the
/// scaled form 0.82x the time of the unscaled one (same iterations and G). The bodies should be
/// numbered in reverse Cuthill-McKee order (the static probe does): 1-2 iterations fewer and
/// about 15 % cheaper sweeps.
inline NetworkPcgResult solve_network_ssor_pcg(const BlockNetwork& N,
                                               std::array<double, 2> precond_shift,
                                               const NetworkPcgSettings& st) {
  using static_detail::Row6;
  const std::size_t m = N.bodies, nc = N.pair.size();
  const double omega = st.omega;
  const static_detail::SsorScaling scaling = static_detail::ssor_scaling(N, precond_shift, omega);
  const BlockVector& Linv = scaling.inverse_factor;
  // the scaled blocks above the diagonal, row by row: U'_ij = L_i^-1 K_ij L_j^-T (j > i)
  std::vector<std::uint32_t> up_ptr(m + 1, 0), up_col(nc);
  BlockVector up(nc);
  for (const auto& p : N.pair) ++up_ptr[std::min(p[0], p[1]) + 1];
  for (std::size_t i = 0; i < m; ++i) up_ptr[i + 1] += up_ptr[i];
  {
    std::vector<std::uint32_t> fill(up_ptr.begin(), up_ptr.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto a = N.pair[c][0], b = N.pair[c][1];  // K_ab = off, K_ba = off^T
      const auto i = std::min(a, b), j = std::max(a, b);
      const Matrix6 K_ij_Lj = a < b ? Matrix6(N.off[c] * Linv[j].transpose())
                                    : Matrix6(N.off[c].transpose() * Linv[j].transpose());
      up_col[fill[i]] = j;
      up[fill[i]++].noalias() = Linv[i] * K_ij_Lj;
    }
  }
  const double two_minus_omega = 2.0 - omega;
  NetworkPcgResult out;
  out.X.assign(m, Matrix6::Zero());  // X' until the end
  BlockVector R(m), P(m, Matrix6::Zero()), T(m), U(m);
  // r^ = W^-T b' (forward sweep over the rows of U'), b' = L^-1 K_be
  for (std::size_t i = 0; i < m; ++i) R[i].noalias() = Linv[i] * N.kbe[i];
  Row6 rho = Row6::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    for (auto k = up_ptr[i]; k < up_ptr[i + 1]; ++k)
      R[up_col[k]].noalias() -= up[k].transpose() * R[i];
    rho += R[i].cwiseProduct(R[i]).colwise().sum();
  }
  static_detail::EnergyStopping stop(rho, N.kee, st.window > 0 ? st.window : 5, st.tolerance);
  Row6 beta = Row6::Zero();
  // the sweeps prefetch a few rows ahead: without it the backward (descending) sweep ran 2-3x
  // slower than the forward one on this project's machine
  constexpr std::size_t ahead = 4;
  using static_detail::prefetch_block;
  for (int it = 0; it < st.max_iterations && stop.any_active(); ++it) {
    // backward sweep: p^ = r^ + p^ beta; t = W^-1 p^; u = p^ - (2 - omega) t (- F t)
    for (std::size_t n = 0; n < m; ++n) {
      const std::size_t i = m - 1 - n;
      if (n + ahead < m) {
        const std::size_t f = i - ahead;
        for (const BlockVector* v : {&R, &P, &T, &U}) prefetch_block(&(*v)[f]);
        for (auto k = up_ptr[f]; k < up_ptr[f + 1]; ++k) prefetch_block(&up[k]);
      }
      P[i] = R[i] + P[i] * beta.asDiagonal();
      Matrix6 t = P[i];
      for (auto k = up_ptr[i]; k < up_ptr[i + 1]; ++k) t.noalias() -= up[k] * T[up_col[k]];
      T[i] = t;
      U[i] = P[i] - two_minus_omega * t;
    }
    for (std::size_t k = 0; k < scaling.shifted.size(); ++k) {
      const std::uint32_t i = scaling.shifted[k];
      U[i].noalias() -= scaling.shift_term[k] * T[i];
    }
    // forward sweep: u = W^-T u (column form: row i of U' scatters into the later rows);
    // q^ = t + u; p^T q^
    Row6 pq = Row6::Zero();
    for (std::size_t i = 0; i < m; ++i) {
      if (i + ahead < m) {
        const std::size_t f = i + ahead;
        for (const BlockVector* v : {&U, &P, &T}) prefetch_block(&(*v)[f]);
        for (auto k = up_ptr[f]; k < up_ptr[f + 1]; ++k) prefetch_block(&up[k]);
      }
      for (auto k = up_ptr[i]; k < up_ptr[i + 1]; ++k)
        U[up_col[k]].noalias() -= up[k].transpose() * U[i];
      pq += P[i].cwiseProduct(T[i] + U[i]).colwise().sum();
    }
    const Row6 alpha = stop.step(rho, pq);
    Row6 rho_new = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {
      out.X[b].noalias() += T[b] * alpha.asDiagonal();
      R[b].noalias() -= (T[b] + U[b]) * alpha.asDiagonal();
      rho_new += R[b].cwiseProduct(R[b]).colwise().sum();
    }
    beta = stop.advance(alpha, rho, rho_new);
    out.iterations = it + 1;
  }
  for (std::size_t b = 0; b < m; ++b) {  // X = L^-T X'
    const Matrix6 x = out.X[b];
    out.X[b].noalias() = Linv[b].transpose() * x;
  }
  static_detail::finish(out, stop, N, T);
  return out;
}

/// Six simultaneous preconditioned CG solves of K_bb X = K_be (N's diagonal already holding any
/// regularisation), the preconditioner as `st` says; `precond_shift` (t, r) is added to the
/// diagonal blocks the preconditioner inverts.
inline NetworkPcgResult solve_network_pcg(const BlockNetwork& N,
                                          std::array<double, 2> precond_shift,
                                          const NetworkPcgSettings& st = {}) {
  auto fail = [](const char* name, double value, const char* allowed) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw std::invalid_argument("dem::solve_network_pcg: " + std::string(name) + " = " + text +
                                "; allowed: " + allowed);
  };
  if (!(st.tolerance > 0.0 && st.tolerance < 1.0)) fail("tolerance", st.tolerance, "(0, 1)");
  if (st.preconditioner == NetworkPreconditioner::ssor && !(st.omega > 0.0 && st.omega < 2.0))
    fail("omega", st.omega, "(0, 2) (SSOR is positive definite only there)");
  return st.preconditioner == NetworkPreconditioner::ssor
             ? solve_network_ssor_pcg(N, precond_shift, st)
             : solve_network_jacobi_pcg(N, precond_shift, st);
}

}  // namespace gapstiff::dem
