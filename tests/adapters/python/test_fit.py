"""gapstiff.read_fit: the fit file of gapstiff-calibrate --json read by the library's reader,
and Fit.predict giving what gapstiff-evaluate --fit gives (G and its 95 % confidence and
prediction intervals) on numpy arrays; a damaged fit file raises InputError naming it."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import gapstiff as gs

CALIBRATE = os.environ.get("GAPSTIFF_CALIBRATE")
pytestmark = pytest.mark.skipif(not CALIBRATE, reason="GAPSTIFF_CALIBRATE is not set (CTest sets it)")

STATES = [("site-1", 0.70, 0.3, 150.0), ("site-2", 0.80, 0.0, 60.0), ("site-3", 0.62, 0.45, 300.0)]


@pytest.fixture(scope="module")
def fit_path(tmp_path_factory, data_dir):
    path = tmp_path_factory.mktemp("fit") / "fit.json"
    done = subprocess.run([CALIBRATE, str(data_dir / "ruan-et-al.csv"), "--json", str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return path


def test_the_fit_file_as_numbers(fit_path):
    fit = gs.read_fit(fit_path)  # a pathlib.Path
    document = json.loads(fit_path.read_text())
    p = document["parameters"]
    assert fit.source == str(fit_path)
    assert fit.n_rows == document["rows"] == 60
    for name in ("A", "alpha", "n", "eta", "phi_tilde"):
        assert getattr(fit.parameters, name) == p[name]["value"], name
        assert fit.status[name] == p[name]["status"], name
    assert fit.status["phi_tilde"] == "given"
    assert any(note.startswith("phi_tilde = 0.6 was not estimated") for note in fit.notes)
    assert fit.theta_names == tuple(document["covariance"]["names"])
    assert fit.covariance.shape == (5, 5)
    assert np.array_equal(fit.covariance, np.array(document["covariance"]["matrix"]))
    assert fit.residual_variance == document["prediction"]["residual_variance"]
    assert fit.dof == document["prediction"]["dof"] == 56
    assert fit.rho_f == document["densities"]["rho_f"]
    assert fit.rho_a == document["densities"]["rho_a"]


def test_predict_gives_what_evaluate_gives(fit_path, tmp_path, evaluate_program):
    states = tmp_path / "states.csv"
    states.write_text("label,e,psi_a,sigma3_kPa\n" +
                      "".join(f"{label},{e},{psi},{s}\n" for label, e, psi, s in STATES))
    rows = evaluate_program.rows("--fit", fit_path, "--states", states)
    fit = gs.read_fit(str(fit_path))
    e = np.array([s[1] for s in STATES])
    psi_a = np.array([s[2] for s in STATES])
    sigma3 = np.array([s[3] for s in STATES]) * 1e3
    r = fit.predict(e, sigma3, psi_a)
    columns = {"G": "G_Pa", "confidence_lower": "G_ci_lower_Pa",
               "confidence_upper": "G_ci_upper_Pa", "prediction_lower": "G_pi_lower_Pa",
               "prediction_upper": "G_pi_upper_Pa"}
    for attribute, column in columns.items():
        values = getattr(r, attribute)
        assert values.shape == (3,) and values.dtype == np.float64
        expected = np.array([float(row[column]) for row in rows])
        np.testing.assert_allclose(values, expected, rtol=1e-13, err_msg=attribute)
    assert np.all(r.prediction_lower < r.confidence_lower)
    assert np.all(r.confidence_upper < r.prediction_upper)
    # the standard error of ln G is the confidence interval's half width over Student's t
    half = np.log(r.confidence_upper / r.G)
    np.testing.assert_allclose(half / r.se_ln_G, half[0] / r.se_ln_G[0], rtol=1e-12)


def test_predict_broadcasts_and_takes_numbers(fit_path):
    fit = gs.read_fit(fit_path)
    grid = fit.predict(np.array([[0.6], [0.7]]), np.array([50e3, 100e3, 200e3]), 0.3)
    assert grid.G.shape == (2, 3)
    one = fit.predict(0.7, 100e3, 0.3)
    assert float(one.G) == grid.G[1, 1]
    assert float(one.confidence_lower) == grid.confidence_lower[1, 1]
    # G rises with the stress and falls with the void ratio
    assert np.all(np.diff(grid.G, axis=1) > 0) and np.all(grid.G[0] > grid.G[1])


def test_predict_refuses_a_state_the_model_refuses(fit_path):
    fit = gs.read_fit(fit_path)
    with pytest.raises(gs.InvalidState) as refused:
        fit.predict(np.array([0.7, -0.1]), 100e3, 0.3)
    assert refused.value.quantity == "e" and refused.value.index == 1


def test_a_damaged_fit_file_raises_input_error_naming_it(fit_path, tmp_path):
    text = fit_path.read_text()
    cut = tmp_path / "cut.json"
    cut.write_text(text[: len(text) // 2])
    edited = tmp_path / "edited.json"
    at = text.index('"value": ') + len('"value": ')
    edited.write_text(text[:at] + "1" + text[at:])
    older = tmp_path / "older.json"
    document = json.loads(text)
    document["version"] = 0
    older.write_text(json.dumps(document))
    for path, why in ((cut, "truncated"), (edited, "checksum"), (older, "version 0"),
                      (tmp_path / "missing.json", "cannot open")):
        with pytest.raises(gs.InputError) as refused:
            gs.read_fit(path)
        assert refused.value.source == str(path), path
        assert why in str(refused.value), (path, str(refused.value))
