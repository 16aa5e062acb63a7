/// @file
/// The static (contact-network) stiffness probe: the tangent stiffness of an equilibrated packing
/// as a linear elastic network, condensed to the 6x6 elasticity tensor of the periodic cell.
///
/// Unknowns: per body a translation u and a small rotation theta (spheres and clumps alike), and
/// the six macro-strain DOFs of the cell, Voigt order (11, 22, 33, 23, 13, 12) with engineering
/// shear strains (gamma_23 = 2 eps_23); `abaqus_order` gives the tensor in elasticity.hpp's
/// (Abaqus's) order 11, 22, 33, 12, 13, 23. At a contact between bodies a and b (branch D =
/// X_b(image)
/// - X_a, arms r_a, r_b from the body centres to the contact point) the relative displacement is
///   Delta = u_b + theta_b x r_b - u_a - theta_a x r_a + E D
/// and the contact answers with f = K_c Delta, K_c = kn n n^T + kt (I - n n^T) (Eq. 6 tangents at
/// the current overlap, from the contact law of contact_law.hpp; no slip, the paper's Fig. 4:
/// under 0.6 % sliding at small strain).
/// The energy W = 1/2 sum Delta^T K_c Delta gives the stiffness blocks K_bb (bodies), K_be, K_ee,
/// and the relaxed (non-affine) tensor C = (K_ee - K_eb K_bb^-1 K_be) / V. The affine tensor K_ee/V
/// is reported beside it but is not G: for shear the relaxation is large.
///
/// Singular directions of K_bb and how they are treated:
///  - rattlers (bodies with 0 or 1 contacts) are removed, repeatedly, and counted
///    (find_rattlers, measure.hpp);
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
/// Solvers: by default SSOR-preconditioned CG (block Jacobi as an option; the bodies numbered in
/// reverse Cuthill-McKee order for SSOR) on the six strain columns at once, stopped when the
/// estimated energy-norm error of every column is below pcg_tolerance (1e-4) of its energy; its
/// tensor is the Galerkin form, above the exact one by a positive semi-definite matrix of second
/// order in the solution error (linalg/schur_pcg.hpp). Direct: Eigen's SimplicialLDLT always;
/// CHOLMOD (supernodal LLT) when GAPSTIFF_HAVE_CHOLMOD is defined and <Eigen/CholmodSupport> is
/// available, with the LDLT fallback if it fails; they are also the fallback of an iterative solve
/// that does not converge (the solver string says so).
#pragma once

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "gapstiff/cancel.hpp"
#include "gapstiff/dem/linalg/block_sparse.hpp"
#include "gapstiff/dem/linalg/reverse_cuthill_mckee.hpp"
#include "gapstiff/dem/linalg/schur_pcg.hpp"
#include "gapstiff/dem/measure.hpp"
#include "gapstiff/dem/simulation.hpp"
#include "gapstiff/dem/static_network.hpp"
#include "gapstiff/elasticity.hpp"
#include "gapstiff/errors.hpp"

