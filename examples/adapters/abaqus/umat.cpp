// libgapstiff_umat: an Abaqus/Standard-style UMAT for the hypoelastic law of
// gapstiff/elasticity.hpp (G of Eq. 17 with sigma3 = p', constant Poisson's ratio).
// See gapstiff_umat.h for PROPS, STATEV and the conventions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <gapstiff/elasticity.hpp>
#include <gapstiff/gapstiff.hpp>
#include <gapstiff/umat_props.hpp>
#include <mutex>
#include <string>

#include "gapstiff_umat.h"

static_assert(GAPSTIFF_UMAT_NPROPS_MIN == gapstiff::umat_props_required &&
                  GAPSTIFF_UMAT_NPROPS_MAX == gapstiff::umat_props_count,
              "gapstiff_umat.h documents the PROPS of umat_props.hpp");

namespace {

std::mutex g_log_mutex;
gapstiff_umat_log_handler g_log_handler = nullptr;
void* g_log_user = nullptr;

void log_line(const std::string& line) noexcept {
  try {
    std::lock_guard<std::mutex> lock(g_log_mutex);
    if (g_log_handler != nullptr) {
      g_log_handler(line.c_str(), g_log_user);
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    }
  } catch (...) {
    // Nothing sensible left to do: never let an exception reach the Fortran caller.
  }
}

constexpr double kCutBack = 0.5;

struct Call {
  int noel, npt, kinc;
};

std::string where(const Call& c) {
  return "gapstiff_umat: element " + std::to_string(c.noel) + " point " + std::to_string(c.npt) +
         " increment " + std::to_string(c.kinc) + ": ";
}

std::string num(double v) { return gapstiff::Diagnostic::format_number(v); }

// Refuses the increment: STRESS and STATEV untouched, finite fallback tangent, PNEWDT cut.
void refuse(const Call& call, const std::string& why, double* DDSDDE, int ntens, double g_fallback,
            double k_over_g, double* PNEWDT) noexcept {
  if (PNEWDT != nullptr) *PNEWDT = std::min(*PNEWDT, kCutBack);
  if (DDSDDE != nullptr && ntens > 0 && ntens <= 6) {
    const double g = (std::isfinite(g_fallback) && g_fallback > 0) ? g_fallback : 1.0;
    const double k = (std::isfinite(k_over_g) && k_over_g > 0) ? k_over_g : 4.0 / 3.0;
    const auto D = gapstiff::isotropic_tangent(g, g * k);
    for (int j = 0; j < ntens; ++j)
      for (int i = 0; i < ntens; ++i) DDSDDE[i + j * ntens] = D(i, j);
  }
  try {
    log_line(where(call) + why +
             "; increment refused, PNEWDT = " + num(PNEWDT != nullptr ? *PNEWDT : kCutBack));
  } catch (...) {
  }
}

}  // namespace

extern "C" GAPSTIFF_UMAT_API void gapstiff_umat_set_log_handler(gapstiff_umat_log_handler handler,
                                                                void* user) {
  std::lock_guard<std::mutex> lock(g_log_mutex);
  g_log_handler = handler;
  g_log_user = user;
}

