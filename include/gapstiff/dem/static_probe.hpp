/// @file
/// The static (contact-network) stiffness probe of issue 5: the tangent stiffness of an
/// equilibrated packing as a linear elastic network, condensed to the 6x6 elasticity tensor of the
/// periodic cell.
///
/// Unknowns: per body a translation u and a small rotation theta (spheres and clumps alike), and
/// the six macro-strain DOFs of the cell, Voigt order (11, 22, 33, 23, 13, 12) with engineering
/// shear strains (gamma_23 = 2 eps_23). At a contact between bodies a and b (branch D = X_b(image)
/// - X_a, arms r_a, r_b from the body centres to the contact point) the relative displacement is
///   Delta = u_b + theta_b x r_b - u_a - theta_a x r_a + E D
/// and the contact answers with f = K_c Delta, K_c = kn n n^T + kt (I - n n^T) (Eq. 6 tangents at
/// the current overlap; no slip, the paper's Fig. 4: under 0.6 % sliding at small strain).
/// The energy W = 1/2 sum Delta^T K_c Delta gives the stiffness blocks K_bb (bodies), K_be, K_ee,
/// and the relaxed (non-affine) tensor C = (K_ee - K_eb K_bb^-1 K_be) / V. The affine tensor K_ee/V
/// is reported beside it but is not G: for shear the relaxation is large.
///
/// Singular directions of K_bb and how they are treated:
///  - rattlers (bodies with 0 or 1 contacts) are removed, repeatedly, and counted;
///  - clusters that do not wrap through the periodic boundaries (a floating group of touching
///    bodies) are found by a traversal of the contact graph with image offsets and removed; their
///    exact contribution to C is zero (they follow any strain by a rigid motion plus -E X);
///  - what remains singular — the 3 rigid translations of the network and zero-energy spins (a
///    sphere with two collinear contacts) — is regularised by eps I with eps = reg * mean diagonal
///    (translations and rotations scaled separately). Every right-hand side K_be e is orthogonal to
///    these null vectors (contact forces come in equal and opposite pairs at the same point: no net
///    force, no net moment on any body group they do not load), so the null components of the
///    solution vanish exactly and the regularisation perturbs C only by O(eps / lambda_min); the
///    probe reports the change of C that 100 eps would make, to first order from the one
///    factorisation: dC/deps = X^T S X / V (X = (K_bb + eps S)^-1 K_be, S the diagonal scales),
///    so C(100 eps) - C(eps) ~ 99 eps X^T S X / V (per eigen-direction of K_bb this overstates the
///    exact change; a test compares it with a second factorisation).
///
/// Geometric (force-dependent) stiffness: optionally the term -fn/l (I - n n^T) of the rotating
/// normal force (l the distance of the two sphere centres) is added to K_c. Its size is of order
/// fn / (kt l) ~ delta / d, i.e. 1e-4 - 1e-3 of G at 10-200 kPa; the probe reports it measured
/// (StaticProbeResult::geometric_effect when settings.measure_geometric is on).
///
/// Solvers: Eigen's SimplicialLDLT always; CHOLMOD (supernodal LLT) when GAPSTIFF_HAVE_CHOLMOD is
/// defined and <Eigen/CholmodSupport> is available, with the LDLT fallback if it fails; on request
/// conjugate gradients with an incomplete-Cholesky preconditioner (falls back to LDLT if it does
/// not converge).
#pragma once

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "gapstiff/dem/integrator.hpp"
#include "gapstiff/dem/measure.hpp"

