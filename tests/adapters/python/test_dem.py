"""gapstiff.dem.probe against gapstiff-dem-probe on the packing LAMMPS wrote (the DEM tests'
160-body packing): the same JSON document and table; K and G of the static probe as the Voigt
averages of its 6x6 tensor, re-derived here; the refusals; the GIL released while it runs; and
Ctrl-C: SIGINT to a process in a long probe raises KeyboardInterrupt within a second, with
nothing written."""

import hashlib
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import gapstiff

PROGRAM = os.environ.get("GAPSTIFF_DEM_PROBE")
PACKING = os.environ.get("GAPSTIFF_DEM_PACKING")
pytestmark = pytest.mark.skipif(not (PROGRAM and PACKING),
                                reason="GAPSTIFF_DEM_PROBE, GAPSTIFF_DEM_PACKING not set (CTest sets them)")


def run_program(*args):
    done = subprocess.run([PROGRAM, *map(str, args)], capture_output=True, text=True, timeout=120)
    return done


def without_times(document):
    copy = dict(document)
    copy.pop("seconds")
    copy.pop("probe_seconds", None)
    return copy


def table_without_times(text):
    return re.sub(r"probe time .*\n", "", text)


@pytest.mark.parametrize("options,kwargs", [
    ([], {}),
    (["--probe", "dynamic", "--probe-steps", "1000", "--settle-max", "2000"],
     {"probe": "dynamic", "probe_steps": 1000, "settle_max": 2000}),
    (["--no-probe", "--no-settle"], {"probe": None, "settle": False}),
])
def test_equals_the_program(options, kwargs):
    done = run_program(PACKING, "--json", *options)
    assert done.returncode == 0, done.stderr
    result = gapstiff.dem.probe(PACKING, **kwargs)
    assert without_times(result.to_dict()) == without_times(json.loads(done.stdout))
    table = run_program(PACKING, *options)
    assert table_without_times(result.report) == table_without_times(table.stdout)


def test_the_static_probe_as_numbers():
    r = gapstiff.dem.probe(PACKING)
    C = r.C
    assert isinstance(C, np.ndarray) and C.shape == (6, 6) and C.dtype == np.float64
    np.testing.assert_allclose(C, C.T, rtol=0, atol=1e-6 * np.abs(C).max())
    assert np.all(np.linalg.eigvalsh((C + C.T) / 2) > 0)  # a stable packing
    # the Voigt averages of C (engineering shear strains), written out
    K = (C[0, 0] + C[1, 1] + C[2, 2] + 2 * (C[0, 1] + C[0, 2] + C[1, 2])) / 9
    G = ((C[0, 0] + C[1, 1] + C[2, 2]) - (C[0, 1] + C[0, 2] + C[1, 2])
         + 3 * (C[3, 3] + C[4, 4] + C[5, 5])) / 15
    assert r.K == pytest.approx(K, rel=1e-12)
    assert r.G_iso == pytest.approx(G, rel=1e-12)
    # the triaxial G of Eq. (7) from C: q / (3 eps_s) under axial (z) strain with the lateral
    # stresses held and no shear strain: the compliance of the normal block, S = C[:3, :3]^-1
    S = np.linalg.inv(C[:3, :3])
    E_z = 1 / S[2, 2]
    nu_zx, nu_zy = -S[0, 2] * E_z, -S[1, 2] * E_z
    # deps_s = 2/3 (deps_z - (deps_x + deps_y)/2), dq = dsigma_z
    eps_s = 2 / 3 * (1 + (nu_zx + nu_zy) / 2) / E_z
    assert r.G == pytest.approx(1 / (3 * eps_s), rel=1e-6)
    assert r.n == 160 and 0 < r.e < 1 and r.p > 0 and r.Z > 3


def test_refusals():
    missing = "/nonexistent/packing.data"
    done = run_program(missing)
    assert done.returncode == 2
    with pytest.raises(gapstiff.InputError) as e:
        gapstiff.dem.probe(missing)
    assert "gapstiff-dem-probe: " + str(e.value) == done.stderr.strip()
    with pytest.raises(gapstiff.InputError, match="probe"):
        gapstiff.dem.probe(PACKING, probe="quasi-static")
    with pytest.raises(gapstiff.InputError, match="sigma3"):
        gapstiff.dem.probe(PACKING, sigma3=-1.0)
    with pytest.raises(gapstiff.InputError, match="type_map"):
        gapstiff.dem.probe(PACKING, type_map="1:sand")


def test_the_gil_is_released():
    done = []
    worker = threading.Thread(target=lambda: done.append(
        gapstiff.dem.probe(PACKING, probe="dynamic", settle=False, probe_steps=20000)))
    worker.start()
    time.sleep(0.1)
    count = 0
    while worker.is_alive() and count < 10**6:  # Python runs beside the probe
        count += 1
    assert count == 10**6 and worker.is_alive()
    worker.join()
    assert done and done[0].G > 0


CHILD = """
import sys, time
import gapstiff
print("started", flush=True)
try:
    gapstiff.dem.probe(sys.argv[1], probe="dynamic", settle=False, probe_steps=10**9)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(0)
sys.exit(3)
"""


def test_ctrl_c_raises_keyboard_interrupt(tmp_path):
    before = hashlib.sha256(pathlib.Path(PACKING).read_bytes()).hexdigest()
    child = subprocess.Popen([sys.executable, "-c", CHILD, PACKING], stdout=subprocess.PIPE,
                             text=True, cwd=tmp_path)
    assert child.stdout.readline().strip() == "started"
    time.sleep(1.0)  # well into the probe
    assert child.poll() is None
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    rest, _ = child.communicate(timeout=30)
    elapsed = time.monotonic() - sent
    assert child.returncode == 0 and rest.strip() == "KeyboardInterrupt"
    assert elapsed < 1.0
    assert list(tmp_path.iterdir()) == []  # nothing written
    assert hashlib.sha256(pathlib.Path(PACKING).read_bytes()).hexdigest() == before


def test_to_dict_round_trips_and_nothing_is_kept(resident_kib):
    r = gapstiff.dem.probe(PACKING, settle=False)
    d = r.to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    np.testing.assert_array_equal(np.array(d["C_6x6_Pa"]), r.C)

    for _ in range(10):
        gapstiff.dem.probe(PACKING, probe=None, settle=False).to_dict()
    before = resident_kib()
    for _ in range(60):  # a packing of 160 bodies and its contacts kept per call: megabytes
        gapstiff.dem.probe(PACKING, probe=None, settle=False).to_dict()
    assert resident_kib() - before < 1024