#if defined(GAPSTIFF_HAVE_CHOLMOD) && __has_include(<Eigen/CholmodSupport>)
#include <Eigen/CholmodSupport>
#define GAPSTIFF_STATIC_PROBE_CHOLMOD 1
#endif

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace gapstiff::dem {

/// automatic = pcg: SSOR (or block-Jacobi) PCG with the energy-norm stopping rule
/// (linalg/schur_pcg.hpp), a direct solve (CHOLMOD when built in, else LDLT) if it does not
/// converge. ldlt, cholmod: direct.
/// cg: Eigen's conjugate gradients with an incomplete-Cholesky preconditioner and a residual test
/// (cg_tolerance), kept for comparison: at 2,000 fines it takes 1,300-1,700 iterations for a
/// relative residual of 1e-8, where pcg takes 30-50 for a tensor to 1e-4 - 1e-6.
enum class StaticSolver { automatic, ldlt, cholmod, cg, pcg };

/// The solver named "auto", "pcg", "ldlt", "cholmod" or "cg"; input_error naming `source`
/// otherwise.
inline StaticSolver static_solver_from(const std::string& name,
                                       const std::string& source = "static solver") {
  if (name == "auto") return StaticSolver::automatic;
  if (name == "pcg") return StaticSolver::pcg;
  if (name == "ldlt") return StaticSolver::ldlt;
  if (name == "cholmod") return StaticSolver::cholmod;
  if (name == "cg") return StaticSolver::cg;
  throw input_error(source, "'" + name + "' (allowed: auto, pcg, ldlt, cholmod, cg)");
}

struct StaticProbeSettings {
  bool geometric = false;            ///< add the -fn/l (I - nn) term to every contact
  bool measure_geometric = false;    ///< also solve with the term toggled; report the change of G
  double regularisation = 1e-10;     ///< eps / mean diagonal of K_bb
  bool check_regularisation = true;  ///< report the first-order change of C at 100 eps
  StaticSolver solver = StaticSolver::automatic;
  int triaxial_axis = 2;       ///< the axial (strain-given) axis, z as in the dynamic probe
  double cg_tolerance = 1e-8;  ///< relative residual of each CG solve (solver cg)
  /// pcg: relative energy-norm error of each strain column (estimated); the entries of C then
  /// differ from the exact ones by about this relative to the diagonal, G by 1-3e-5 (measured)
  double pcg_tolerance = 1e-4;
  int pcg_max_iterations = 5000;
  /// pcg: SSOR (default; at 20,000 fines 17 iterations against 38 and 0.7x the time of block
  /// Jacobi, its setup included) or block Jacobi
  linalg::Preconditioner pcg_preconditioner = linalg::Preconditioner::ssor;
  Cancel cancel;  ///< polled once per PCG iteration (cancel.hpp; the direct solvers are not)
};

struct StaticProbeResult {
  /// relaxed tensor, Pa, in the probe's Voigt order (11,22,33,23,13,12) with engineering shear
  /// strains (abaqus_order converts)
  Tangent6<double> C = Tangent6<double>::Zero();
  Tangent6<double> C_affine = Tangent6<double>::Zero();  ///< affine tensor K_ee / V (not G!), Pa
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
  int solver_iterations = 0;         ///< pcg iterations (0: a direct solve)
  double solver_error_estimate = 0;  ///< pcg: max_i (C(X)_ii - C_ii) / C_ii, estimated; 0: direct
  double seconds_assemble = 0, seconds_solve = 0, seconds_total = 0;
};

/// A 6x6 tensor of the static probe, Voigt order (11, 22, 33, 23, 13, 12), in elasticity.hpp's
/// Abaqus order (11, 22, 33, 12, 13, 23): the entries of the 23 and 12 rows and columns swap
/// places (both orders carry engineering shear strains, so nothing is scaled).
[[nodiscard]] inline Tangent6<double> abaqus_order(const Tangent6<double>& C) {
  constexpr std::array<int, 6> from{0, 1, 2, 5, 4, 3};  // Abaqus index -> probe index
  Tangent6<double> A;
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < 6; ++j)
      A(static_cast<int>(i), static_cast<int>(j)) = C(from[i], from[j]);
  return A;
}

