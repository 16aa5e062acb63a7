"""The package as `cmake --install` puts it under a prefix: imported from there (PYTHONPATH =
<prefix>/<GAPSTIFF_PYTHON_INSTALL_DIR>), with its stub and marker beside the module."""

import os
import pathlib

import pytest


def test_imports_from_the_install_prefix():
    import gapstiff as gs

    prefix = pathlib.Path(os.environ["GAPSTIFF_INSTALL_PREFIX"]).resolve()
    package = pathlib.Path(gs.__file__).resolve().parent
    assert prefix in package.parents, (prefix, package)
    assert package.parent == (prefix / os.environ["GAPSTIFF_PYTHON_INSTALL_DIR"]).resolve()
    for name in ("__init__.pyi", "units.pyi", "py.typed"):
        assert (package / name).is_file(), name
    assert list(package.glob("_gapstiff*.so"))
    # Table 1's Series-1 state at psi_a = 28.9 %, 100 kPa, by Eqs. (2), (3), (10)-(17) written out
    p = gs.presets["dem-spherical"].parameters
    e, psi = 0.517, 0.289
    e_m = e / (1 - psi)
    phi = psi / (1 + e)
    want = p.A * p.sigma_r * e_m ** -p.alpha * (p.phi_tilde / (p.phi_tilde - phi)) ** p.eta
    assert gs.shear_modulus(e, 100e3, psi) == pytest.approx(want, rel=1e-13)
