// libFuzzer target: the Abaqus-style UMAT on arbitrary PROPS, STATEV, STRESS, STRAN, DSTRAN and
// element sizes. It never crashes and never throws across extern "C"; it either updates the
// stress and tangent to finite values or leaves STRESS untouched and asks for a smaller increment
// (PNEWDT < 1).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "gapstiff_umat.h"

namespace {
void quiet(const char*, void*) {}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_umat: %s\n", what);
  std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gapstiff_umat_set_log_handler(quiet, nullptr);
  // A valid baseline (isotropic 100 kPa, the DEM spherical preset), overwritten by the input.
  double props[12] = {140e3, 3.9, 0.37, 2.8, 0.74, 0.3, 2650, 2650, 0.25, 0.6, 100e3, 1};
  double stress[6] = {-100e3, -100e3, -100e3, 0, 0, 0};
  double stran[6] = {0, 0, 0, 0, 0, 0};
  double dstran[6] = {-1e-5, 0, 0, 0, 0, 0};
  double statev[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  unsigned char choice[3] = {2, 0, 5};  // NPROPS - 10, element type, NSTATV
  std::size_t at = 0;
  auto take = [&](void* dst, std::size_t n) {
    const std::size_t k = at < size ? (size - at < n ? size - at : n) : 0;
    if (k > 0) std::memcpy(dst, data + at, k);
    at += n;
  };
  take(choice, sizeof choice);
  take(props, sizeof props);
  take(stress, sizeof stress);
  take(stran, sizeof stran);
  take(dstran, sizeof dstran);
  take(statev, sizeof statev);

  const int nprops = 8 + choice[0] % 6;  // 8..13: the invalid counts too
  const int ntens = (choice[1] % 3 == 0) ? 6 : (choice[1] % 3 == 1 ? 4 : 3);
  const int ndi = ntens == 3 ? 2 : 3, nshr = ntens - ndi;
  const int nstatv = choice[2] % 9;  // 0..8
  double stress_before[6];
  std::memcpy(stress_before, stress, sizeof stress);
  double ddsdde[36], sse = 0, spd = 0, scd = 0, rpl = 0, ddsddt[6], drplde[6], drpldt = 0;
  double time[2] = {0, 0}, dtime = 1, temp = 0, dtemp = 0, predef = 0, dpred = 0, coords[3] = {};
  double drot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, pnewdt = 1, celent = 1;
  double dfgrd0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, dfgrd1[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const int noel = 1, npt = 1, layer = 1, kspt = 1, jstep[4] = {1, 1, 0, 0}, kinc = 1;
  char cmname[80];
  std::memset(cmname, ' ', sizeof cmname);
  umat_(stress, statev, ddsdde, &sse, &spd, &scd, &rpl, ddsddt, drplde, &drpldt, stran, dstran,
        time, &dtime, &temp, &dtemp, &predef, &dpred, cmname, &ndi, &nshr, &ntens, &nstatv, props,
        &nprops, coords, drot, &pnewdt, &celent, dfgrd0, dfgrd1, &noel, &npt, &layer, &kspt, jstep,
        &kinc, sizeof cmname);
  if (pnewdt < 1.0) {
    // Refused: the stress is left as it was.
    if (std::memcmp(stress, stress_before, sizeof stress) != 0)
      fail("refused increment changed STRESS");
  } else {
    for (int i = 0; i < ntens; ++i) {
      if (!std::isfinite(stress[i])) fail("accepted increment with a non-finite stress");
    }
    for (int i = 0; i < ntens * ntens; ++i) {
      if (!std::isfinite(ddsdde[i])) fail("accepted increment with a non-finite tangent");
    }
  }
  return 0;
}