#if defined(GAPSTIFF_HAVE_CHOLMOD) && __has_include(<Eigen/CholmodSupport>)
#include <Eigen/CholmodSupport>
#define GAPSTIFF_STATIC_PROBE_CHOLMOD 1
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace gapstiff::dem {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// automatic: CHOLMOD when built in, else LDLT. cg: conjugate gradients with an incomplete
/// Cholesky preconditioner (memory O(nnz): for packings whose factor does not fit).
enum class StaticSolver { automatic, ldlt, cholmod, cg };

struct StaticProbeSettings {
  bool geometric = false;            ///< add the -fn/l (I - nn) term to every contact
  bool measure_geometric = false;    ///< also solve with the term toggled; report the change of G
  double regularisation = 1e-10;     ///< eps / mean diagonal of K_bb
  bool check_regularisation = true;  ///< report the first-order change of C at 100 eps
  StaticSolver solver = StaticSolver::automatic;
  int triaxial_axis = 2;       ///< the axial (strain-given) axis, z as in the dynamic probe
  double cg_tolerance = 1e-8;  ///< relative residual of each CG solve (solver cg)
};

struct StaticProbeResult {
  Matrix6 C = Matrix6::Zero();         ///< relaxed tensor, Voigt (11,22,33,23,13,12), Pa
  Matrix6 C_affine = Matrix6::Zero();  ///< affine tensor K_ee / V (not G!), Pa
  double G_triaxial = 0;  ///< Eq. (7) under the triaxial condition on triaxial_axis, Pa
  std::array<double, 3> G_triaxial_axis{};  ///< the same with each axis as the axial one
  double G_affine_triaxial = 0;      ///< the affine number, for the size of the relaxation only
  double G_iso = 0, K_iso = 0;       ///< isotropic projection (Voigt averages of C), Pa
  double anisotropy = 0;             ///< |C - C_iso| / |C| in Mandel (tensor) norm
  double symmetry_error = 0;         ///< max |C - C^T| / max |C|
  double min_eigenvalue = 0;         ///< of the Mandel form of C, Pa
  double regularisation_effect = 0;  ///< max |C(100 eps) - C(eps)| / max |C|, first order
  double geometric_effect = 0;       ///< (G_tri with term - G_tri without) / G_tri without
  std::size_t bodies = 0, bodies_active = 0;
  std::size_t rattlers_removed = 0;  ///< bodies with 0-1 contacts (iterated)
  std::size_t clusters_removed = 0, cluster_bodies_removed = 0;  ///< non-wrapping groups
  std::size_t contacts = 0, contacts_active = 0, sliding_contacts = 0;
  std::string solver;
  double seconds_assemble = 0, seconds_solve = 0, seconds_total = 0;
};

namespace static_detail {

/// S(v) theta = v x theta.
inline Eigen::Matrix3d cross_matrix(const double* v) {
  Eigen::Matrix3d S;
  S << 0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0;
  return S;
}

/// The triaxial G with `axial` strain-given, the two lateral normal stresses held, no shear
/// strain (the orthorhombic cell of the dynamic probe cannot shear): G = q / (3 eps_s).
inline double triaxial_G(const Matrix6& C, int axial) {
  const int i = (axial + 1) % 3, j = (axial + 2) % 3;
  Eigen::Matrix2d A;
  A << C(i, i), C(i, j), C(j, i), C(j, j);
  const Eigen::Vector2d rhs(-C(i, axial), -C(j, axial));
  const Eigen::Vector2d el = A.fullPivLu().solve(rhs);  // lateral strains per unit axial strain
  const double q = C(axial, i) * el[0] + C(axial, j) * el[1] + C(axial, axial) -
                   0.5 * ((C(i, i) * el[0] + C(i, j) * el[1] + C(i, axial)) +
                          (C(j, i) * el[0] + C(j, j) * el[1] + C(j, axial)));
  const double eps_s = 2.0 / 3.0 * (1.0 - 0.5 * (el[0] + el[1]));
  return q / (3.0 * eps_s);
}

inline Matrix6 to_mandel(const Matrix6& C) {
  Matrix6 M = C;
  const double s2 = std::sqrt(2.0);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) M(r, c) *= (r >= 3 ? s2 : 1.0) * (c >= 3 ? s2 : 1.0);
  return M;
}

struct Assembly {
  std::vector<Eigen::Triplet<double>> kbb;
  Eigen::MatrixXd kbe;  // (6 m) x 6
  Matrix6 kee = Matrix6::Zero();
};

}  // namespace static_detail

