"""gapstiff.hypoelastic_update against the UMAT (libgapstiff_umat through its C ABI, called as
Abaqus calls it: umat_caller.py) on the same strain paths, against a finite-difference tangent
and the increment's own secant, and its refusals per point."""

import os

import numpy as np
import pytest

import gapstiff as gs
from umat_caller import UmatPoint, load

PRESET = gs.presets["dem-spherical"]
PSI_A, NU, E0 = 0.2, 0.25, 0.55
RULES = {"forward-euler": 0.0, "midpoint": 1.0, "backward-euler": 2.0}


@pytest.fixture(scope="module")
def umat():
    path = os.environ.get("GAPSTIFF_UMAT_LIBRARY")
    if not path:
        raise RuntimeError("GAPSTIFF_UMAT_LIBRARY is not set (CTest sets it)")
    return load(path)


def props(rule="midpoint", psi_a=PSI_A):
    c = PRESET.parameters
    return [c.A, c.alpha, c.n, c.eta, c.phi_tilde, psi_a, PRESET.rho_f, PRESET.rho_a, NU, E0,
            c.sigma_r, RULES[rule]]


def update(stress, e, dstrain, rule="midpoint", psi_a=PSI_A):
    return gs.hypoelastic_update(stress, e, dstrain, psi_a=psi_a, preset=PRESET, nu=NU,
                                 rule=rule)


def strain_path(ntens):
    """Compression from 20 kPa, then shear with dilation, then unloading: 30 increments of a
    few 1e-5, every component moving."""
    rng = np.random.default_rng(7)
    path = []
    for k in range(30):
        d = np.zeros(ntens)
        if k < 10:
            d[:3] = -4e-5
        else:
            d[:] = rng.uniform(-2e-5, 2e-5, ntens)
            d[:3] += 1e-5 if k >= 22 else -1e-5
        path.append(d)
    return path


@pytest.mark.parametrize("rule", list(RULES))
@pytest.mark.parametrize("ntens", [6, 4])
def test_one_point_follows_the_umat_on_a_strain_path(umat, rule, ntens):
    s0 = np.zeros(ntens)
    s0[:3] = -20e3
    point = UmatPoint(umat, props(rule), s0)
    stress, e = s0.copy(), E0
    for k, d in enumerate(strain_path(ntens)):
        r = update(stress, e, d, rule)
        assert not r.refused, r.reasons
        u_stress, u_tangent, u_statev = point.increment(d)
        scale = np.abs(u_stress).max()
        assert np.abs(r.stress - u_stress).max() <= 1e-10 * scale, k
        assert np.abs(r.tangent - u_tangent).max() <= 1e-10 * np.abs(u_tangent).max(), k
        assert abs(r.e - u_statev[0]) <= 1e-12, k  # STATEV(1): Eq. (4) of the total strain
        assert abs(r.G - u_statev[3]) <= 1e-10 * u_statev[3], k
        assert abs(r.p_mean - u_statev[4]) <= 1e-10 * u_statev[4], k
        stress, e = r.stress, float(r.e)


def test_many_points_at_once_equal_one_at_a_time():
    rng = np.random.default_rng(3)
    n = 257
    stress = np.zeros((n, 6))
    stress[:, :3] = -rng.uniform(5e3, 400e3, (n, 1))
    stress[:, 3:] = rng.uniform(-2e3, 2e3, (n, 3))
    e = rng.uniform(0.45, 0.7, n)
    d = rng.uniform(-3e-5, 2e-5, (n, 6))
    r = update(stress, e, d)
    assert r.stress.shape == (n, 6) and r.tangent.shape == (n, 6, 6) and r.e.shape == (n,)
    for i in range(0, n, 16):
        one = update(stress[i], e[i], d[i])
        assert np.array_equal(one.stress, r.stress[i])
        assert np.array_equal(one.tangent, r.tangent[i])
        assert one.e == r.e[i] and one.G_theta == r.G_theta[i]
    # leading shape kept; the points in any shape
    r2 = update(stress.reshape(1, n, 6), e.reshape(1, n), d.reshape(1, n, 6))
    assert r2.stress.shape == (1, n, 6) and np.array_equal(r2.stress[0], r.stress)


def test_tangent_is_the_derivative_of_the_stress():
    """DDSDDE against central differences of the update in each strain component."""
    s0 = np.array([-60e3, -90e3, -60e3, 5e3, 0.0, -2e3])
    d = np.array([-3e-4, -6e-4, 1e-4, 2e-4, -1e-4, 3e-4])
    r = update(s0, 0.6, d)
    h = 1e-9
    fd = np.empty((6, 6))
    for j in range(6):
        dp, dm = d.copy(), d.copy()
        dp[j] += h
        dm[j] -= h
        fd[:, j] = (update(s0, 0.6, dp).stress - update(s0, 0.6, dm).stress) / (2 * h)
    assert np.abs(r.tangent - fd).max() <= 1e-6 * np.abs(fd).max()
    # not symmetric for a finite increment with the midpoint rule
    assert np.abs(r.tangent - r.tangent.T).max() > 1e-4 * np.abs(fd).max()