namespace static_detail {

/// The triaxial G with `axial` strain-given, the two lateral normal stresses held, no shear
/// strain (the orthorhombic cell of the dynamic probe cannot shear): G = q / (3 eps_s).
inline double triaxial_G(const Tangent6<double>& C, int axial) {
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

inline Tangent6<double> to_mandel(const Tangent6<double>& C) {
  Tangent6<double> M = C;
  const double s2 = std::sqrt(2.0);
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) M(r, c) *= (r >= 3 ? s2 : 1.0) * (c >= 3 ? s2 : 1.0);
  return M;
}

/// Floating clusters: connected groups of active bodies that never close a loop through a
/// periodic boundary (found by a traversal of the contact graph with image offsets). They are
/// deactivated and counted in res.
inline void remove_floating_clusters(const Simulation& sim, std::vector<char>& active,
                                     StaticProbeResult& res) {
  const std::size_t nb = sim.bodies.size();
  const auto& SB = sim.spheres.body;
  std::vector<std::vector<std::pair<std::uint32_t, std::array<int, 3>>>> adj(nb);
  for (const auto& c : sim.neighbors.pairs) {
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
}

}  // namespace static_detail

/// Which bodies enter the network (1) after removing rattlers (find_rattlers) and non-wrapping
/// clusters. Counts go to `res`.
inline std::vector<char> static_probe_active_bodies(const Simulation& sim, StaticProbeResult& res) {
  Rattlers rattlers = find_rattlers(sim);
  res.rattlers_removed += rattlers.removed;
  static_detail::remove_floating_clusters(sim, rattlers.kept, res);
  return std::move(rattlers.kept);
}

namespace static_detail {

/// C = (K_ee - K_eb (K_bb + eps S)^-1 K_be) / V and its derivative dC/deps = X^T S X / V, with
/// X = (K_bb + eps S)^-1 K_be and S the diagonal scales (mean translational / rotational diagonal
/// of K_bb), from one factorisation (or one set of PCG solves).
struct Condensed {
  Tangent6<double> C =
      Tangent6<double>::Zero();  ///< raw: the caller measures its asymmetry, then symmetrises
  Tangent6<double> dC_deps =
      Tangent6<double>::Zero();  ///< per unit of the relative regularisation eps
  int iterations = 0;            ///< PCG iterations (0 for a direct solve)
  double error_estimate = 0;     ///< PCG: max relative energy-norm error of a column
};

/// The regularisation's diagonal scales: the mean translational and rotational diagonal of K_bb.
struct DiagonalScales {
  double t = 0.0, r = 0.0;
};

/// The iterative condensation (linalg::solve_schur_pcg); nothing when it does not converge to a
/// finite answer, and then the reason in `why`.
inline std::optional<Condensed> condense_pcg(const BlockNetwork& N, double V,
                                             const StaticProbeSettings& st, DiagonalScales s,
                                             std::string& why) {
  linalg::PcgSettings ps;
  ps.tolerance = st.pcg_tolerance;
  ps.max_iterations = st.pcg_max_iterations;
  ps.preconditioner = st.pcg_preconditioner;
  ps.cancel = st.cancel;
  const double shift = std::max(st.regularisation, 1e-6);
  const linalg::SchurPcgResult r =
      linalg::solve_schur_pcg(N.K, N.kbe, N.kee, {shift * s.t, shift * s.r}, ps);
  bool finite = r.schur.allFinite();
  for (const auto& x : r.X) finite = finite && x.allFinite();
  if (!(r.converged && finite)) {
    why = "pcg did not converge in " + std::to_string(r.iterations) + " iterations (estimate " +
          std::to_string(r.error_estimate) + "); ";
    return std::nullopt;
  }
  Condensed out;
  out.C = r.schur / V;
  for (const auto& x : r.X) {
    Tangent6<double> SX = x;
    SX.topRows<3>() *= s.t;
    SX.bottomRows<3>() *= s.r;
    out.dC_deps.noalias() += x.transpose() * SX;
  }
  out.dC_deps /= V;
  out.iterations = r.iterations;
  out.error_estimate = r.error_estimate;
  return out;
}

/// The direct condensation of K_bb X = K_be: CG + incomplete Cholesky (solver cg), CHOLMOD when
/// built in, else (or when they fail) LDLT; `reason` is the prefix of the solver string.
inline Condensed condense_direct(const BlockNetwork& N, double V, const StaticProbeSettings& st,
                                 DiagonalScales sc, std::string reason, std::string* solver_used) {
  const std::size_t m = N.K.size;
  const auto n = static_cast<Eigen::Index>(6 * m);
  const StaticSolver solver = st.solver;
  const Eigen::SparseMatrix<double> K = N.K.to_sparse();
  Eigen::MatrixXd B(n, 6);
  for (std::size_t b = 0; b < m; ++b) B.middleRows<6>(static_cast<Eigen::Index>(6 * b)) = N.kbe[b];
  Eigen::MatrixXd X;
  bool done = false;
  if (solver == StaticSolver::cg) {
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(st.cg_tolerance);
    cg.setMaxIterations(static_cast<Eigen::Index>(std::max<std::size_t>(1000, 6 * m)));
    cg.compute(K);
    X.resize(n, 6);
    bool ok = cg.info() == Eigen::Success;
    for (int k = 0; k < 6 && ok; ++k) {
      X.col(k) = cg.solve(B.col(k));
      ok = cg.info() == Eigen::Success && X.col(k).allFinite();
    }
    if (ok) {
      done = true;
      if (solver_used) *solver_used = "cg+ichol";
    } else {
      reason = "cg+ichol did not converge; ";
    }
  }
#ifdef GAPSTIFF_STATIC_PROBE_CHOLMOD
  if (!done && solver != StaticSolver::ldlt) {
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
      X = ch.solve(B);
      if (ch.info() == Eigen::Success && X.allFinite()) {
        done = true;
        if (solver_used) *solver_used = reason + "cholmod";
      }
    }
  }
#else
  if (solver == StaticSolver::cholmod) reason = "cholmod not built in; ";
#endif
  if (!done) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ld(K);
    if (ld.info() != Eigen::Success)
      throw run_error("dem::static_probe: LDLT factorisation of the body stiffness failed");
    X = ld.solve(B);
    if (!X.allFinite())
      throw run_error("dem::static_probe: non-finite solution of the body stiffness");
    if (solver_used) *solver_used = reason + "ldlt";
  }
  Condensed out;
  out.C = (N.kee - B.transpose() * X) / V;
  Eigen::VectorXd s(n);
  for (Eigen::Index i = 0; i < n; ++i) s[i] = (i % 6) < 3 ? sc.t : sc.r;
  out.dC_deps = X.transpose() * s.asDiagonal() * X / V;
  return out;
}

