"""The law in a real FE code, dolfinx 0.5 (examples/adapters/fe-dolfinx): a soil column's first
natural frequency against the closed forms, the footing's settlement under mesh refinement, the
Newton loop with the consistent tangent against the secant, one quadrature point's stress path
against the UMAT's on the same strain path, and a refused increment cut and retried.
Skipped when dolfinx does not import (Debian: python3-dolfinx-real)."""

import importlib.util
import logging
import os
import pathlib
import sys

import numpy as np
import pytest

REASON = "dolfinx is not installed (Debian: python3-dolfinx-real); the FE tests are skipped"
pytest.importorskip("dolfinx", reason=REASON)
pytest.importorskip("slepc4py", reason=REASON)

from scipy import optimize, special  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLE = ROOT / "examples" / "adapters" / "fe-dolfinx"
sys.path.insert(0, str(EXAMPLE))
sys.path.insert(0, str(ROOT / "tests" / "adapters" / "python"))

from gapstiff_fe import column, footing, incremental  # noqa: E402
from gapstiff_fe.soil import Soil  # noqa: E402
from umat_caller import UmatPoint, load  # noqa: E402

logging.getLogger().setLevel(logging.WARNING)  # FFCx's JIT messages
SOIL = Soil()
H = 10.0


def test_uniform_column_first_frequency_is_vs_over_4h():
    G = 80e6
    closed = np.sqrt(G / SOIL.density) / (4 * H)
    coarse = column.uniform_column(G, SOIL.density, H, 10)
    fine = column.uniform_column(G, SOIL.density, H, 20)
    assert abs(fine.frequency / closed - 1) <= 0.005
    # converged: the mesh no longer matters at the closed form's tolerance
    assert abs(fine.frequency / coarse.frequency - 1) <= 1e-5
    # and the mode is cos(pi z / 2H)
    assert np.allclose(fine.mode, np.cos(np.pi * fine.depth / (2 * H)), atol=1e-4)


def test_geostatic_column_against_the_power_law_closed_form():
    """G0 = G_H (z/H)^n for a uniform e (p' ~ z, G ~ p'^n): u = z^((1-n)/2) J_-nu(k z^((2-n)/2)),
    nu = (1 - n) / (2 - n), free top, fixed base: 2 k H^((2-n)/2) / (2 - n) = j_-nu,1."""
    n = 0.37  # Table 2, dem-spherical
    nu = (1 - n) / (2 - n)
    j = optimize.brentq(lambda x: special.jv(-nu, x), 1.0, 2.6, xtol=1e-14)
    G_H = SOIL.small_strain_modulus(H)
    closed = (2 - n) * np.sqrt(G_H / SOIL.density) * j / (4 * np.pi * H)
    r = column.geostatic_column(SOIL, H, 20)
    assert abs(r.frequency / closed - 1) <= 1e-5


def settlements(geometry, shear_modulus):
    return [footing.linear_settlement(geometry.refined(f), shear_modulus, SOIL.k_over_g,
                                      10e3).settlement for f in (1, 2, 4)]


def observed(s):
    return np.log((s[0] - s[1]) / (s[1] - s[2])) / np.log(2.0)


def test_footing_settlement_converges_under_refinement():
    geometry = footing.Geometry(length=5.0, depth=5.0, cells_per_metre=2.0)
    uniform = settlements(geometry, lambda z: np.full_like(z, 80e6))
    surcharge = SOIL.unit_weight * geometry.embedment
    field = settlements(geometry, lambda z: SOIL.small_strain_modulus(z, surcharge))
    for s in (uniform, field):
        assert abs(s[2] - s[1]) < abs(s[1] - s[0]) / 4
        assert observed(s) > 3.0  # P2: 3.6 measured (4 for a smooth solution)
    # between the settlements of uniform soils at the field's stiffest and softest G0 (the
    # linear settlement scales as 1 / G at a fixed K/G)
    G_top = SOIL.small_strain_modulus(0.0, surcharge)
    G_base = SOIL.small_strain_modulus(geometry.depth, surcharge)
    assert uniform[2] * 80e6 / G_base < field[2] < uniform[2] * 80e6 / G_top


@pytest.fixture(scope="module")
def footing_runs():
    geometry = footing.Geometry(cells_per_metre=1.0)
    runs = {}
    for tangent in ("consistent", "secant"):
        a = incremental.IncrementalFooting(SOIL, footing.Model(geometry), 100e3, steps=2,
                                           tangent=tangent, max_iterations=60)
        runs[tangent] = a.run()
    return runs


def test_geostatic_state_is_in_equilibrium():
    a = incremental.IncrementalFooting(SOIL, footing.Model(footing.Geometry(cells_per_metre=1.0)),
                                       100e3)
    assert a.residual_norm(0.0) < 1e-12
    # and not under the footing's pressure: the norm is that of the load vector
    assert a.residual_norm(1.0) == pytest.approx(1.0, rel=1e-9)


