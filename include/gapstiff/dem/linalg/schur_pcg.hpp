/// @file
/// The Schur complement S = E - B^T K^-1 B of a symmetric positive (semi-)definite block matrix
/// [[K, B], [B^T, E]] (K block-sparse with 6x6 blocks, block_sparse.hpp; B six columns, one 6x6
/// block per block row; E 6x6) by preconditioned conjugate gradients on the six columns of
/// K X = B at once: SSOR (Eisenstat form) or block-Jacobi preconditioning, stopped by an estimate
/// of the energy-norm error instead of the residual. In the DEM's static probe (static_probe.hpp)
/// K = K_bb, B = K_be, E = K_ee of a contact network and S = V C, the relaxed elasticity tensor
/// times the cell volume.
///
/// Why energy: S is a quadratic quantity. For any approximation X of X* = K^-1 B the Galerkin form
///   S(X) = E - B^T X - X^T B + X^T K X = S + D^T K D,  D = X - X*,
/// exceeds the exact S by a positive semi-definite matrix of second order in D: the column error
/// in the energy norm, ||d_i||^2 = d_i^T K d_i, is exactly S(X)_ii - S_ii, and every entry is
/// bounded by Cauchy-Schwarz, |S(X)_ij - S_ij| <= sqrt(||d_i||^2 ||d_j||^2). CG minimises
/// ||d||_K over its Krylov space, and the decrease of ||d||^2 from iteration j to j+1 is
/// alpha_j r_j^T z_j (Hestenes-Stiefel; the delayed error estimate of Strakos and Tichy). The
/// solver sums that decrease over the last `window` iterations (about the error `window`
/// iterations ago, so an upper estimate of the present one; larger if the ratio of the last two
/// window sums says the decay is slow), and stops when that estimate is below `tolerance` x
/// S(X)_ii for every column (measured on a 2,500-fines network: the true error 2-40x below the
/// estimate). A residual test would demand ||r|| / ||b|| far below what S needs: on a 2,000-fines
/// network a relative residual of 1e-8 took 1,300-1,700 iterations of incomplete-Cholesky CG; the
/// energy test takes 30-50 block-Jacobi iterations for S to 1e-4 - 1e-6.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/linalg/block_sparse.hpp"
#include "gapstiff/elasticity.hpp"
#include "gapstiff/errors.hpp"

