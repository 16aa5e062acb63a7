/// @file
/// A symmetric matrix of 6x6 blocks, stored by its diagonal blocks (one per block row) and one
/// block K_ab per stored pair (a, b) (K_ba = K_ab^T), with its products on six right-hand sides at
/// once. In the DEM it is the stiffness K_bb of a contact network (static_network.hpp): a block row
/// per body (three translations, three rotations), a pair per contact between two bodies.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "gapstiff/dem/large_pages.hpp"
#include "gapstiff/elasticity.hpp"

namespace gapstiff::dem::linalg {

/// A row of six values (one per right-hand side).
using Row6 = Eigen::Matrix<double, 1, 6>;
/// One 6x6 block per block row, in large pages (see large_pages.hpp).
using BlockVector = LargeVector<Tangent6<double>>;

struct BlockSymmetricMatrix {
  std::size_t size = 0;                            ///< block rows
  BlockVector diag;                                ///< the diagonal blocks K_aa
  LargeVector<std::array<std::uint32_t, 2>> pair;  ///< (a, b) of each stored off-diagonal block
  BlockVector off;                                 ///< K_ab (K_ba = K_ab^T)
  /// Adds (shift_t, shift_t, shift_t, shift_r, shift_r, shift_r) to every diagonal block (the
  /// first and the second half of a block's diagonal: a body's translations and rotations).
  void add_to_diagonal(double shift_t, double shift_r) {
    for (auto& D : diag)
      for (int i = 0; i < 6; ++i) D(i, i) += i < 3 ? shift_t : shift_r;
  }
  /// The means of the first three and of the last three diagonal entries of the blocks.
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
  /// Y = K X for six columns at once (X, Y per block row: rows the row's six unknowns, columns the
  /// right-hand sides). (A matrix-free product from the DEM's contacts, half the flops, took as
  /// long per product at 20,000 bodies, so the blocks stay.)
  void multiply(const BlockVector& X, BlockVector& Y) const {
    Y.resize(size);
    for (std::size_t b = 0; b < size; ++b) Y[b].noalias() = diag[b] * X[b];
    add_off_diagonal(X, Y);
  }
  /// Y += (K - diagonal blocks) X; returns the column sums of X .* that product, i.e. the
  /// off-diagonal part of diag(X^T K X) (each stored block counted for both of its rows).
  Row6 add_off_diagonal(const BlockVector& X, BlockVector& Y) const {
    Row6 xkx = Row6::Zero();
    for (std::size_t c = 0; c < off.size(); ++c) {
      const auto a = pair[c][0], b = pair[c][1];
      const Tangent6<double> KX = off[c] * X[b];
      Y[a] += KX;
      Y[b].noalias() += off[c].transpose() * X[a];
      xkx += X[a].cwiseProduct(KX).colwise().sum();  // x_a^T K_ab x_b = x_b^T K_ba x_a
    }
    return 2.0 * xkx;
  }
  /// The matrix as an Eigen sparse matrix (both triangles), for the direct solvers.
  [[nodiscard]] Eigen::SparseMatrix<double> to_sparse() const {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(36 * (diag.size() + 2 * off.size()));
    auto put = [&t](std::size_t rb, std::size_t cb, const Tangent6<double>& M, bool transpose) {
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) {
          const double v = transpose ? M(c, r) : M(r, c);
          if (v != 0.0)
            t.emplace_back(static_cast<int>(6 * rb) + r, static_cast<int>(6 * cb) + c, v);
        }
    };
    for (std::size_t b = 0; b < size; ++b) put(b, b, diag[b], false);
    for (std::size_t c = 0; c < off.size(); ++c) {
      put(pair[c][0], pair[c][1], off[c], false);
      put(pair[c][1], pair[c][0], off[c], true);
    }
    const auto n = static_cast<Eigen::Index>(6 * size);
    Eigen::SparseMatrix<double> K(n, n);
    K.setFromTriplets(t.begin(), t.end());
    return K;
  }
};

}  // namespace gapstiff::dem::linalg