def test_newton_is_quadratic_with_the_consistent_tangent(footing_runs):
    c, s = footing_runs["consistent"], footing_runs["secant"]
    assert not c.cuts and not s.cuts
    for a, b in zip(c.increments, s.increments):
        orders = incremental.convergence_orders(a.residuals)
        assert orders and min(orders) > 1.8, a.residuals
        # the secant: linear, a constant contraction per iteration, and at least twice the solves
        rates = incremental.contraction_rates(b.residuals)
        assert max(incremental.convergence_orders(b.residuals)) < 1.4, b.residuals
        assert 0.01 < np.median(rates) < 0.5, b.residuals
        assert b.solves >= 2 * a.solves
    # the same equilibrium either way
    assert np.allclose(c.settlement, s.settlement, rtol=1e-8, atol=0)
    # the law stiffens as p' grows: less settlement than the linear solution with G0
    geometry = footing.Geometry(cells_per_metre=1.0)
    surcharge = SOIL.unit_weight * geometry.embedment
    linear = footing.linear_settlement(
        geometry, lambda z: SOIL.small_strain_modulus(z, surcharge), SOIL.k_over_g, 100e3)
    assert c.settlement[-1] < linear.settlement
    assert c.settlement[1] < c.settlement[2] < linear.settlement


def test_quadrature_point_follows_the_umat(footing_runs):
    """The point beside the footing's edge, replayed through libgapstiff_umat (its C ABI, as
    Abaqus calls it, NTENS = 4) on the strain increments the FE analysis committed."""
    path = os.environ.get("GAPSTIFF_UMAT_LIBRARY")
    if not path:
        raise RuntimeError("GAPSTIFF_UMAT_LIBRARY is not set (CTest sets it)")
    h = footing_runs["consistent"]
    model = footing.Model(footing.Geometry(cells_per_metre=1.0))
    analysis = incremental.IncrementalFooting(SOIL, model, 100e3, steps=2)
    start = analysis.stress[analysis.tracked]
    point = UmatPoint(load(path), SOIL.umat_props(), start)
    assert len(h.point_strain_increments) == 2
    for d, stress in zip(h.point_strain_increments, h.point_stresses):
        done = point.increment(d)
        assert done is not None
        assert np.abs(done[0] - stress).max() <= 1e-10 * np.abs(stress).max()
    assert np.abs(h.point_stresses[-1] - start).max() > 1e3  # the point was loaded


def test_a_refused_increment_is_cut_and_retried():
    """A surface footing loaded in one step: the first iterate takes top-row points (p' = 2 kPa)
    out of what the law accepts, the law refuses them, the step is halved from the same committed
    state (PNEWDT = 0.5) and the analysis completes."""
    geometry = footing.Geometry(cells_per_metre=1.0, embedment=0.0)
    h = incremental.IncrementalFooting(SOIL, footing.Model(geometry), 100e3, steps=1).run()
    first = h.attempts[0]
    assert (first.start, first.end) == (0.0, 1.0)
    assert not first.converged and first.refused_points > 0
    assert "p' at the end of the increment" in first.refusal
    for cut, retry in zip(h.attempts, h.attempts[1:]):
        if not cut.converged:
            assert retry.start == cut.start
            assert retry.end - retry.start == pytest.approx(0.5 * (cut.end - cut.start))
    assert h.increments[-1].end == 1.0 and h.load[-1] == 100e3
    # the committed steps add up to the load, and the result is that of small steps but for the
    # midpoint rule's error over the larger steps (1.2 % measured against eight steps)
    assert sum(a.end - a.start for a in h.increments) == pytest.approx(1.0, abs=1e-15)
    fine = incremental.IncrementalFooting(SOIL, footing.Model(geometry), 100e3, steps=8).run()
    assert not fine.cuts
    assert h.settlement[-1] == pytest.approx(fine.settlement[-1], rel=0.02)


def test_script_writes_its_tables_and_pictures(tmp_path, capsys):
    """run.py with its small setting, in this process (dolfinx imported once)."""
    spec = importlib.util.spec_from_file_location("fe_run", EXAMPLE / "run.py")
    run = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run)
    assert run.main(["--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for title in ("## Soil column", "## Strip footing", "## Newton iterations per load step",
                  "## A surface footing"):
        assert title in out
    for picture in ("column.png", "footing.png"):
        assert (tmp_path / picture).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(SystemExit) as exit_:
        run.main(["--steps", "0"])
    assert exit_.value.code == 2
    assert "--steps: 0 is not an integer > 0" in capsys.readouterr().err
    # an --out that cannot be made: one line, exit 2, nothing written
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert run.main(["--quick", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("run.py: ") and "sub" in err[0]
