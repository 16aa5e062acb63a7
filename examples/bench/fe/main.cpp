// gapstiff-bench-fe: nanoseconds per Gauss-point update (stress + consistent tangent) of the
// hypoelastic law of gapstiff/elasticity.hpp, scalar and batched with Eigen arrays over 1e6 points,
// against a plain linear-elastic update (sigma += D d eps, DDSDDE = D) measured in the same run.
// Not a test: it prints figures.
// Usage: gapstiff-bench-fe [points (default 1e6)] [repetitions (3)] [chunk (512)]
// Note: the batched kernels allocate Eigen temporaries per chunk. glibc's default heap trimming
// returns them to the kernel after each chunk (brk + page faults), which costs more than the
// arithmetic on virtual machines; the benchmark raises M_TRIM_THRESHOLD and M_MMAP_THRESHOLD as
// an FE code calling the batched update should (or keep chunks small).
#include <gapstiff/elasticity.hpp>
#include <gapstiff/gapstiff.hpp>

#ifdef GAPSTIFF_HAVE_UMAT
#include "gapstiff_umat.h"
#endif

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

using namespace gapstiff;

// Thread CPU time, not wall time: the figures stay meaningful on a loaded, shared machine.
double cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * double(ts.tv_sec) + double(ts.tv_nsec);
}

namespace {

volatile double g_sink = 0.0;  // keeps results observable

struct Points {
  std::array<Eigen::ArrayXd, 6> stress, dstrain;
  Eigen::ArrayXd e_ref, eps_v;
};

Points make_points(Eigen::Index n) {
  Points P;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& a : P.stress) a.resize(n);
  for (auto& a : P.dstrain) a.resize(n);
  P.e_ref.resize(n);
  P.eps_v.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double p = 100e3 + 80e3 * u(rng);
    for (int k = 0; k < 3; ++k) {
      P.stress[k](i) = -p + 10e3 * u(rng);
      P.dstrain[k](i) = 1e-5 * u(rng) - 0.5e-5;
    }
    for (int k = 3; k < 6; ++k) {
      P.stress[k](i) = 5e3 * u(rng);
      P.dstrain[k](i) = 2e-5 * u(rng);
    }
    P.e_ref(i) = 0.55 + 0.05 * u(rng);
    P.eps_v(i) = 1e-3 * (1 + u(rng));
  }
  return P;
}

template <class F>
double best_ns_per_point(int reps, Eigen::Index n, F&& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = cpu_ns();
    f();
    const double t1 = cpu_ns();
    best = std::min(best, (t1 - t0) / double(n));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const Eigen::Index n = argc > 1 ? Eigen::Index(std::atof(argv[1])) : 1000000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  const Eigen::Index chunk_arg = argc > 3 ? Eigen::Index(std::atof(argv[3])) : 512;
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
#endif
  const Parameters<double> par = presets::dem_spherical.parameters;
  Mixture mix;
  mix.psi_a = 0.2;
  const BulkShearRatio ratio = BulkShearRatio::from_poisson(0.2);
  const Points P = make_points(n);

  // A ring of tangents: the update must write its 36 entries (an FE code assembles them next).
  constexpr int kRing = 256;
  std::vector<Tangent6<double>> ring(kRing);
  std::array<Eigen::ArrayXd, 6> out_stress;
  for (auto& a : out_stress) a.resize(n);

  // --- scalar -----------------------------------------------------------------------------------
  const Tangent6<double> D_lin = isotropic_tangent(100e6, ratio);
  const double t_lin = best_ns_per_point(reps, n, [&] {
    for (Eigen::Index i = 0; i < n; ++i) {
      Voigt6<double> s, d;
      for (int k = 0; k < 6; ++k) {
        s(k) = P.stress[k](i);
        d(k) = P.dstrain[k](i);
      }
      linear_elastic_update(D_lin, s, d, ring[i % kRing]);
      for (int k = 0; k < 6; ++k) out_stress[k](i) = s(k);
    }
    g_sink = g_sink + out_stress[0](n / 2) + ring[7](0, 0);
  });
  auto scalar_hypo = [&](Integration rule) {
    long failures = 0;
    const double t = best_ns_per_point(reps, n, [&] {
      failures = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        Voigt6<double> s, d;
        for (int k = 0; k < 6; ++k) {
          s(k) = P.stress[k](i);
          d(k) = P.dstrain[k](i);
        }
        const auto r = hypoelastic_update(
            par, mix, ratio, PointState<double>::from_total_strain(s, P.e_ref(i), P.eps_v(i)), d,
            rule);
        failures += r.ok() ? 0 : 1;
        ring[i % kRing] = r.tangent;
        for (int k = 0; k < 6; ++k) out_stress[k](i) = r.stress(k);
      }
      g_sink = g_sink + out_stress[0](n / 2) + ring[7](0, 0);
    });
    if (failures != 0) std::printf("  (%ld refused points)\n", failures);
    return t;
  };
  const double t_fe = scalar_hypo(Integration::forward_euler);
  const double t_mp = scalar_hypo(Integration::midpoint);

