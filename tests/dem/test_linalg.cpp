// The DEM's linear algebra on small systems with known answers, without a simulation: the
// block-sparse symmetric matrix against its dense form, the Schur complement by PCG (both
// preconditioners) against a closed form and a dense factorisation, and the reverse
// Cuthill-McKee ordering.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "gapstiff/dem/linalg/block_sparse.hpp"
#include "gapstiff/dem/linalg/reverse_cuthill_mckee.hpp"
#include "gapstiff/dem/linalg/schur_pcg.hpp"

using namespace gapstiff::dem;
using M6 = gapstiff::Tangent6<double>;

namespace {

/// A symmetric positive definite block matrix of m block rows with the given pairs: random
/// off-diagonal blocks, diagonal blocks made dominant (so K is SPD), and its dense form.
struct Example {
  linalg::BlockSymmetricMatrix K;
  Eigen::MatrixXd dense;
};

Example random_example(std::size_t m, const std::vector<std::array<std::uint32_t, 2>>& pairs,
                       std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  Example x;
  x.K.size = m;
  x.K.diag.assign(m, M6::Zero());
  const auto n = static_cast<Eigen::Index>(6 * m);
  x.dense = Eigen::MatrixXd::Zero(n, n);
  for (const auto& p : pairs) {
    M6 B;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) B(i, j) = N(rng);
    x.K.pair.push_back(p);
    x.K.off.push_back(B);
    x.dense.block<6, 6>(6 * p[0], 6 * p[1]) = B;
    x.dense.block<6, 6>(6 * p[1], 6 * p[0]) = B.transpose();
  }
  for (std::size_t b = 0; b < m; ++b) {
    M6 A;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) A(i, j) = N(rng);
    M6 D = A * A.transpose();
    // dominance: every row's off-diagonal sum below its diagonal
    const auto r = static_cast<Eigen::Index>(6 * b);
    for (int i = 0; i < 6; ++i) {
      const double row = x.dense.row(r + i).cwiseAbs().sum() + D.row(i).cwiseAbs().sum();
      D(i, i) += row + 1.0;
    }
    x.K.diag[b] = D;
    x.dense.block<6, 6>(r, r) = D;
  }
  return x;
}

linalg::BlockVector random_blocks(std::size_t m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  linalg::BlockVector X(m);
  for (auto& b : X)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) b(i, j) = N(rng);
  return X;
}

Eigen::MatrixXd stacked(const linalg::BlockVector& X) {
  Eigen::MatrixXd s(static_cast<Eigen::Index>(6 * X.size()), 6);
  for (std::size_t b = 0; b < X.size(); ++b)
    s.block<6, 6>(static_cast<Eigen::Index>(6 * b), 0) = X[b];
  return s;
}

const std::vector<std::array<std::uint32_t, 2>> ring{{0, 1}, {1, 2}, {3, 2}, {3, 0}, {0, 2}};

}  // namespace