/// Adds the regularisation to N's diagonal blocks (N is not copied: tens of MB at paper scale),
/// then condenses: PCG first (solver automatic or pcg), direct otherwise or when it fails.
inline Condensed condense(BlockNetwork& N, double V, const StaticProbeSettings& st,
                          std::string* solver_used) {
  if (N.K.size == 0) {
    Condensed out;
    out.C = N.kee / V;
    return out;
  }
  const auto [dt, dr] = N.K.mean_diagonal();
  const DiagonalScales scales{dt, dr};
  N.K.add_to_diagonal(st.regularisation * dt, st.regularisation * dr);
  std::string reason;
  if (st.solver == StaticSolver::automatic || st.solver == StaticSolver::pcg) {
    if (auto c = condense_pcg(N, V, st, scales, reason)) {
      if (solver_used) *solver_used = "pcg";
      return *c;
    }
  }
  return condense_direct(N, V, st, scales, reason, solver_used);
}

/// Bodies numbered for the network: `index` (active number of each body, or -1) and the count;
/// in reverse Cuthill-McKee order of the contact graph when `rcm` (the tensor does not depend on
/// the numbering; the SSOR sweeps run faster and converge in fewer iterations).
inline std::pair<std::vector<std::int64_t>, std::size_t> number_bodies(
    const Simulation& sim, const std::vector<char>& active, bool rcm) {
  std::vector<std::int64_t> index(active.size(), -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < active.size(); ++i)
    if (active[i]) index[i] = static_cast<std::int64_t>(m++);
  if (!rcm) return {index, m};
  std::vector<std::array<std::uint32_t, 2>> edges;
  edges.reserve(sim.neighbors.pairs.size());
  const auto& SB = sim.spheres.body;
  for (const auto& c : sim.neighbors.pairs) {
    const auto a = SB[c.a], b = SB[c.b];
    if (c.delta > 0.0 && a != b && active[a] && active[b])
      edges.push_back({static_cast<std::uint32_t>(index[a]), static_cast<std::uint32_t>(index[b])});
  }
  const std::vector<std::uint32_t> order = linalg::reverse_cuthill_mckee(m, edges);
  std::vector<std::int64_t> renumber(m);
  for (std::size_t k = 0; k < m; ++k) renumber[order[k]] = static_cast<std::int64_t>(k);
  for (auto& i : index)
    if (i >= 0) i = renumber[static_cast<std::size_t>(i)];
  return {index, m};
}

