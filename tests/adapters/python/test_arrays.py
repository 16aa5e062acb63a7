"""Arrays: numpy's broadcasting, both dtypes, any strides, 0-d and empty arrays, out=, and no
copy of contiguous input. The array kernel's value of a state does not depend on where the
state sits in the array, so every layout must give exactly the values of its contiguous copy."""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import gapstiff as gs

RNG = np.random.default_rng(2026)


def states(n):
    return RNG.uniform(0.45, 0.9, n), RNG.uniform(20e3, 400e3, n)


def test_broadcasting_follows_numpy():
    e = np.linspace(0.5, 0.8, 3).reshape(3, 1)
    s3 = np.array([50e3, 100e3, 200e3, 400e3])
    G = gs.shear_modulus(e, s3, 0.289)
    assert G.shape == (3, 4)
    E, S = np.broadcast_arrays(e, s3)
    assert np.array_equal(G, gs.shear_modulus(E.copy(), S.copy(), 0.289))
    # psi_a broadcasts too, one Mixture per run of equal values
    psi = np.array([[0.0], [0.15], [0.3]])
    G = gs.shear_modulus(e.T, s3[:3].reshape(3, 1), psi)
    assert G.shape == (3, 3)
    for i in range(3):
        row = gs.shear_modulus(e.ravel(), np.full(3, s3[i]), float(psi[i, 0]))
        assert np.array_equal(G[i], row)
    # mu_sigma and a higher rank
    mu = np.array([0.9, 1.0, 1.1]).reshape(3, 1, 1)
    G = gs.shear_modulus(e, s3, 0.1, mu)
    assert G.shape == (3, 3, 4)
    E, S, M = np.broadcast_arrays(e, s3, mu)
    assert np.array_equal(G, gs.shear_modulus(E.copy(), S.copy(), 0.1, M.copy()))
    # the relations too
    assert gs.matrix_void_ratio(e, s3 / 1e6).shape == (3, 4)
    with pytest.raises(ValueError, match=r"do not broadcast together: e \(3,\), sigma3 \(2,\), "
                                         r"mu_sigma \(\), psi_a \(\)"):
        gs.shear_modulus(e.ravel(), np.ones(2), 0.1)


def test_lists_and_python_numbers_are_arrays():
    G = gs.shear_modulus([0.5, 0.6], 100e3, 0.2)
    assert isinstance(G, np.ndarray) and G.dtype == np.float64
    assert np.array_equal(G, gs.shear_modulus(np.array([0.5, 0.6]), 100e3, 0.2))
    assert isinstance(gs.shear_modulus(0.5, 100e3, 0.2), float)
    assert isinstance(gs.shear_modulus(1, 100000, 0), float)


