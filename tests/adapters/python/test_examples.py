"""The scripts of examples/python run: the main job (the fit and its two-panel picture with
matplotlib) and the probe of the packing LAMMPS wrote."""

import os
import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python"


def run(script, *args, cwd):
    return subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


def test_main_job_draws_both_panels(tmp_path, data_dir):
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (python3-matplotlib)")
    import gapstiff
    if gapstiff.Calibration is None:
        pytest.skip("this build has no calibration (Ceres)")
    picture = tmp_path / "fit.png"
    done = run("main_job.py", data_dir / "dem-spherical.csv", picture, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "Parameters (Table 2 layout" in done.stdout
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and picture.stat().st_size > 20000


def test_probe_of_a_lammps_packing(tmp_path):
    packing = os.environ.get("GAPSTIFF_DEM_PACKING")
    if not packing:
        pytest.skip("GAPSTIFF_DEM_PACKING is not set (CTest sets it)")
    done = run("probe_lammps.py", packing, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "G (triaxial)" in done.stdout and "C / MPa" in done.stdout