/// Which bodies enter the network (1) after removing rattlers and non-wrapping clusters.
/// Counts go to `res`.
inline std::vector<char> static_probe_active_bodies(const Simulation& sim, StaticProbeResult& res) {
  const std::size_t nb = sim.bodies.size();
  const auto& P = sim.neighbors.pairs;
  const auto& SB = sim.spheres.body;
  std::vector<char> active(nb, 1);
  std::vector<int> deg(nb, 0);
  for (const auto& c : P) {
    if (c.delta <= 0.0) continue;
    const auto a = SB[c.a], b = SB[c.b];
    if (a == b) continue;
    ++deg[a];
    ++deg[b];
  }
  // rattlers: 0-1 contacts, repeat until none (removing one lowers its partner's count)
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t i = 0; i < nb; ++i)
      if (active[i] && deg[i] < 2) {
        active[i] = 0;
        ++res.rattlers_removed;
        changed = true;
      }
    if (!changed) break;
    std::fill(deg.begin(), deg.end(), 0);
    for (const auto& c : P) {
      if (c.delta <= 0.0) continue;
      const auto a = SB[c.a], b = SB[c.b];
      if (a == b || !active[a] || !active[b]) continue;
      ++deg[a];
      ++deg[b];
    }
  }
  // components with image offsets: a component that never closes a loop through a periodic
  // boundary is a floating cluster
  std::vector<std::vector<std::pair<std::uint32_t, std::array<int, 3>>>> adj(nb);
  for (const auto& c : P) {
    if (c.delta <= 0.0) continue;
    const auto a = SB[c.a], b = SB[c.b];
    if (a == b || !active[a] || !active[b]) continue;
    adj[a].push_back({b, {c.shift[0], c.shift[1], c.shift[2]}});
    adj[b].push_back({a, {-c.shift[0], -c.shift[1], -c.shift[2]}});
  }
  std::vector<int> comp(nb, -1);
  std::vector<std::array<int, 3>> off(nb, {0, 0, 0});
  int ncomp = 0;
  std::vector<std::uint32_t> stack, members;
  for (std::size_t s = 0; s < nb; ++s) {
    if (!active[s] || comp[s] >= 0) continue;
    bool wraps = false;
    stack.assign(1, static_cast<std::uint32_t>(s));
    members.clear();
    comp[s] = ncomp;
    off[s] = {0, 0, 0};
    while (!stack.empty()) {
      const auto i = stack.back();
      stack.pop_back();
      members.push_back(i);
      for (const auto& [j, sh] : adj[i]) {
        const std::array<int, 3> o{off[i][0] + sh[0], off[i][1] + sh[1], off[i][2] + sh[2]};
        if (comp[j] < 0) {
          comp[j] = ncomp;
          off[j] = o;
          stack.push_back(j);
        } else if (o != off[j]) {
          wraps = true;
        }
      }
    }
    if (!wraps) {
      for (auto i : members) active[i] = 0;
      ++res.clusters_removed;
      res.cluster_bodies_removed += members.size();
    }
    ++ncomp;
  }
  return active;
}

namespace static_detail {

inline Assembly assemble(const Simulation& sim, const std::vector<char>& active,
                         const std::vector<std::int64_t>& index, std::size_t m, bool geometric,
                         StaticProbeResult* res) {
  Assembly A;
  A.kbe = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * m), 6);
  const auto& SB = sim.spheres.body;
  const auto& R = sim.spheres.radius;
  std::size_t nc = 0, ns = 0, nall = 0;
  for (const auto& c : sim.neighbors.pairs) {
    if (c.delta <= 0.0) continue;
    const auto a = SB[c.a], b = SB[c.b];
    if (a == b) continue;
    ++nall;
    if (!active[a] || !active[b]) continue;
    ++nc;
    ns += c.sliding;
    const ContactGeometry g = contact_geometry(sim, c);
    const Eigen::Vector3d n(g.n[0], g.n[1], g.n[2]);
    const Eigen::Matrix3d nn = n * n.transpose();
    const Eigen::Matrix3d Pt = Eigen::Matrix3d::Identity() - nn;
    Eigen::Matrix3d Kc = g.kn * nn + g.kt * Pt;
    if (geometric) Kc -= g.fn / (R[c.a] + R[c.b] - c.delta) * Pt;
    // B (3 x 18): [u_a, theta_a, u_b, theta_b, E]
    Eigen::Matrix<double, 3, 18> Bm = Eigen::Matrix<double, 3, 18>::Zero();
    Bm.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
    Bm.block<3, 3>(0, 3) = cross_matrix(g.arm_a);
    Bm.block<3, 3>(0, 6) = Eigen::Matrix3d::Identity();
    Bm.block<3, 3>(0, 9) = -cross_matrix(g.arm_b);
    const double* D = g.branch;
    Bm(0, 12) = D[0];
    Bm(1, 13) = D[1];
    Bm(2, 14) = D[2];
    Bm(1, 15) = 0.5 * D[2];
    Bm(2, 15) = 0.5 * D[1];
    Bm(0, 16) = 0.5 * D[2];
    Bm(2, 16) = 0.5 * D[0];
    Bm(0, 17) = 0.5 * D[1];
    Bm(1, 17) = 0.5 * D[0];
    const Eigen::Matrix<double, 18, 18> Ke = Bm.transpose() * Kc * Bm;
    const std::int64_t base[2] = {6 * index[a], 6 * index[b]};
    for (int p = 0; p < 2; ++p) {
      for (int q = 0; q < 2; ++q)
        for (int r = 0; r < 6; ++r)
          for (int s = 0; s < 6; ++s) {
            const double v = Ke(6 * p + r, 6 * q + s);
            if (v != 0.0)
              A.kbb.emplace_back(static_cast<int>(base[p] + r), static_cast<int>(base[q] + s), v);
          }
      A.kbe.block(base[p], 0, 6, 6) += Ke.block<6, 6>(6 * p, 12);
    }
    A.kee += Ke.block<6, 6>(12, 12);
  }
  if (res) {
    res->contacts = nall;
    res->contacts_active = nc;
    res->sliding_contacts = ns;
  }
  return A;
}

