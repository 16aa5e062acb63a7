"""gapstiff.calibrate and gapstiff.compare against gapstiff-calibrate on the bundled data: the
same JSON document (to_dict), the same report, the same refusals; the data given as a file, as
a dict of numpy arrays and as a pandas DataFrame read alike; the result's numbers re-derived
from their definitions (residuals from the model module, correlation from the covariance)."""

import csv
import json
import math
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import gapstiff

CALIBRATE = os.environ.get("GAPSTIFF_CALIBRATE")
pytestmark = pytest.mark.skipif(not CALIBRATE, reason="GAPSTIFF_CALIBRATE is not set (CTest sets it)")


def run_calibrate(tmp_path, *args):
    """gapstiff-calibrate's --json document and its stdout."""
    out = tmp_path / "cli.json"
    done = subprocess.run([CALIBRATE, *map(str, args), "--json", str(out)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(out.read_text()), done.stdout


def refusal(*args, code=2):
    """The program's one-line message for refused input (exit code 2) or a failed run (code=1)."""
    done = subprocess.run([CALIBRATE, *map(str, args)], capture_output=True, text=True, timeout=60)
    assert done.returncode == code, (done.returncode, done.stderr)
    prefix = "gapstiff-calibrate: "
    line = done.stderr.strip()
    assert line.startswith(prefix), line
    return line[len(prefix):]


def without_times(document):
    """The document without the solver's wall times (the one part that differs between runs)."""
    copy = json.loads(json.dumps(document))
    for stage in copy.get("stages", []):
        stage.pop("seconds", None)
    return copy


def report_without_times(text):
    """The text report without wall times and without the program's list of outputs."""
    text = text.split("\nOutputs\n")[0].rstrip("\n")
    return re.sub(r"[0-9.]+ ms", "<ms>", text)


def read_columns(path):
    """The file's columns as numpy arrays (numbers) or lists of str (text), read with csv."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    columns = {}
    for name in rows[0]:
        values = [r[name] for r in rows]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = values
    return columns


@pytest.fixture(scope="module")
def spherical(data_dir):
    return data_dir / "dem-spherical.csv"


CASES = [
    ("dem-spherical.csv", {}, []),
    ("dem-spherical.csv", {"stage": "joint", "loss": "huber"}, ["--stage", "joint", "--loss", "huber"]),
    ("ruan-et-al.csv", {"fix": {"alpha": 1.3}, "preset": "ruan-et-al"},
     ["--fix", "alpha=1.3", "--preset", "ruan-et-al"]),
    ("dem-natural.csv", {"fit_phi_tilde": True}, ["--fit-phi-tilde"]),
]


@pytest.mark.parametrize("name,kwargs,options", CASES)
def test_to_dict_and_report_equal_the_program(tmp_path, data_dir, name, kwargs, options):
    path = str(data_dir / name)
    document, stdout = run_calibrate(tmp_path, path, *options)
    c = gapstiff.calibrate(path, **kwargs)
    assert without_times(c.to_dict()) == without_times(document)
    assert report_without_times(c.report) == report_without_times(stdout)
    assert str(c) == c.report


def test_the_result_as_numbers(spherical, tmp_path):
    document, _ = run_calibrate(tmp_path, spherical)
    c = gapstiff.calibrate(spherical)
    for name in c.names:
        expected = document["parameters"][name]
        assert c.estimates[name] == expected["value"]
        assert c.status[name] == expected["status"]
    # the matrix stage's intervals from the estimate and its standard error: Student's t, 95 %,
    # 6 rows - 3 constants = 3 degrees of freedom (t = 3.18244630528...); A's through ln A
    t3 = 3.182446305284263
    for name in ("alpha", "n"):
        low, high = c.intervals[name]
        assert low == pytest.approx(c.estimates[name] - t3 * c.std_errors[name], rel=1e-9)
        assert high == pytest.approx(c.estimates[name] + t3 * c.std_errors[name], rel=1e-9)
    cov, cor = c.covariance, c.correlation
    s_ln_A = math.sqrt(cov[0, 0])
    A = c.estimates["A"]
    assert c.intervals["A"][0] == pytest.approx(A * math.exp(-t3 * s_ln_A), rel=1e-9)
    assert c.intervals["A"][1] == pytest.approx(A * math.exp(t3 * s_ln_A), rel=1e-9)
    assert c.std_errors["A"] == pytest.approx(A * s_ln_A, rel=1e-9)  # the delta method
    # covariance and correlation as numpy, correlation = cov / (s_i s_j) where defined
    assert isinstance(cov, np.ndarray) and cov.shape == (5, 5) and cor.shape == (5, 5)
    np.testing.assert_array_equal(cov, cov.T)
    s = np.sqrt(np.diag(cov)[:4])
    np.testing.assert_allclose(cor[:4, :4], cov[:4, :4] / np.outer(s, s), rtol=1e-12)
    assert np.isnan(cor[4]).all()  # phi_tilde is given by the data, not estimated
    assert c.std_errors["eta"] == pytest.approx(math.sqrt(cov[3, 3]), rel=1e-12)
    assert c.status["phi_tilde"] == "given" and c.unidentifiable == []
    assert c.n_rows == 30 and c.converged and c.stage == "two-stage"
    assert c.theta_names == ("ln_A", "alpha", "n", "eta", "phi_tilde")


def test_residuals_from_the_model_module(spherical):
    c = gapstiff.calibrate(spherical)
    r = c.residuals
    assert len(r["G_Pa"]) == 30 and r["line"][0] == 5
    G = gapstiff.shear_modulus(r["e"], r["sigma3_Pa"], r["psi_a"], parameters=c.parameters,
                               rho_f=2650.0, rho_a=2650.0)
    np.testing.assert_allclose(r["G_model_Pa"], G, rtol=1e-12)
    np.testing.assert_allclose(r["residual_ln"], np.log(r["G_Pa"]) - np.log(r["G_model_Pa"]),
                               rtol=1e-9, atol=1e-15)
    rmse = math.sqrt(np.mean(np.asarray(r["residual_ln"]) ** 2))
    assert c.goodness["rmse_ln_G"] == pytest.approx(rmse, rel=1e-12)


def test_columns_read_as_the_file(spherical):
    from_file = gapstiff.calibrate(spherical)
    columns = read_columns(spherical)
    from_dict = gapstiff.calibrate(columns)
    assert from_dict.source == "<dict>"
    assert from_dict.estimates == from_file.estimates
    np.testing.assert_array_equal(from_dict.covariance, from_file.covariance)
    np.testing.assert_array_equal(from_dict.residuals["line"], np.arange(1, 31))
    lists = gapstiff.calibrate({k: list(v) for k, v in columns.items()})
    assert lists.estimates == from_file.estimates


def test_a_dataframe_reads_as_the_file(spherical):
    pd = pytest.importorskip("pandas", reason="pandas is not installed (python3-pandas)")
    frame = pd.read_csv(spherical, comment="#")
    c = gapstiff.calibrate(frame)
    assert c.source == "<DataFrame>"
    assert c.estimates == gapstiff.calibrate(spherical).estimates
    # other units through the same schema: kPa -> MPa, MPa -> GPa
    other = frame.rename(columns={"sigma3_kPa": "sigma3_MPa", "G_MPa": "G_GPa"})
    other["sigma3_MPa"] /= 1000
    other["G_GPa"] /= 1000
    scaled = gapstiff.calibrate(other)
    for name in ("A", "alpha", "n", "eta"):
        assert scaled.estimates[name] == pytest.approx(c.estimates[name], rel=1e-9)


def test_compare_equals_the_program(tmp_path, spherical):
    document, stdout = run_calibrate(tmp_path, spherical, "--compare")
    ranking = gapstiff.compare(spherical)
    assert ranking.to_dict() == document
    assert ranking.rows == document["models"]
    assert ranking.rows[0]["rank"] == 1 and ranking.rows[0]["mixture_law"].startswith("structure")
    assert len(ranking) == len(document["models"])
    assert ranking.phi_tilde == pytest.approx(0.74, abs=1e-9)
    assert ranking.report.rstrip("\n") in stdout


def test_to_dict_round_trips(spherical):
    c = gapstiff.calibrate(spherical, loss="cauchy")
    d = c.to_dict()
    assert json.loads(json.dumps(d, allow_nan=False)) == d
    assert d["parameters"] == json.loads(json.dumps(c.to_dict()))["parameters"]
    ranking = gapstiff.compare(spherical)
    assert json.loads(json.dumps(ranking.to_dict(), allow_nan=False)) == ranking.to_dict()


def test_refusals_carry_the_programs_messages(tmp_path, spherical):
    bad = tmp_path / "bad.csv"
    bad.write_text("e,psi_a,sigma3_kPa,G_MPa\n0.6,0,100,abc\n")
    with pytest.raises(gapstiff.InputError) as e:
        gapstiff.calibrate(bad)
    assert str(e.value) == refusal(bad)
    assert (e.value.line, e.value.column) == (2, 11) and isinstance(e.value, ValueError)
    missing = tmp_path / "missing.csv"
    with pytest.raises(gapstiff.InputError) as e:
        gapstiff.calibrate(missing)
    assert str(e.value) == refusal(missing)
    with pytest.raises(gapstiff.InputError) as e:
        gapstiff.calibrate(spherical, fix={"beta": 3})
    # the program's message, the option named as the argument is
    expected = refusal(spherical, "--fix", "beta=3.0").replace("--fix", "fix", 1)
    assert str(e.value) == expected
    with pytest.raises(gapstiff.InputError, match="out of the physical range"):
        gapstiff.calibrate(spherical, fix={"alpha": -3})
    with pytest.raises(gapstiff.InputError, match="stage"):
        gapstiff.calibrate(spherical, stage="foo")
    with pytest.raises(gapstiff.InputError, match="loss"):
        gapstiff.calibrate(spherical, loss="l1")
    with pytest.raises(TypeError, match="data must be"):
        gapstiff.calibrate(42)


def test_refusals_of_columns_name_the_row_and_column(spherical):
    columns = read_columns(spherical)
    columns["G_MPa"] = columns["G_MPa"].copy()
    columns["G_MPa"][6] = -1.0
    with pytest.raises(gapstiff.InputError) as e:
        gapstiff.calibrate(columns)
    assert e.value.source == "<dict>" and e.value.line == 7
    assert "G_MPa" in str(e.value)
    short = dict(columns, e=columns["e"][:5])
    with pytest.raises(gapstiff.InputError, match="one value per row"):
        gapstiff.calibrate(short)
    with pytest.raises(gapstiff.InputError, match="no data rows"):
        gapstiff.calibrate({k: v[:0] for k, v in columns.items()})
    with pytest.raises(TypeError, match="one-dimensional"):
        gapstiff.calibrate(dict(columns, e=np.ones((30, 2))))


def test_no_memory_kept_per_call(spherical, resident_kib):
    """2,000 fits (columns and file alternately, with their results read, and a refusal each):
    resident memory within 1 MiB of what it was after 300 (a fit's result holds its 30 rows'
    data and residuals, kilobytes: a leak of it would add megabytes)."""
    columns = read_columns(spherical)
    bad = dict(columns, G_MPa=np.where(np.arange(30) == 3, -1.0, columns["G_MPa"]))

    def call(k):
        c = gapstiff.calibrate(columns if k % 2 else spherical)
        c.to_dict(), c.covariance, c.residuals
        try:
            gapstiff.calibrate(bad)
        except gapstiff.InputError:
            pass

    for k in range(300):
        call(k)
    before = resident_kib()
    for k in range(2000):
        call(k)
    assert resident_kib() - before < 1024


def test_a_fit_that_does_not_converge_raises_run_error(spherical):
    with pytest.raises(gapstiff.RunError) as e:
        gapstiff.calibrate(spherical, max_iterations=0)
    assert isinstance(e.value, RuntimeError)
    assert str(e.value) == refusal(spherical, "--max-iterations", "0", code=1)
    assert "did not converge" in str(e.value)