#ifdef GAPSTIFF_HAVE_UMAT
  // The UMAT entry per point (checks, PROPS parsing, STATEV, column-major DDSDDE), midpoint.
  const std::vector<double> props{par.A,     par.alpha, par.n, par.eta, par.phi_tilde, mix.psi_a,
                                  mix.rho_f, mix.rho_a, 0.2,   0.55,    par.sigma_r,   1.0};
  const double t_umat = best_ns_per_point(reps, n, [&] {
    double stress[6], statev[5], ddsdde[36], sse = 0, spd = 0, scd = 0, rpl = 0, ddsddt[6],
                                             drplde[6], drpldt = 0, stran[6] = {0}, dstran[6],
                                             pnewdt = 1e36;
    const double time[2] = {0, 0}, dtime = 1, temp = 0, dtemp = 0, predef[1] = {0}, dpred[1] = {0},
                 coords[3] = {0, 0, 0}, drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, celent = 1,
                 dfgrd[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const char cmname[80] = "GAPSTIFF";
    const int ndi = 3, nshr = 3, ntens = 6, nstatv = 5, nprops = int(props.size()), noel = 1,
              npt = 1, layer = 1, kspt = 1, jstep[4] = {1, 1, 0, 0}, kinc = 1;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int k = 0; k < 6; ++k) {
        stress[k] = P.stress[k](i);
        dstran[k] = P.dstrain[k](i);
      }
      umat_(stress, statev, ddsdde, &sse, &spd, &scd, &rpl, ddsddt, drplde, &drpldt, stran, dstran,
            time, &dtime, &temp, &dtemp, predef, dpred, cmname, &ndi, &nshr, &ntens, &nstatv,
            props.data(), &nprops, coords, drot, &pnewdt, &celent, dfgrd, dfgrd, &noel, &npt,
            &layer, &kspt, jstep, &kinc, sizeof cmname);
      for (int k = 0; k < 6; ++k) out_stress[k](i) = stress[k];
      g_sink = g_sink + ddsdde[21];
    }
  });