/// C = (K_ee - K_eb (K_bb + eps S)^-1 K_be) / V and its derivative dC/deps = X^T S X / V, with
/// X = (K_bb + eps S)^-1 K_be and S the diagonal scales (mean translational / rotational diagonal
/// of K_bb), from one factorisation.
struct Condensed {
  Matrix6 C = Matrix6::Zero();        ///< raw: the caller measures its asymmetry, then symmetrises
  Matrix6 dC_deps = Matrix6::Zero();  ///< per unit of the relative regularisation eps
};

inline Condensed condense(const Assembly& A, std::size_t m, double V, double reg,
                          StaticSolver solver, std::string* solver_used, double cg_tol = 1e-8) {
  const auto n = static_cast<Eigen::Index>(6 * m);
  Condensed out;
  if (m == 0) {
    out.C = A.kee / V;
    return out;
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(A.kbb.begin(), A.kbb.end());
  double dt = 0, dr = 0;
  for (Eigen::Index i = 0; i < n; ++i) ((i % 6) < 3 ? dt : dr) += K.coeff(i, i);
  dt /= 3.0 * static_cast<double>(m);
  dr /= 3.0 * static_cast<double>(m);
  auto scale = [&](Eigen::Index i) { return (i % 6) < 3 ? dt : dr; };
  for (Eigen::Index i = 0; i < n; ++i) K.coeffRef(i, i) += reg * scale(i);
  Eigen::MatrixXd X;
  bool done = false;
  if (solver == StaticSolver::cg) {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(cg_tol);
    cg.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(1000, 6 * m)));
    cg.compute(K);
    X.resize(n, 6);
    bool ok = cg.info() == Eigen::Success;
    for (int k = 0; k < 6 && ok; ++k) {
      X.col(k) = cg.solve(A.kbe.col(k));
      ok = cg.info() == Eigen::Success && X.col(k).allFinite();
    }
    if (ok) {
      done = true;
      if (solver_used) *solver_used = "cg+ichol";
    }
  }
#ifdef GAPSTIFF_STATIC_PROBE_CHOLMOD
  if (!done && solver != StaticSolver::ldlt && solver != StaticSolver::cg) {
    // nested dissection (METIS) first: on a 3-D contact network it fills less than AMD
    // (2,000 fines: factorisation 0.63 s against 0.66 s; 500 fines: 51 against 77 ms)
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> ch;
    ch.cholmod().nmethods = 1;
    ch.cholmod().method[0].ordering = CHOLMOD_METIS;
    ch.compute(K);
    if (ch.info() != Eigen::Success) {
      ch.cholmod().nmethods = 0;  // CHOLMOD's default choice (AMD, and METIS when it helps)
      ch.compute(K);
    }
    if (ch.info() == Eigen::Success) {
      X = ch.solve(A.kbe);
      if (ch.info() == Eigen::Success && X.allFinite()) {
        done = true;
        if (solver_used) *solver_used = "cholmod";
      }
    }
  }
#else
  if (solver == StaticSolver::cholmod && solver_used) *solver_used = "ldlt (cholmod not built in)";