def test_secant_gives_the_stress_increment():
    s0 = np.array([-60e3, -90e3, -60e3, 5e3])
    d = np.array([-3e-4, -6e-4, 0.0, 2e-4])
    r = update(s0, 0.6, d)
    assert np.allclose(r.stress - s0, r.secant @ d, rtol=0, atol=1e-9 * 90e3)
    # the isotropic G_theta D_hat, K / G = 2 (1 + nu) / (3 (1 - 2 nu))
    G, k = r.G_theta, 2 * (1 + NU) / (3 * (1 - 2 * NU))
    lam = G * (k - 2 / 3)
    expected = np.array([[lam + 2 * G, lam, lam, 0], [lam, lam + 2 * G, lam, 0],
                         [lam, lam, lam + 2 * G, 0], [0, 0, 0, G]])
    assert np.allclose(r.secant, expected, rtol=1e-14, atol=0)
    # G at the end of the increment is the model's at the end state
    assert r.G == pytest.approx(gs.shear_modulus(r.e, r.p_mean, psi_a=PSI_A, preset=PRESET),
                                rel=1e-14)


def test_refusals_are_per_point(umat):
    stress = np.array([[-50e3, -50e3, -50e3, 0.0],   # fine
                       [10e3, 10e3, 10e3, 0.0],      # tension at the start
                       [-1e3, -1e3, -1e3, 0.0],      # pulled through p' = 0
                       [-50e3, -50e3, -50e3, 0.0]])  # fine
    d = np.array([[-1e-5, 0, 0, 0], [-1e-5, 0, 0, 0], [5e-3, 5e-3, 5e-3, 0], [0, 0, 0, 1e-5]])
    r = update(stress, E0, d)
    assert r.refused.tolist() == [False, True, True, False]
    assert sorted(r.reasons) == [1, 2]
    assert r.quantities[1] == "p' at the start of the increment"
    assert "p'" in r.quantities[2]
    assert r.reasons[1].startswith("gapstiff: p' at the start of the increment = -10000 is ")
    # refused points keep their state; the others are what they are alone
    assert np.array_equal(r.stress[1:3], stress[1:3]) and r.e[1] == E0
    assert np.isnan(r.G[1]) and np.isnan(r.G_theta[2])
    assert np.array_equal(r.stress[3], update(stress[3], E0, d[3]).stress)
    # the UMAT refuses the same increments (PNEWDT < 1)
    for i in (1, 2):
        assert UmatPoint(umat, props(), stress[i]).increment(d[i]) is None
    assert UmatPoint(umat, props(), stress[0]).increment(d[0]) is not None


def test_refusal_at_the_aggregate_limit():
    """phi_a reaching phi_tilde (Eq. 16) under compression: psi_a 0.9, phi_a = 0.7399 at the
    start; a volumetric strain of 1e-3 takes it to 0.7399 e^0.001 = 0.74064 > phi_tilde = 0.74
    (forward Euler: G at the start state, so only the end state is out of range)."""
    psi_a = 0.9
    e = 0.9 / 0.7399 - 1.0  # phi_a = s / (1 + e), s = psi_a for equal densities
    s0 = np.array([-100e3, -100e3, -100e3, 0.0])
    r = update(s0, e, np.array([-1e-3, 0, 0, 0]), psi_a=psi_a, rule="forward-euler")
    assert r.refused.all()
    assert r.quantities[0] == "phi_a"
    assert "aggregate-sustained" in r.reasons[0]
    # a tenth of it stays below the limit: 0.7399 e^0.0001 = 0.739974 < 0.74
    ok = update(s0, e, np.array([-1e-4, 0, 0, 0]), psi_a=psi_a, rule="forward-euler")
    assert not ok.refused.any()
    assert ok.phi_a == pytest.approx(0.7399 * np.exp(1e-4), rel=1e-12)


def test_bad_calls_are_refused_by_name():
    s = np.zeros(6)
    s[:3] = -1e5
    with pytest.raises(ValueError, match=r"stress has shape \(5,\)"):
        update(np.zeros(5), 0.5, np.zeros(5))
    with pytest.raises(ValueError, match=r"dstrain has shape \(4,\); allowed: the shape of"):
        update(s, 0.5, np.zeros(4))
    with pytest.raises(ValueError, match=r"e has shape \(2,\)"):
        update(s, np.ones(2), np.zeros(6))
    with pytest.raises(ValueError, match="rule = 'implicit'"):
        update(s, 0.5, np.zeros(6), rule="implicit")
    with pytest.raises(gs.InvalidState, match=r"nu = 0.5 is out of range; allowed: \(-1, 0.5\)"):
        gs.hypoelastic_update(s, 0.5, np.zeros(6), nu=0.5)
    with pytest.raises(TypeError, match="psi_a as one number"):
        gs.hypoelastic_update(s, 0.5, np.zeros(6), psi_a=np.array([0.1, 0.2]))