#endif

  // --- batched (Eigen arrays, in chunks; the tangent of every point is assembled
  // into a 36 x chunk structure of arrays) ------------------------------------------------------
  const Eigen::Index chunk = std::min<Eigen::Index>(chunk_arg, n);
  std::array<Eigen::ArrayXd, 36> tan_soa;
  for (auto& a : tan_soa) a.resize(chunk);
  const double lambda = D_lin(0, 1), two_g_plus_lambda = D_lin(0, 0), g_lin = D_lin(3, 3);
  const double t_lin_b = best_ns_per_point(reps, n, [&] {
    for (Eigen::Index b = 0; b < n; b += chunk) {
      const Eigen::Index m = std::min(chunk, n - b);
      const auto tr =
          (P.dstrain[0].segment(b, m) + P.dstrain[1].segment(b, m) + P.dstrain[2].segment(b, m))
              .eval();
      for (int k = 0; k < 3; ++k)
        out_stress[k].segment(b, m) =
            P.stress[k].segment(b, m) + lambda * tr + 2 * g_lin * P.dstrain[k].segment(b, m);
      for (int k = 3; k < 6; ++k)
        out_stress[k].segment(b, m) =
            P.stress[k].segment(b, m) + g_lin * P.dstrain[k].segment(b, m);
      for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i)
          tan_soa[i + 6 * j].head(m).setConstant(i == j ? (i < 3 ? two_g_plus_lambda : g_lin)
                                                        : (i < 3 && j < 3 ? lambda : 0.0));
    }
    g_sink = g_sink + out_stress[0](n / 2) + tan_soa[0](0);
  });
  auto batched_hypo = [&](Integration rule) {
    const Tangent6<double> Dh = unit_isotropic_tangent(ratio);
    std::array<Eigen::ArrayXd, 6> s0, d0;
    long failures = 0;
    const double t = best_ns_per_point(reps, n, [&] {
      failures = 0;
      for (Eigen::Index b = 0; b < n; b += chunk) {
        const Eigen::Index m = std::min(chunk, n - b);
        for (int k = 0; k < 6; ++k) {
          s0[k] = P.stress[k].segment(b, m);
          d0[k] = P.dstrain[k].segment(b, m);
        }
        const auto r =
            hypoelastic_update_batch(par, mix, ratio, s0, Eigen::ArrayXd(P.e_ref.segment(b, m)),
                                     Eigen::ArrayXd(P.eps_v.segment(b, m)), d0, rule);
        failures += r.diagnostic.ok() ? 0 : 1;
        for (int k = 0; k < 6; ++k) out_stress[k].segment(b, m) = r.stress[k];
        for (int j = 0; j < 6; ++j)
          for (int i = 0; i < 6; ++i) {
            if (j < 3)
              tan_soa[i + 6 * j].head(m) = Dh(i, j) * r.G_theta + r.c * r.Dde[i];
            else
              tan_soa[i + 6 * j].head(m) = Dh(i, j) * r.G_theta;
          }
      }
      g_sink = g_sink + out_stress[0](n / 2) + tan_soa[0](0);
    });
    if (failures != 0) std::printf("  (%ld refused chunks)\n", failures);
    return t;
  };
  const double t_fe_b = batched_hypo(Integration::forward_euler);
  const double t_mp_b = batched_hypo(Integration::midpoint);

  std::printf(
      "gapstiff-bench-fe: %ld Gauss points, best of %d runs, thread CPU ns per point update "
      "(stress + 6x6 "
      "tangent)\n",
      long(n), reps);
  std::printf("  %-44s %9s %14s\n", "", "ns/update", "x linear");
  std::printf("  %-44s %9.1f %14s\n", "scalar linear elastic (reference)", t_lin, "1.0");
  std::printf("  %-44s %9.1f %14.1f\n", "scalar hypoelastic, forward Euler", t_fe, t_fe / t_lin);
  std::printf("  %-44s %9.1f %14.1f\n", "scalar hypoelastic, midpoint (Newton on p')", t_mp,
              t_mp / t_lin);
#ifdef GAPSTIFF_HAVE_UMAT
  std::printf("  %-44s %9.1f %14.1f\n", "umat_ call, midpoint (checks, STATEV, DDSDDE)", t_umat,
              t_umat / t_lin);
#endif
  std::printf("  %-44s %9.1f %14s\n", "batched linear elastic (reference)", t_lin_b, "1.0");
  std::printf("  %-44s %9.1f %14.1f\n", "batched hypoelastic, forward Euler", t_fe_b,
              t_fe_b / t_lin_b);
  std::printf("  %-44s %9.1f %14.1f\n", "batched hypoelastic, midpoint", t_mp_b, t_mp_b / t_lin_b);
  std::printf(
      "  (batched: Eigen arrays in chunks of %ld points; tangent assembled per point as "
      "a 36-array structure of arrays)\n",
      long(chunk));
  return g_sink == 12345.678 ? 1 : 0;
}