#endif
  if (!done) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ld(K);
    if (ld.info() != Eigen::Success)
      throw std::runtime_error(
          "dem::static_probe: LDLT factorisation of the body stiffness failed");
    X = ld.solve(A.kbe);
    if (!X.allFinite())
      throw std::runtime_error("dem::static_probe: non-finite solution of the body stiffness");
    if (solver_used && (solver_used->empty() || solver == StaticSolver::cg)) *solver_used = "ldlt";
  }
  out.C = (A.kee - A.kbe.transpose() * X) / V;
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s[i] = scale(i);
  out.dC_deps = X.transpose() * s.asDiagonal() * X / V;
  return out;
}

}  // namespace static_detail

/// The static probe of the current contact state of `sim` (the last force update: overlaps,
/// normals, normal forces). Does not modify the simulation.
inline StaticProbeResult static_probe(const Simulation& sim, const StaticProbeSettings& st = {}) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  StaticProbeResult r;
  r.bodies = sim.bodies.size();
  const std::vector<char> active = static_probe_active_bodies(sim, r);
  std::vector<std::int64_t> index(r.bodies, -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < r.bodies; ++i)
    if (active[i]) index[i] = static_cast<std::int64_t>(m++);
  r.bodies_active = m;
  const double V = sim.cell.volume();
  auto A = static_detail::assemble(sim, active, index, m, st.geometric, &r);
  const auto t1 = clock::now();
  const auto cond =
      static_detail::condense(A, m, V, st.regularisation, st.solver, &r.solver, st.cg_tolerance);
  {
    const double cm = cond.C.cwiseAbs().maxCoeff();
    r.symmetry_error = cm > 0 ? (cond.C - cond.C.transpose()).cwiseAbs().maxCoeff() / cm : 0.0;
  }
  r.C = 0.5 * (cond.C + cond.C.transpose());
  r.C_affine = A.kee / V;
  const auto t2 = clock::now();
  const double cmax = r.C.cwiseAbs().maxCoeff();
  if (st.check_regularisation && cmax > 0)
    r.regularisation_effect = 99.0 * st.regularisation * cond.dC_deps.cwiseAbs().maxCoeff() / cmax;
  for (int k = 0; k < 3; ++k) r.G_triaxial_axis[k] = static_detail::triaxial_G(r.C, k);
  r.G_triaxial = r.G_triaxial_axis[static_cast<std::size_t>(st.triaxial_axis)];
  r.G_affine_triaxial = static_detail::triaxial_G(r.C_affine, st.triaxial_axis);
  const Matrix6& C = r.C;
  r.K_iso = (C(0, 0) + C(1, 1) + C(2, 2) + 2.0 * (C(0, 1) + C(0, 2) + C(1, 2))) / 9.0;
  r.G_iso = ((C(0, 0) + C(1, 1) + C(2, 2)) - (C(0, 1) + C(0, 2) + C(1, 2)) +
             3.0 * (C(3, 3) + C(4, 4) + C(5, 5))) /
            15.0;
  Matrix6 Ciso = Matrix6::Zero();
  const double lam = r.K_iso - 2.0 / 3.0 * r.G_iso;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Ciso(i, j) = lam;
    Ciso(i, i) = lam + 2.0 * r.G_iso;
    Ciso(3 + i, 3 + i) = r.G_iso;
  }
  const Matrix6 Mm = static_detail::to_mandel(C);
  const double nrm = Mm.norm();
  r.anisotropy = nrm > 0 ? (Mm - static_detail::to_mandel(Ciso)).norm() / nrm : 0.0;
  r.min_eigenvalue = Eigen::SelfAdjointEigenSolver<Matrix6>(Mm).eigenvalues().minCoeff();
  if (st.measure_geometric) {
    auto Ag = static_detail::assemble(sim, active, index, m, !st.geometric, nullptr);
    std::string dummy;
    const auto Cg =
        static_detail::condense(Ag, m, V, st.regularisation, st.solver, &dummy, st.cg_tolerance);
    const double Gg = static_detail::triaxial_G(Cg.C, st.triaxial_axis);
    const double Gwith = st.geometric ? r.G_triaxial : Gg;
    const double Gwithout = st.geometric ? Gg : r.G_triaxial;
    r.geometric_effect = (Gwith - Gwithout) / Gwithout;
  }
  const auto t3 = clock::now();
  r.seconds_assemble = std::chrono::duration<double>(t1 - t0).count();
  r.seconds_solve = std::chrono::duration<double>(t2 - t1).count();
  r.seconds_total = std::chrono::duration<double>(t3 - t0).count();
  return r;
}

}  // namespace gapstiff::dem