def test_dtypes():
    e, s3 = states(100)
    G64 = gs.shear_modulus(e, s3, 0.3)
    assert G64.dtype == np.float64
    # float32 states give float32 G through the float kernel (within float precision of double)
    G32 = gs.shear_modulus(e.astype(np.float32), s3.astype(np.float32), 0.3)
    assert G32.dtype == np.float32
    G_of_rounded = gs.shear_modulus(e.astype(np.float32).astype(np.float64),
                                    s3.astype(np.float32).astype(np.float64), 0.3)
    np.testing.assert_allclose(G32, G_of_rounded, rtol=2e-6)
    assert not np.array_equal(G32.astype(np.float64), G_of_rounded)  # float arithmetic, not cast
    # Python numbers adapt to float32 arrays; a float64 array makes the call float64
    assert gs.shear_modulus(e.astype(np.float32), 100e3, 0.3).dtype == np.float32
    assert gs.shear_modulus(e.astype(np.float32), s3, 0.3).dtype == np.float64
    # psi_a is a mixture constant (a double in the library), whatever its dtype
    assert gs.shear_modulus(e, s3, np.float32(0.25)).dtype == np.float64
    assert np.array_equal(gs.shear_modulus(e, s3, np.float32(0.25)),
                          gs.shear_modulus(e, s3, float(np.float32(0.25))))
    # integers and other real dtypes are converted to float64
    assert np.array_equal(gs.shear_modulus(np.array([1, 2]), np.array([100000, 200000]), 0.1),
                          gs.shear_modulus(np.array([1.0, 2.0]), np.array([1e5, 2e5]), 0.1))
    assert gs.matrix_void_ratio(np.array([0.5], dtype=np.float16), 0.2).dtype == np.float64
    # a numpy float32 scalar alone gives a float32 numpy scalar
    g = gs.shear_modulus(np.float32(0.5), np.float32(1e5), 0.2)
    assert isinstance(g, np.float32)
    for bad, name in [(np.array([0.5 + 1j]), "complex128"), (np.array(["0.5"]), "<U3"),
                      (np.array([0.5], dtype=object), "object")]:
        with pytest.raises(TypeError, match=f"e has dtype {name}; allowed: real numbers"):
            gs.shear_modulus(bad, 1e5)
    with pytest.raises(TypeError, match="sigma3 has dtype object"):
        gs.shear_modulus(0.5, {"a": 1})


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_any_stride_gives_the_values_of_the_contiguous_copy(dtype):
    base_e, base_s = states(6000)
    base_e, base_s = base_e.astype(dtype), base_s.astype(dtype)
    e2 = base_e.reshape(60, 100)
    s2 = base_s.reshape(60, 100)
    layouts = {
        "every third": (base_e[::3], base_s[::3]),
        "reversed": (base_e[::-1], base_s[::-1]),
        "transposed": (e2.T, s2.T),
        "fortran": (np.asfortranarray(e2), np.asfortranarray(s2)),
        "columns": (e2[:, ::7], s2[:, ::7]),
        "rows and reversed": (e2[::2, ::-1], s2[::2, ::-1]),
        "byte-swapped": (base_e.astype(base_e.dtype.newbyteorder()), base_s),
    }
    raw = np.zeros(base_e.nbytes + 1, dtype=np.uint8)
    unaligned = np.frombuffer(raw.data, dtype=dtype, count=base_e.size, offset=1)
    unaligned[:] = base_e
    layouts["unaligned"] = (unaligned, base_s)
    for name, (e, s3) in layouts.items():
        want = gs.shear_modulus(np.ascontiguousarray(e), np.ascontiguousarray(s3), 0.3)
        got = gs.shear_modulus(e, s3, 0.3)
        assert got.dtype == dtype and got.shape == np.shape(e), name
        assert np.array_equal(got, want), name
        assert np.array_equal(gs.coarse_volume_fraction(e, 0.3),
                              gs.coarse_volume_fraction(np.ascontiguousarray(e), 0.3)), name
        g = gs.shear_modulus_gradient(e, s3, 0.3)
        assert np.array_equal(g.dG_de, gs.shear_modulus_gradient(
            np.ascontiguousarray(e), np.ascontiguousarray(s3), 0.3).dG_de), name


def test_zero_dimensional_and_empty_arrays():
    g0 = gs.shear_modulus(np.array(0.517), np.array(100e3), 0.289)
    assert isinstance(g0, np.float64)
    assert g0 == gs.shear_modulus(np.array([0.517]), 100e3, 0.289)[0]
    assert g0 == pytest.approx(gs.shear_modulus(0.517, 100e3, 0.289), rel=1e-14)
    for shape in [(0,), (2, 0), (0, 3)]:
        for dtype in (np.float64, np.float32):
            empty = np.ones(shape, dtype=dtype)
            G = gs.shear_modulus(empty, 1e5, 0.2)
            assert G.shape == shape and G.dtype == dtype
            assert gs.shear_modulus_gradient(empty, 1e5).dlnG_de.shape == shape
            assert gs.matrix_void_ratio(empty, 0.2).shape == shape
    # the constants are checked even when there is no state
    bad = gs.Parameters(A=-1.0, alpha=1.0, n=0.5, eta=1.0, phi_tilde=0.6)
    with pytest.raises(gs.InvalidState, match="A = -1 is out of range"):
        gs.shear_modulus(np.empty(0), 1e5, parameters=bad)
    with pytest.raises(gs.InvalidState, match="psi_a = 1.5 is out of range"):
        gs.shear_modulus(np.empty(0), 1e5, 1.5)
    with pytest.raises(gs.InvalidState, match="rho_f = -1 is out of range"):
        gs.matrix_void_ratio(np.empty(0), 0.2, rho_f=-1.0)


