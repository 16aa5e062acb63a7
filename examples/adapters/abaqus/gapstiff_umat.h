/* gapstiff_umat.h: the C interface of libgapstiff_umat (an Abaqus/Standard-style UMAT).
 *
 * The entry point has the exact Abaqus/Standard UMAT argument list, every argument by reference
 * as Fortran passes it, plus the hidden length of CMNAME (CHARACTER*80) that gfortran and Intel
 * Fortran append by value (size_t since gfortran 8, int before; it is last and never read, so
 * either caller works). The 36th argument is JSTEP(4) in current manuals, KSTEP in older ones
 * (read neither). The symbol is `umat_` (the Linux Fortran mangling of UMAT);
 * tests/adapters/abaqus calls it from Fortran as `CALL UMAT(...)`.
 *
 * PROPS (1-based, stresses in the model's stress unit, SI Pa unless PROPS(11) says otherwise;
 * the order is gapstiff/umat_props.hpp's, which the UMAT, its driver and the *USER MATERIAL card
 * of gapstiff-calibrate --abaqus-props share):
 *    1 A          Hardin coefficient of Eq. (11), dimensionless (Table 2's printed A x 1000)
 *    2 alpha      void-ratio exponent of Eq. (11)
 *    3 n          stress exponent of Eq. (10)
 *    4 eta        structure parameter of Eq. (16)
 *    5 phi_tilde  densest packing fraction of the aggregates, Eq. (14b)
 *    6 psi_a      coarse mass fraction (conserved)
 *    7 rho_f      particle density of the fines (any unit; only rho_f / rho_a enters)
 *    8 rho_a      particle density of the aggregates (same unit)
 *    9 nu         Poisson's ratio (constant; K = 2(1 + nu) / (3(1 - 2 nu)) G)
 *   10 e0         void ratio at zero strain (STRAN = 0)
 *   11 sigma_r    optional: reference stress of Eq. (10) in the model's stress unit (100e3 = Pa)
 *   12 rule       optional: integration rule, 0 forward Euler, 1 midpoint (default), 2 backward
 *                 Euler
 * NPROPS must be 10, 11 or 12.
 *
 * STATEV (NSTATV >= 2; entries beyond NSTATV are not written, entries beyond 5 are untouched):
 *    1 e          void ratio, Eq. (4) from e0 and the total strain STRAN + DSTRAN
 *    2 phi_a      coarse volume fraction, Eq. (2)
 *    3 eps_v      compressive volumetric strain -(E11 + E22 + E33)
 *    4 G          shear modulus at the end of the increment, Eq. (17) with sigma3 = p'
 *    5 p'         mean effective stress -(S11 + S22 + S33) / 3
 *
 * Supported element types: NTENS = 6 (NDI = 3, NSHR = 3: 3D) and NTENS = 4 (NDI = 3, NSHR = 1:
 * plane strain, axisymmetric). Order 11, 22, 33, 12, 13, 23, engineering shear strains,
 * tension-positive stress, DDSDDE column-major.
 *
 * Invalid input (tension or zero p', phi_a >= phi_tilde, e <= 0, bad PROPS, NPROPS, NSTATV,
 * NTENS, a failed Newton iteration, any exception) never propagates: the routine leaves STRESS
 * and STATEV unchanged, writes a finite fallback DDSDDE, sets PNEWDT = min(PNEWDT, 0.5) and
 * sends one line to the log handler (default: stderr, which Abaqus copies into the .log file).
 */
#ifndef GAPSTIFF_UMAT_H
#define GAPSTIFF_UMAT_H

#include <stddef.h>

#if defined(_WIN32)
#define GAPSTIFF_UMAT_API __declspec(dllexport)
#else
#define GAPSTIFF_UMAT_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

GAPSTIFF_UMAT_API void umat_(double* STRESS, double* STATEV, double* DDSDDE, double* SSE,
                             double* SPD, double* SCD, double* RPL, double* DDSDDT,
                             double* DRPLDE, double* DRPLDT, const double* STRAN,
                             const double* DSTRAN, const double* TIME, const double* DTIME,
                             const double* TEMP, const double* DTEMP, const double* PREDEF,
                             const double* DPRED, const char* CMNAME, const int* NDI,
                             const int* NSHR, const int* NTENS, const int* NSTATV,
                             const double* PROPS, const int* NPROPS, const double* COORDS,
                             const double* DROT, double* PNEWDT, const double* CELENT,
                             const double* DFGRD0, const double* DFGRD1, const int* NOEL,
                             const int* NPT, const int* LAYER, const int* KSPT,
                             const int* JSTEP, const int* KINC, size_t CMNAME_len);

/* The log channel: handler(message, user) receives one line (no trailing newline) per refused
 * increment. Pass NULL to restore the default (stderr). Thread-safe; calls are serialised. */
typedef void (*gapstiff_umat_log_handler)(const char* message, void* user);
GAPSTIFF_UMAT_API void gapstiff_umat_set_log_handler(gapstiff_umat_log_handler handler,
                                                     void* user);

/* The number of PROPS entries documented above (10 required, up to 12). */
#define GAPSTIFF_UMAT_NPROPS_MIN 10
#define GAPSTIFF_UMAT_NPROPS_MAX 12
#define GAPSTIFF_UMAT_NSTATV_MIN 2
#define GAPSTIFF_UMAT_NSTATV_USED 5

#ifdef __cplusplus
}
#endif

#endif /* GAPSTIFF_UMAT_H */