extern "C" GAPSTIFF_UMAT_API void umat_(
    double* STRESS, double* STATEV, double* DDSDDE, double* SSE, double* SPD, double* SCD,
    double* RPL, double* DDSDDT, double* DRPLDE, double* DRPLDT, const double* STRAN,
    const double* DSTRAN, const double* /*TIME*/, const double* /*DTIME*/, const double* /*TEMP*/,
    const double* /*DTEMP*/, const double* /*PREDEF*/, const double* /*DPRED*/,
    const char* /*CMNAME*/, const int* NDI, const int* NSHR, const int* NTENS, const int* NSTATV,
    const double* PROPS, const int* NPROPS, const double* /*COORDS*/, const double* /*DROT*/,
    double* PNEWDT, const double* /*CELENT*/, const double* /*DFGRD0*/, const double* /*DFGRD1*/,
    const int* NOEL, const int* NPT, const int* /*LAYER*/, const int* /*KSPT*/,
    const int* /*JSTEP*/, const int* KINC,
    size_t /*CMNAME_len: never read, CMNAME is CHARACTER*80*/) {
  const Call call{NOEL ? *NOEL : -1, NPT ? *NPT : -1, KINC ? *KINC : -1};
  const int ntens = NTENS ? *NTENS : -1;
  double g_fallback = 1.0;
  double k_fallback = 4.0 / 3.0;
  try {
    // --- the call itself ---------------------------------------------------------------------
    if (STRESS == nullptr || STATEV == nullptr || DDSDDE == nullptr || STRAN == nullptr ||
        DSTRAN == nullptr || PROPS == nullptr || NPROPS == nullptr || NSTATV == nullptr ||
        NDI == nullptr || NSHR == nullptr || NTENS == nullptr || PNEWDT == nullptr) {
      refuse(call, "a required argument is a null pointer", nullptr, 0, 1.0, 1.0, PNEWDT);
      return;
    }
    const int ndi = *NDI, nshr = *NSHR, nprops = *NPROPS, nstatv = *NSTATV;
    const bool three_d = ntens == 6 && ndi == 3 && nshr == 3;
    const bool planar = ntens == 4 && ndi == 3 && nshr == 1;
    if (!three_d && !planar) {
      refuse(call,
             "NTENS = " + std::to_string(ntens) + " (NDI = " + std::to_string(ndi) +
                 ", NSHR = " + std::to_string(nshr) +
                 ") is not supported; supported: NTENS = 6 (3D: NDI 3, NSHR 3) and NTENS = 4 "
                 "(plane strain / axisymmetric: NDI 3, NSHR 1)",
             (ntens > 0 && ntens <= 6) ? DDSDDE : nullptr, ntens, 1.0, 1.0, PNEWDT);
      return;
    }

    // --- PROPS ---------------------------------------------------------------------------------
    // (in the order of umat_props.hpp, which gapstiff_umat.h documents)
    const gapstiff::UmatPropsReading props = gapstiff::umat_material_of_props(PROPS, nprops);
    if (!props.problem.empty()) {
      refuse(call, props.problem, DDSDDE, ntens, 1.0, 1.0, PNEWDT);
      return;
    }
    if (nstatv < GAPSTIFF_UMAT_NSTATV_MIN) {
      refuse(call, "NSTATV = " + std::to_string(nstatv) + "; expected >= 2 (e, phi_a)", DDSDDE,
             ntens, 1.0, 1.0, PNEWDT);
      return;
    }
    const gapstiff::Parameters<double>& par = props.material.parameters;
    const gapstiff::Mixture& mix = props.material.mixture;
    const double nu = props.material.nu;
    const double e0 = props.material.e0;
    const gapstiff::Integration rule = props.material.rule;
    gapstiff::Diagnostic d = gapstiff::check_umat_material(props.material);
    if (!d.ok()) {
      refuse(call, "invalid PROPS: " + d.message(), DDSDDE, ntens, 1.0, 1.0, PNEWDT);
      return;
    }
    const auto ratio = gapstiff::BulkShearRatio::from_poisson(nu);
    k_fallback = ratio.k_over_g;
    g_fallback = par.A * par.sigma_r;  // a finite, positive stiffness scale for refusals

    // --- state --------------------------------------------------------------------------------
    gapstiff::Voigt6<double> s0 = gapstiff::Voigt6<double>::Zero();
    gapstiff::Voigt6<double> de = gapstiff::Voigt6<double>::Zero();
    for (int i = 0; i < ntens; ++i) {
      s0(i) = STRESS[i];
      de(i) = DSTRAN[i];
    }
    // Eq. (4) from the total strain: tr(STRAN) is ln J for Abaqus' logarithmic strain, so
    // e = (1 + e0) J - 1 holds exactly in finite strain too.
    const double eps_v0 = -(STRAN[0] + STRAN[1] + STRAN[2]);
    const auto state = gapstiff::PointState<double>::from_total_strain(s0, e0, eps_v0);
    const auto r = gapstiff::hypoelastic_update(par, mix, ratio, state, de, rule);
    if (!r.ok()) {
      refuse(call,
             "invalid state (p' = " + num(gapstiff::mean_effective_stress(s0)) +
                 ", e = " + num(state.void_ratio()) +
                 ", d eps_v = " + num(-(de(0) + de(1) + de(2))) + "): " + r.diagnostic.message(),
             DDSDDE, ntens, g_fallback, k_fallback, PNEWDT);
      return;
    }

    // e exactly as Eq. (4) of the total strain at the end of the increment (STRAN + DSTRAN, the
    // STRAN of the next call); the update's own e differs from it by rounding only.
    const double eps_v1 =
        -((STRAN[0] + DSTRAN[0]) + (STRAN[1] + DSTRAN[1]) + (STRAN[2] + DSTRAN[2]));
    const double e1 = gapstiff::void_ratio_after_volumetric_strain_unchecked(e0, eps_v1);
    const double phi_a1 =
        gapstiff::coarse_volume_fraction_unchecked(e1, mix.psi_a, mix.rho_f, mix.rho_a);
    const double G1 =
        gapstiff::shear_modulus_unchecked(par, mix, gapstiff::State<double>(e1, r.p_mean));

    // --- outputs ------------------------------------------------------------------------------
    double work = 0.0;
    for (int i = 0; i < ntens; ++i) work += 0.5 * (s0(i) + r.stress(i)) * de(i);
    for (int i = 0; i < ntens; ++i) STRESS[i] = r.stress(i);
    for (int j = 0; j < ntens; ++j)
      for (int i = 0; i < ntens; ++i) DDSDDE[i + j * ntens] = r.tangent(i, j);
    const double sv[GAPSTIFF_UMAT_NSTATV_USED] = {e1, phi_a1, eps_v1, G1, r.p_mean};
    for (int i = 0; i < std::min(nstatv, GAPSTIFF_UMAT_NSTATV_USED); ++i) STATEV[i] = sv[i];
    if (SSE != nullptr) *SSE += work;  // hypoelastic: the work done, not a stored energy
    if (SPD != nullptr) *SPD += 0.0;
    if (SCD != nullptr) *SCD += 0.0;
    if (RPL != nullptr) *RPL = 0.0;
    if (DRPLDT != nullptr) *DRPLDT = 0.0;
    for (int i = 0; i < ntens; ++i) {
      if (DDSDDT != nullptr) DDSDDT[i] = 0.0;
      if (DRPLDE != nullptr) DRPLDE[i] = 0.0;
    }
  } catch (const std::exception& ex) {
    refuse(call, std::string("internal error: ") + ex.what(),
           (ntens > 0 && ntens <= 6) ? DDSDDE : nullptr, ntens, g_fallback, k_fallback, PNEWDT);
  } catch (...) {
    refuse(call, "internal error (unknown exception)", (ntens > 0 && ntens <= 6) ? DDSDDE : nullptr,
           ntens, g_fallback, k_fallback, PNEWDT);
  }
}