def test_out_is_written_in_place():
    e, s3 = states(1000)
    want = gs.shear_modulus(e, s3, 0.2)
    out = np.empty_like(e)
    got = gs.shear_modulus(e, s3, 0.2, out=out)
    assert got is out and np.array_equal(out, want)
    assert np.shares_memory(got, out)
    # a strided out, an out that is an input, an out overlapping an input shifted
    buf = np.zeros(2000)
    gs.shear_modulus(e, s3, 0.2, out=buf[::2])
    assert np.array_equal(buf[::2], want) and not buf[1::2].any()
    e_copy = e.copy()
    gs.shear_modulus(e_copy, s3, 0.2, out=e_copy)
    assert np.array_equal(e_copy, want)
    a = np.concatenate([e, [0.5]])
    gs.shear_modulus(a[:-1], s3, 0.2, out=a[1:])
    assert np.array_equal(a[1:], want)
    x = np.array([0.5, 0.6])
    assert gs.matrix_void_ratio(x, 0.2, out=x) is x
    # out must fit
    with pytest.raises(TypeError, match="out has dtype float32; the result is float64"):
        gs.shear_modulus(e, s3, out=np.empty(1000, np.float32))
    with pytest.raises(ValueError, match=r"out has shape \(999,\); the arguments broadcast to "
                                         r"\(1000,\)"):
        gs.shear_modulus(e, s3, out=np.empty(999))
    ro = np.empty(1000)
    ro.flags.writeable = False
    with pytest.raises(ValueError, match="out is read-only"):
        gs.shear_modulus(e, s3, out=ro)
    with pytest.raises(TypeError, match="out must be a numpy array"):
        gs.shear_modulus(e, s3, out=[0.0] * 1000)


PEAK_SCRIPT = textwrap.dedent(r"""
    import json, sys
    import numpy as np
    import gapstiff as gs

    def kib(field):
        for line in open("/proc/self/status"):
            if line.startswith(field + ":"):
                return int(line.split()[1])

    def reset_peak():
        try:
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")
        except OSError:
            pass

    n = 2_000_000                                    # 16 MB of float64 per argument
    dtype = np.dtype(sys.argv[1])
    e = np.full(n, 0.6, dtype)                       # built in place: no temporaries
    s3 = np.full(n, 1e5, dtype)
    mu = np.full(n, 0.9, dtype)
    out = np.full(n, 0.0, dtype)
    wide = np.full(2 * n, 0.6, dtype)
    calls = {
        "shear_modulus": lambda: gs.shear_modulus(e, s3, 0.2, mu, out=out),
        "shear_modulus default mu_sigma": lambda: gs.shear_modulus(e, s3, 0.2, out=out),
        "shear_modulus strided": lambda: gs.shear_modulus(wide[::2], s3, 0.2, mu, out=out),
        "matrix_void_ratio": lambda: gs.matrix_void_ratio(e, 0.2, out=out),
        "numpy's exp (a 16 MB result, the control)": lambda: np.exp(e),
    }
    growth = {}
    for name, call in calls.items():
        call()
        reset_peak()
        before_rss, before_peak = kib("VmRSS"), kib("VmHWM")
        call()
        growth[name] = {"peak_growth_kib": kib("VmHWM") - before_rss,
                        "peak_before_over_rss_kib": before_peak - before_rss}
    print(json.dumps({"argument_kib": e.nbytes // 1024, "growth": growth}))
""")


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_contiguous_input_is_not_copied(dtype):
    """The peak resident memory of a call on 2e6 states, its output given, grows by less than a
    quarter of one argument (a copy of any argument would add all of it; the gathering of
    strided arguments uses blocks of 4096 values); numpy's exp, which allocates its result,
    shows that the measurement sees a copy."""
    done = subprocess.run([sys.executable, "-c", PEAK_SCRIPT, dtype], capture_output=True,
                          text=True, env=os.environ, timeout=300)
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    size = report["argument_kib"]
    for name, g in report["growth"].items():
        # the peak was reset to (or already was) the resident size before the call
        assert g["peak_before_over_rss_kib"] < size // 8, (name, g)
        if name.startswith("numpy"):
            assert g["peak_growth_kib"] > 0.9 * size, (name, g)
        else:
            assert g["peak_growth_kib"] < size // 4, (name, g)


def test_inputs_are_not_modified():
    e, s3 = states(5000)
    e_before, s_before = e.copy(), s3.copy()
    gs.shear_modulus(e, s3, 0.3)
    gs.shear_modulus_gradient(e[::2], s3[::2], 0.3)
    assert np.array_equal(e, e_before) and np.array_equal(s3, s_before)
    frozen = e.copy()
    frozen.flags.writeable = False
    assert np.array_equal(gs.shear_modulus(frozen, s3, 0.3), gs.shear_modulus(e, s3, 0.3))