/// The numbers derived from r.C: triaxial G's (each axis and the affine one), the isotropic
/// projection (K, G), the anisotropy and the least eigenvalue of the Mandel form.
inline void describe_tensor(StaticProbeResult& r, int triaxial_axis) {
  for (int k = 0; k < 3; ++k) r.G_triaxial_axis[static_cast<std::size_t>(k)] = triaxial_G(r.C, k);
  r.G_triaxial = r.G_triaxial_axis[static_cast<std::size_t>(triaxial_axis)];
  r.G_affine_triaxial = triaxial_G(r.C_affine, triaxial_axis);
  const Tangent6<double>& C = r.C;
  r.K_iso = (C(0, 0) + C(1, 1) + C(2, 2) + 2.0 * (C(0, 1) + C(0, 2) + C(1, 2))) / 9.0;
  r.G_iso = ((C(0, 0) + C(1, 1) + C(2, 2)) - (C(0, 1) + C(0, 2) + C(1, 2)) +
             3.0 * (C(3, 3) + C(4, 4) + C(5, 5))) /
            15.0;
  Tangent6<double> Ciso = Tangent6<double>::Zero();
  const double lam = r.K_iso - 2.0 / 3.0 * r.G_iso;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) Ciso(i, j) = lam;
    Ciso(i, i) = lam + 2.0 * r.G_iso;
    Ciso(3 + i, 3 + i) = r.G_iso;
  }
  const Tangent6<double> Mm = to_mandel(C);
  const double nrm = Mm.norm();
  r.anisotropy = nrm > 0 ? (Mm - to_mandel(Ciso)).norm() / nrm : 0.0;
  r.min_eigenvalue = Eigen::SelfAdjointEigenSolver<Tangent6<double>>(Mm).eigenvalues().minCoeff();
}

}  // namespace static_detail

/// Throws gapstiff::input_error naming the first setting out of range, its value and what is
/// allowed.
inline void check_static_probe_settings(const StaticProbeSettings& st) {
  auto fail = [](const char* name, double value, const char* allowed) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", value);
    throw input_error("dem::static_probe",
                      std::string(name) + " = " + text + "; allowed: " + allowed);
  };
  if (st.triaxial_axis < 0 || st.triaxial_axis > 2)
    fail("triaxial_axis", st.triaxial_axis, "0, 1 or 2 (x, y, z)");
  if (!(st.regularisation >= 0.0 && std::isfinite(st.regularisation)))
    fail("regularisation", st.regularisation, "finite and >= 0");
  if (!(st.pcg_tolerance > 0.0 && st.pcg_tolerance < 1.0))
    fail("pcg_tolerance", st.pcg_tolerance, "(0, 1)");
  if (st.pcg_max_iterations < 1) fail("pcg_max_iterations", st.pcg_max_iterations, ">= 1");
  if (!(st.cg_tolerance > 0.0 && st.cg_tolerance < 1.0))
    fail("cg_tolerance", st.cg_tolerance, "(0, 1)");
}

/// The static probe of the current contact state of `sim` (the last force update: overlaps,
/// normals, normal forces). Does not modify the simulation. Settings out of range throw
/// gapstiff::input_error (check_static_probe_settings).
inline StaticProbeResult static_probe(const Simulation& sim, const StaticProbeSettings& st = {}) {
  check_static_probe_settings(st);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  StaticProbeResult r;
  r.bodies = sim.bodies.size();
  const std::vector<char> active = static_probe_active_bodies(sim, r);
  const bool rcm = st.pcg_preconditioner == linalg::Preconditioner::ssor &&
                   (st.solver == StaticSolver::automatic || st.solver == StaticSolver::pcg);
  const auto [index, m] = static_detail::number_bodies(sim, active, rcm);
  r.bodies_active = m;
  const double V = sim.cell.volume();
  BlockNetwork A = assemble_block_network(sim, active, index, m, st.geometric);
  r.contacts = A.contacts;
  r.contacts_active = A.contacts_active;
  r.sliding_contacts = A.sliding_contacts;
  const auto t1 = clock::now();
  const auto cond = static_detail::condense(A, V, st, &r.solver);
  r.solver_iterations = cond.iterations;
  r.solver_error_estimate = cond.error_estimate;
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
  static_detail::describe_tensor(r, st.triaxial_axis);
  if (st.measure_geometric) {
    BlockNetwork Ag = assemble_block_network(sim, active, index, m, !st.geometric);
    std::string solver_unused;
    const auto Cg = static_detail::condense(Ag, V, st, &solver_unused);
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