namespace gapstiff::dem::linalg {

enum class Preconditioner {
  ssor,         ///< symmetric block SOR (Eisenstat form); best in reverse Cuthill-McKee order
  block_jacobi  ///< each block row's 6x6 diagonal block
};

struct PcgSettings {
  double tolerance = 1e-4;  ///< relative energy-norm error of every column (see the file comment)
  int max_iterations = 5000;
  /// iterations summed by the delayed error estimate; 0: 5 for SSOR, 10 for block Jacobi. Against
  /// exact solves (DEM networks of 2,500 and 20,000 fines, tolerances 1e-3 - 1e-6) the estimate
  /// exceeded the true error 3.4-35x for SSOR with 5 and 3-13x for block Jacobi with 10, while
  /// block Jacobi with 4 or fewer and SSOR with 2 stopped above the tolerance.
  int window = 0;
  Preconditioner preconditioner = Preconditioner::ssor;
  double omega = 1.2;  ///< SSOR relaxation (1.0-1.2 measured best; 1.4 and 1.6 slower)
  Cancel cancel;       ///< polled once per iteration (cancel.hpp)
};

struct SchurPcgResult {
  BlockVector X;  ///< K^-1 B, per block row
  /// the Galerkin form S(X) = E - B^T X - X^T B + X^T K X (symmetric)
  Tangent6<double> schur = Tangent6<double>::Zero();
  int iterations = 0;
  /// max_i ||d_i||^2 / S(X)_ii, estimated (see the file comment)
  double error_estimate = std::numeric_limits<double>::infinity();
  bool converged = false;
};

namespace detail {

/// The stopping rule of both preconditioned solvers (see the file comment): per column the CG
/// energy decrease alpha_j rho_j summed over the last `window` iterations, raised when the ratio
/// of the last two window sums says the decay is slow, against tolerance x S(X)_ii.
class EnergyStopping {
 public:
  EnergyStopping(const Row6& rho0, const Tangent6<double>& E, int window, double tolerance)
      : e_diag_(E.diagonal().transpose()), window_(std::max(2, window)), tol_(tolerance) {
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
    Row6 b = beta(rho, rho_new);
    rho = rho_new;
    return b;
  }
  /// Records an iteration's decrease alpha_j rho_j and stops the columns that have converged.
  void record(const Row6& alpha, const Row6& rho) {
    decrease_.emplace_back(alpha.cwiseProduct(rho));
    solved_ += decrease_.back();
    const int k = static_cast<int>(decrease_.size()), w = window_;
    if (k < 2 * w) return;
    // the column energies S(X)_ii = E_ii - b_i^T x_i (Galerkin: x^T K x = b^T x, and
    // b^T x_k = sum_j alpha_j rho_j for CG started from zero)
    const Row6 energy = e_diag_ - solved_;
    const double emax = energy.maxCoeff();
    Row6 last = Row6::Zero(), before = Row6::Zero();
    for (int j = k - w; j < k; ++j) last += decrease_[static_cast<std::size_t>(j)];
    for (int j = k - 2 * w; j < k - w; ++j) before += decrease_[static_cast<std::size_t>(j)];
    constexpr double inf = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 6; ++i) {
      if (!active(i)) continue;
      // ||d_{k-w}||^2 = last + ||d_k||^2 >= ||d_k||^2, so `last` is about an upper bound once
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
  Row6 e_diag_;
  int window_;
  double tol_;
  std::vector<Row6> decrease_;
  Row6 solved_ = Row6::Zero();
  std::array<bool, 6> active_{true, true, true, true, true, true};
  Row6 column_error_ = Row6::Constant(std::numeric_limits<double>::infinity());
};

/// The Galerkin (variational) form S(X) = E - B^T X - X^T B + X^T K X (scratch: one block per
/// block row).
inline Tangent6<double> galerkin_schur(const BlockSymmetricMatrix& K, const BlockVector& B,
                                       const Tangent6<double>& E, const BlockVector& X,
                                       BlockVector& scratch) {
  K.multiply(X, scratch);
  Tangent6<double> BX = Tangent6<double>::Zero(), XKX = Tangent6<double>::Zero();
  for (std::size_t b = 0; b < K.size; ++b) {
    BX.noalias() += B[b].transpose() * X[b];
    XKX.noalias() += X[b].transpose() * scratch[b];
  }
  const Tangent6<double> S = E - BX - BX.transpose() + XKX;
  return 0.5 * (S + S.transpose());
}

/// D + diag(shift_t x 3, shift_r x 3): a diagonal block as the preconditioners invert it (a block
/// singular on its own, in the DEM a sphere with two contacts and a free spin, stays invertible).
inline Tangent6<double> shifted_block(Tangent6<double> D, std::array<double, 2> shift) {
  for (int i = 0; i < 6; ++i) D(i, i) += i < 3 ? shift[0] : shift[1];
  return D;
}

/// D^-1 of a symmetric block by LDLT, symmetrised; a failed one becomes a scaled identity.
inline Tangent6<double> block_inverse(const Tangent6<double>& D) {
  Tangent6<double> inv = Eigen::LDLT<Tangent6<double>>(D).solve(Tangent6<double>::Identity());
  if (!inv.allFinite())
    inv = Tangent6<double>::Identity() / std::max(D.diagonal().maxCoeff(), 1e-300);
  return 0.5 * (inv + inv.transpose());
}

/// The end of a solve: convergence, the estimate and the Galerkin form (scratch: one block per
/// block row).
inline void finish(SchurPcgResult& out, const EnergyStopping& stop, const BlockSymmetricMatrix& K,
                   const BlockVector& B, const Tangent6<double>& E, BlockVector& scratch) {
  out.converged = !stop.any_active();
  out.error_estimate = stop.error_estimate();
  out.schur = galerkin_schur(K, B, E, out.X, scratch);
}

inline void prefetch_block(const Tangent6<double>* x) {
#if defined(__GNUC__) || defined(__clang__)
  const char* c = reinterpret_cast<const char*>(x);
  for (std::size_t o = 0; o < sizeof(Tangent6<double>); o += 64) __builtin_prefetch(c + o);
  __builtin_prefetch(c + sizeof(Tangent6<double>) - 1);
#else
  (void)x;
#endif
}

}  // namespace detail

/// Six simultaneous block-Jacobi PCG solves of K X = B (K's diagonal already holding any
/// regularisation). The preconditioner inverts each diagonal block shifted by `precond_shift`
/// (first half, second half of its diagonal).
inline SchurPcgResult solve_schur_jacobi_pcg(const BlockSymmetricMatrix& K, const BlockVector& B,
                                             const Tangent6<double>& E,
                                             std::array<double, 2> precond_shift,
                                             const PcgSettings& st) {
  const std::size_t m = K.size;
  SchurPcgResult out;
  out.X.assign(m, Tangent6<double>::Zero());
  BlockVector Minv(m);
  for (std::size_t b = 0; b < m; ++b)
    Minv[b] = detail::block_inverse(detail::shifted_block(K.diag[b], precond_shift));
  BlockVector R = B, Z(m), P(m, Tangent6<double>::Zero()), Q(m);
  Row6 rho = Row6::Zero();
  for (std::size_t b = 0; b < m; ++b) {
    Z[b].noalias() = Minv[b] * R[b];
    rho += R[b].cwiseProduct(Z[b]).colwise().sum();
  }
  detail::EnergyStopping stop(rho, E, st.window > 0 ? st.window : 10, st.tolerance);
  Row6 beta = Row6::Zero();  // P = Z + P beta, applied in the first pass of the next iteration
  for (int it = 0; it < st.max_iterations && stop.any_active(); ++it) {
    // Q = K P and p^T K p per column, the direction update fused into the first pass
    // (the loops are memory-bound at scale: one pass fewer over P, Q per iteration)
    Row6 pq = Row6::Zero();
    for (std::size_t b = 0; b < m; ++b) {
      P[b] = Z[b] + P[b] * beta.asDiagonal();
      Q[b].noalias() = K.diag[b] * P[b];
      pq += P[b].cwiseProduct(Q[b]).colwise().sum();
    }
    pq += K.add_off_diagonal(P, Q);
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
    poll_cancel(st.cancel, "dem::linalg::solve_schur_jacobi_pcg");
  }
  detail::finish(out, stop, K, B, E, Q);
  return out;
}

namespace detail {
/// The block-diagonal scaling of the SSOR solver: per block row L_i^-1 with L_i L_i^T = D~_i =
/// (D_i + S_i) / omega (Cholesky), S_i = 0 where D_i alone is safely positive definite (every
/// pivot of its Cholesky factor at least 1e3 x the preconditioner shift) and the shift
/// diag(t, t, t, r, r, r) otherwise; and, for the shifted rows only, F_i = L_i^-1 S_i L_i^-T.
struct SsorScaling {
  BlockVector inverse_factor;                ///< L_i^-1 (lower triangular)
  std::vector<std::uint32_t> shifted;        ///< block rows with S_i != 0
  std::vector<Tangent6<double>> shift_term;  ///< F_i of those bodies, in the same order
};

inline SsorScaling ssor_scaling(const BlockSymmetricMatrix& K, std::array<double, 2> shift,
                                double omega) {
  SsorScaling out;
  out.inverse_factor.resize(K.size);
  const Tangent6<double> S = shifted_block(Tangent6<double>::Zero(), shift);
  const double safe = 1e3 * std::min(shift[0], shift[1]);
  for (std::size_t b = 0; b < K.size; ++b) {
    Eigen::LLT<Tangent6<double>> llt(K.diag[b] / omega);
    bool ok = llt.info() == Eigen::Success;
    if (ok) {
      const Tangent6<double>& L = llt.matrixLLT();
      for (int k = 0; k < 6 && ok; ++k) ok = omega * L(k, k) * L(k, k) >= safe;
    }
    if (!ok) llt.compute((K.diag[b] + S) / omega);
    Tangent6<double> inv = Tangent6<double>::Identity();
    if (llt.info() == Eigen::Success) {
      llt.matrixL().solveInPlace(inv);
    } else {  // not even the shifted block factors: a scaled identity
      inv /= std::sqrt(std::max(K.diag[b].diagonal().maxCoeff(), 1e-300) / omega);
    }
    if (!inv.allFinite()) inv = Tangent6<double>::Identity();
    out.inverse_factor[b] = inv.triangularView<Eigen::Lower>();
    if (!ok) {
      out.shifted.push_back(static_cast<std::uint32_t>(b));
      out.shift_term.emplace_back(inv * S * inv.transpose());
    }
  }
  return out;
}
}  // namespace detail

/// Six simultaneous SSOR-preconditioned CG solves of K X = B with Eisenstat's trick, so
/// that an iteration costs one backward and one forward block sweep instead of a product and two
/// sweeps, on the block-scaled system K' = L^-1 K L^-T (L L^T = D~ = (D + S) / omega per row,
/// see SsorScaling), whose preconditioner diagonal is the identity: no block products with D~ or
/// its inverse are left in the iteration (a third fewer products, and two block arrays less to
/// stream). With U' / L' = U'^T the blocks above / below the diagonal of K' and W = I + U', the
/// preconditioner is M = W^T W; CG runs on K^ = W^-T K' W^-1 unpreconditioned, and
/// K^ v = t + W^-T (v - (2 I - D') t) with t = W^-1 v and 2 I - D' = (2 - omega) I + F (F = 0 but
/// for the shifted rows). The energy norm of the transformed error equals that of X, and
/// b'^T x' = b^T x, so the energy decrease and the stopping rule are those of block Jacobi; X' is
/// updated with alpha t and X = L^-T X' at the end. The forward sweep runs over the rows of U'
/// (row i of U' is column i of L'), so the off-diagonal blocks are stored once.
/// Measured on one core against block Jacobi (tolerance 1e-4, each with its window) on DEM
/// networks: 2,500 fines 14 against 32 iterations, 0.65-0.9x the time; 20,000 fines 17 against 38
/// iterations, and the scaled form 0.82x the time of the unscaled one (same iterations and G).
/// The rows should be numbered in reverse Cuthill-McKee order (reverse_cuthill_mckee.hpp; the
/// static probe does): 1-2 iterations fewer and about 15 % cheaper sweeps.
inline SchurPcgResult solve_schur_ssor_pcg(const BlockSymmetricMatrix& K, const BlockVector& B,
                                           const Tangent6<double>& E,
                                           std::array<double, 2> precond_shift,
                                           const PcgSettings& st) {
  const std::size_t m = K.size, nc = K.pair.size();
  const double omega = st.omega;
  const detail::SsorScaling scaling = detail::ssor_scaling(K, precond_shift, omega);
  const BlockVector& Linv = scaling.inverse_factor;
  // the scaled blocks above the diagonal, row by row: U'_ij = L_i^-1 K_ij L_j^-T (j > i)
  std::vector<std::uint32_t> up_ptr(m + 1, 0), up_col(nc);
  BlockVector up(nc);
  for (const auto& p : K.pair) ++up_ptr[std::min(p[0], p[1]) + 1];
  for (std::size_t i = 0; i < m; ++i) up_ptr[i + 1] += up_ptr[i];
  {
    std::vector<std::uint32_t> fill(up_ptr.begin(), up_ptr.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto a = K.pair[c][0], b = K.pair[c][1];  // K_ab = off, K_ba = off^T
      const auto i = std::min(a, b), j = std::max(a, b);
      const Tangent6<double> K_ij_Lj =
          a < b ? Tangent6<double>(K.off[c] * Linv[j].transpose())
                : Tangent6<double>(K.off[c].transpose() * Linv[j].transpose());
      up_col[fill[i]] = j;
      up[fill[i]++].noalias() = Linv[i] * K_ij_Lj;
    }
  }
  const double two_minus_omega = 2.0 - omega;
  SchurPcgResult out;
  out.X.assign(m, Tangent6<double>::Zero());  // X' until the end
  BlockVector R(m), P(m, Tangent6<double>::Zero()), T(m), U(m);
  // r^ = W^-T b' (forward sweep over the rows of U'), b' = L^-1 B
  for (std::size_t i = 0; i < m; ++i) R[i].noalias() = Linv[i] * B[i];
  Row6 rho = Row6::Zero();
  for (std::size_t i = 0; i < m; ++i) {
    for (auto k = up_ptr[i]; k < up_ptr[i + 1]; ++k)
      R[up_col[k]].noalias() -= up[k].transpose() * R[i];
    rho += R[i].cwiseProduct(R[i]).colwise().sum();
  }
  detail::EnergyStopping stop(rho, E, st.window > 0 ? st.window : 5, st.tolerance);
  Row6 beta = Row6::Zero();
  // the sweeps prefetch a few rows ahead: without it the backward (descending) sweep ran 2-3x
  // slower than the forward one
  constexpr std::size_t ahead = 4;
  using detail::prefetch_block;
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
      Tangent6<double> t = P[i];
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
    poll_cancel(st.cancel, "dem::linalg::solve_schur_ssor_pcg");
  }
  for (std::size_t b = 0; b < m; ++b) {  // X = L^-T X'
    const Tangent6<double> x = out.X[b];
    out.X[b].noalias() = Linv[b].transpose() * x;
  }
  detail::finish(out, stop, K, B, E, T);
  return out;
}

/// The Schur complement S = E - B^T K^-1 B by six simultaneous preconditioned CG solves of
/// K X = B (K's diagonal already holding any regularisation), the preconditioner as `st` says;
/// `precond_shift` (first half, second half of the diagonal) is added to the diagonal blocks the
/// preconditioner inverts. Settings out of range: gapstiff::input_error naming the setting.
inline SchurPcgResult solve_schur_pcg(const BlockSymmetricMatrix& K, const BlockVector& B,
                                      const Tangent6<double>& E,
                                      std::array<double, 2> precond_shift,
                                      const PcgSettings& st = {}) {
  auto fail = [](const char* name, double value, const char* allowed) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw input_error("dem::linalg::solve_schur_pcg",
                      std::string(name) + " = " + text + "; allowed: " + allowed);
  };
  if (!(st.tolerance > 0.0 && st.tolerance < 1.0)) fail("tolerance", st.tolerance, "(0, 1)");
  if (st.preconditioner == Preconditioner::ssor && !(st.omega > 0.0 && st.omega < 2.0))
    fail("omega", st.omega, "(0, 2) (SSOR is positive definite only there)");
  return st.preconditioner == Preconditioner::ssor
             ? solve_schur_ssor_pcg(K, B, E, precond_shift, st)
             : solve_schur_jacobi_pcg(K, B, E, precond_shift, st);
}

}  // namespace gapstiff::dem::linalg