TEST_CASE("Block-sparse symmetric matrix: products, sparse form and diagonal as the dense matrix") {
  const Example x = random_example(4, ring, 3);
  const linalg::BlockVector X = random_blocks(4, 4);
  linalg::BlockVector Y;
  x.K.multiply(X, Y);
  const Eigen::MatrixXd ref = x.dense * stacked(X);
  CHECK((stacked(Y) - ref).cwiseAbs().maxCoeff() < 1e-12 * ref.cwiseAbs().maxCoeff());
  // add_off_diagonal: Y += the off-diagonal part, and the off-diagonal part of diag(X^T K X)
  linalg::BlockVector Z(4, M6::Zero());
  const linalg::Row6 xkx = x.K.add_off_diagonal(X, Z);
  Eigen::MatrixXd off = x.dense;
  for (int b = 0; b < 4; ++b) off.block<6, 6>(6 * b, 6 * b).setZero();
  const Eigen::MatrixXd offX = off * stacked(X);
  CHECK((stacked(Z) - offX).cwiseAbs().maxCoeff() < 1e-12 * offX.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd q = stacked(X).transpose() * offX;
  for (int i = 0; i < 6; ++i) CHECK(xkx[i] == Approx(q(i, i)).epsilon(1e-12));
  // the sparse form is the dense matrix, both triangles
  CHECK((Eigen::MatrixXd(x.K.to_sparse()) - x.dense).cwiseAbs().maxCoeff() == 0.0);
  // mean diagonal halves, then a shift of each half
  linalg::BlockSymmetricMatrix K = x.K;
  const auto [t, r] = K.mean_diagonal();
  double et = 0, er = 0;
  for (int i = 0; i < 24; ++i) (i % 6 < 3 ? et : er) += x.dense(i, i) / 12.0;
  CHECK(t == Approx(et).epsilon(1e-14));
  CHECK(r == Approx(er).epsilon(1e-14));
  K.add_to_diagonal(2.0, 5.0);
  for (int b = 0; b < 4; ++b)
    for (int i = 0; i < 6; ++i)
      CHECK(K.diag[static_cast<std::size_t>(b)](i, i) ==
            x.K.diag[static_cast<std::size_t>(b)](i, i) + (i < 3 ? 2.0 : 5.0));
}

TEST_CASE("Schur PCG: a block-diagonal system gives the closed form E - sum_b B_b^T D_b^-1 B_b") {
  // K = diag(D_b), D_b = (b + 1) diag(2, 2, 2, 3, 3, 3); B_b = I; E = 10 I:
  // S = E - sum_b D_b^-1 = diag(10 - H / 2 (x 3), 10 - H / 3 (x 3)), H = sum_b 1 / (b + 1)
  const std::size_t m = 5;
  linalg::BlockSymmetricMatrix K;
  K.size = m;
  linalg::BlockVector B(m, M6::Identity());
  double H = 0;
  for (std::size_t b = 0; b < m; ++b) {
    M6 D = M6::Zero();
    for (int i = 0; i < 6; ++i) D(i, i) = static_cast<double>(b + 1) * (i < 3 ? 2.0 : 3.0);
    K.diag.push_back(D);
    H += 1.0 / static_cast<double>(b + 1);
  }
  const M6 E = 10.0 * M6::Identity();
  for (auto pc : {linalg::Preconditioner::ssor, linalg::Preconditioner::block_jacobi}) {
    linalg::PcgSettings st;
    st.preconditioner = pc;
    st.tolerance = 1e-10;
    const linalg::SchurPcgResult r = linalg::solve_schur_pcg(K, B, E, {0.0, 0.0}, st);
    CAPTURE(pc == linalg::Preconditioner::ssor);
    REQUIRE(r.converged);
    for (int i = 0; i < 6; ++i) {
      CHECK(r.schur(i, i) == Approx(10.0 - H / (i < 3 ? 2.0 : 3.0)).epsilon(1e-12));
      for (int j = 0; j < 6; ++j)
        if (i != j) CHECK(std::abs(r.schur(i, j)) < 1e-12);
    }
    for (std::size_t b = 0; b < m; ++b)
      CHECK((r.X[b] - K.diag[b].inverse()).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("Schur PCG: a coupled system gives the dense Schur complement, from above") {
  // S = E - B^T K^-1 B by a dense factorisation; the Galerkin form of any approximate solution
  // exceeds it by a positive semi-definite matrix (the energy-norm error), which the estimate
  // bounds; a tight tolerance gives S to rounding
  const Example x = random_example(4, ring, 11);
  const linalg::BlockVector B = random_blocks(4, 12);
  const Eigen::MatrixXd Bd = stacked(B);
  const Eigen::MatrixXd BKB = Bd.transpose() * x.dense.ldlt().solve(Bd);
  const M6 E = BKB + 5.0 * M6::Identity();  // S = 5 I
  for (auto pc : {linalg::Preconditioner::ssor, linalg::Preconditioner::block_jacobi}) {
    CAPTURE(pc == linalg::Preconditioner::ssor);
    linalg::PcgSettings tight;
    tight.preconditioner = pc;
    tight.tolerance = 1e-12;
    const linalg::SchurPcgResult r = linalg::solve_schur_pcg(x.K, B, E, {0.0, 0.0}, tight);
    REQUIRE(r.converged);
    CHECK((r.schur - 5.0 * M6::Identity()).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((stacked(r.X) - x.dense.ldlt().solve(Bd)).cwiseAbs().maxCoeff() < 1e-6);
    linalg::PcgSettings loose = tight;
    loose.tolerance = 1e-2;
    const linalg::SchurPcgResult l = linalg::solve_schur_pcg(x.K, B, E, {0.0, 0.0}, loose);
    REQUIRE(l.converged);
    CHECK(l.error_estimate < 1e-2);
    const M6 excess = l.schur - 5.0 * M6::Identity();
    const double lmin = Eigen::SelfAdjointEigenSolver<M6>(excess).eigenvalues().minCoeff();
    CHECK(lmin > -1e-10);
    for (int i = 0; i < 6; ++i) CHECK(excess(i, i) / 5.0 < 1e-2);
  }
}

TEST_CASE("Schur PCG: settings out of range are refused by name") {
  const Example x = random_example(2, {{0, 1}}, 5);
  const linalg::BlockVector B = random_blocks(2, 6);
  linalg::PcgSettings st;
  st.omega = 2.0;
  CHECK_THROWS_WITH(linalg::solve_schur_pcg(x.K, B, M6::Identity(), {0.0, 0.0}, st),
                    Catch::Contains("omega = 2; allowed: (0, 2)"));
  st = {};
  st.tolerance = 0.0;
  CHECK_THROWS_AS(linalg::solve_schur_pcg(x.K, B, M6::Identity(), {0.0, 0.0}, st),
                  gapstiff::input_error);
}

TEST_CASE("Reverse Cuthill-McKee: a path numbered from its first end, reversed") {
  // from vertex 0 (least degree, first in order) breadth first: 0 1 2 3; reversed: 3 2 1 0
  const std::vector<std::array<std::uint32_t, 2>> path{{0, 1}, {1, 2}, {2, 3}};
  CHECK(linalg::reverse_cuthill_mckee(4, path) == std::vector<std::uint32_t>{3, 2, 1, 0});
  // a path whose ends are 2 and 3: 2 0 1 3 from 2, reversed 3 1 0 2
  const std::vector<std::array<std::uint32_t, 2>> bent{{2, 0}, {0, 1}, {1, 3}};
  CHECK(linalg::reverse_cuthill_mckee(4, bent) == std::vector<std::uint32_t>{3, 1, 0, 2});
}

TEST_CASE("Reverse Cuthill-McKee numbers a shuffled chain and a grid with a narrow band") {
  // a chain of 50 vertices numbered at random: the order is a permutation, and in it neighbours
  // are adjacent (bandwidth 1); a 10 x 10 grid: bandwidth at most its side (10)
  auto bandwidth = [](const std::vector<std::array<std::uint32_t, 2>>& edges,
                      const std::vector<std::uint32_t>& order) {
    std::vector<std::int64_t> position(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      position[order[k]] = static_cast<std::int64_t>(k);
    std::int64_t band = 0;
    for (const auto& e : edges) band = std::max(band, std::abs(position[e[0]] - position[e[1]]));
    return band;
  };
  auto is_permutation = [](std::vector<std::uint32_t> order) {
    std::sort(order.begin(), order.end());
    for (std::size_t k = 0; k < order.size(); ++k)
      if (order[k] != k) return false;
    return true;
  };
  std::vector<std::uint32_t> label(50);
  for (std::uint32_t k = 0; k < 50; ++k) label[k] = (k * 37 + 11) % 50;  // 37 coprime to 50
  std::vector<std::array<std::uint32_t, 2>> chain;
  for (std::uint32_t k = 0; k + 1 < 50; ++k) chain.push_back({label[k], label[k + 1]});
  const auto order = linalg::reverse_cuthill_mckee(50, chain);
  REQUIRE(order.size() == 50);
  CHECK(is_permutation(order));
  CHECK(bandwidth(chain, order) == 1);
  std::vector<std::array<std::uint32_t, 2>> grid;
  for (std::uint32_t i = 0; i < 10; ++i)
    for (std::uint32_t j = 0; j < 10; ++j) {
      const std::uint32_t v = label[(i * 10 + j) % 50] + 50 * ((i * 10 + j) / 50);
      if (j + 1 < 10)
        grid.push_back({v, label[(i * 10 + j + 1) % 50] + 50 * ((i * 10 + j + 1) / 50)});
      if (i + 1 < 10)
        grid.push_back({v, label[(i * 10 + j + 10) % 50] + 50 * ((i * 10 + j + 10) / 50)});
    }
  const auto grid_order = linalg::reverse_cuthill_mckee(100, grid);
  CHECK(is_permutation(grid_order));
  CHECK(bandwidth(grid, grid_order) <= 10);
  // isolated vertices are numbered too
  CHECK(is_permutation(
      linalg::reverse_cuthill_mckee(5, std::vector<std::array<std::uint32_t, 2>>{})));
}
