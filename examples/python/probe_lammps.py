"""The state and the small-strain stiffness of a packing LAMMPS wrote (atom_style sphere data,
plain or gzip), from Python: the static probe's K, G (Eq. 7, triaxial) and 6x6 tensor, and the
model's G at the same state (Eq. 12 + Eq. 17) for comparison.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/probe_lammps.py [PACKING]
"""

import pathlib
import sys

import numpy as np

import gapstiff

HERE = pathlib.Path(__file__).resolve().parent


def main():
    packing = (sys.argv[1] if len(sys.argv) > 1
               else str(HERE.parent.parent / "tests" / "dem" / "data" / "lammps-written-160.data.gz"))
    probe = gapstiff.dem.probe(packing)  # Ctrl-C stops it (KeyboardInterrupt)
    print(probe.report)
    np.set_printoptions(precision=4, suppress=False, linewidth=120)
    print("C / MPa (Voigt 11 22 33 23 13 12):")
    print(probe.C / 1e6)
    print(f"K = {probe.K / 1e6:.4g} MPa, G (triaxial) = {probe.G / 1e6:.4g} MPa, "
          f"G of the isotropic projection = {probe.G_iso / 1e6:.4g} MPa")
    # the packing's fines only: phi_a = 0, the matrix void ratio is e
    if probe.phi_a == 0.0:
        G_model = gapstiff.shear_modulus(probe.e, probe.sigma3, preset="dem-spherical")
        print(f"model, Table 2 dem-spherical, at e = {probe.e:.4f}, sigma3 = "
              f"{probe.sigma3 / 1e3:.4g} kPa: G = {G_model / 1e6:.4g} MPa")


if __name__ == "__main__":
    main()
