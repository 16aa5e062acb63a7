"""The model from Python against the C++ program gapstiff-evaluate (the same library), against
the paper's tables and against the equations written out here in numpy."""

import copy
import math

import numpy as np
import pytest

import gapstiff as gs

EPS = np.finfo(np.float64).eps

# The paper's Table 2 as printed: A (MPa/kPa), alpha, n, eta, phi_tilde.
TABLE2 = {
    "dem-spherical": (0.14, 3.9, 0.37, 2.80, 0.74),
    "dem-natural": (0.14, 3.9, 0.37, 2.45, 0.63),
    "gonzalez-hurtado-newson": (0.13, 3.7, 0.55, 0.64, 0.74),
    "ruan-et-al": (0.91, 1.3, 0.54, 1.35, 0.60),
}


def closed_form_G(p, e, sigma3, psi_a, rho_f, rho_a, mu_sigma=1.0):
    """Eqs. (2), (3), (10)-(12), (16) corrected, (17), as printed (with numpy's pow)."""
    r = psi_a * rho_f / ((1 - psi_a) * rho_a)
    e_m = (1 + r) * e
    phi_a = (e_m - e) / (e_m * (1 + e))
    G_m = p.A * p.sigma_r * e_m ** -p.alpha * (mu_sigma * sigma3 / p.sigma_r) ** p.n
    xi = (p.phi_tilde / (p.phi_tilde - phi_a)) ** p.eta
    return xi * G_m


def test_table1_states_equal_gapstiff_evaluate(evaluate_program, data_dir):
    """Every row of examples/data/table1-states.csv: the same numbers as the program, bit for
    bit on the scalar path; the array kernels within their error bounds."""
    rows = evaluate_program.rows("--states", data_dir / "table1-states.csv")
    assert len(rows) == 38
    for row in rows:
        v = gs.evaluate(float(row["e"]), float(row["sigma3_Pa"]), float(row["psi_a"]),
                        preset=row["preset"])
        for field in ("psi_a", "e", "e_m", "phi_a", "xi"):
            assert getattr(v, field) == float(row[field]), (row["label"], field)
        assert v.sigma3 == float(row["sigma3_Pa"])
        assert v.G_m == float(row["G_m_Pa"])
        assert v.G == float(row["G_Pa"])
        assert v.regime == row["structure"]
        G = gs.shear_modulus(float(row["e"]), float(row["sigma3_Pa"]), float(row["psi_a"]),
                             preset=row["preset"])
        assert G == float(row["G_Pa"])
    # The whole table as arrays, per preset (psi_a an array too). The array kernel for doubles
    # and the scalar one are both within 3 (1 + kappa + |L|) ulps of the exact G (the library's
    # accuracy tests), kappa < 20 and |L| < 3 here: 64 ulps bounds their difference.
    for key in {row["preset"] for row in rows}:
        sel = [row for row in rows if row["preset"] == key]
        e = np.array([float(r["e"]) for r in sel])
        s3 = np.array([float(r["sigma3_Pa"]) for r in sel])
        psi = np.array([float(r["psi_a"]) for r in sel])
        want = np.array([float(r["G_Pa"]) for r in sel])
        got = gs.shear_modulus(e, s3, psi, preset=key)
        assert got.dtype == np.float64
        np.testing.assert_allclose(got, want, rtol=64 * EPS, atol=0)
        # float32 states: the inputs' rounding (2^-24) times kappa, and the float kernel
        got32 = gs.shear_modulus(e.astype(np.float32), s3.astype(np.float32), psi, preset=key)
        assert got32.dtype == np.float32
        np.testing.assert_allclose(got32, want, rtol=4e-6, atol=0)
        np.testing.assert_allclose(gs.matrix_shear_modulus(
            gs.matrix_void_ratio(e, psi, gs.presets[key].rho_f, gs.presets[key].rho_a), s3,
            preset=key), [float(r["G_m_Pa"]) for r in sel], rtol=64 * EPS, atol=0)
        np.testing.assert_allclose(gs.coarse_volume_fraction(e, psi), [float(r["phi_a"]) for r in sel],
                                   rtol=4 * EPS, atol=0)


def test_table1_phi_a_as_printed():
    """Table 1's printed phi_a (%) from psi_a and e, to the printed precision (0.1 point; equal
    densities: phi_a = psi_a / (1 + e))."""
    rows = [  # psi_a %, e at 100 kPa, phi_a %
        (8.1, 0.587, 5.1), (15.4, 0.563, 9.8), (28.9, 0.517, 19.0), (52.3, 0.442, 36.3),
        (8.1, 0.631, 4.9), (15.6, 0.607, 9.7), (29.5, 0.562, 18.9), (53.1, 0.478, 35.9),
    ]
    psi = np.array([r[0] for r in rows]) / 100
    e = np.array([r[1] for r in rows])
    phi = gs.coarse_volume_fraction(e, psi) * 100
    np.testing.assert_allclose(phi, [r[2] for r in rows], rtol=0, atol=0.1)


def test_presets_are_table2_with_the_SI_A():
    assert list(gs.presets) == list(TABLE2)
    for key, (A, alpha, n, eta, phi_tilde) in TABLE2.items():
        p = gs.presets[key]
        assert p.key == key
        assert p.A_printed == A
        assert p.parameters.A == pytest.approx(1000 * A, rel=EPS)
        assert p.parameters.A == pytest.approx(A * gs.A_printed_to_SI, rel=EPS)
        assert (p.parameters.alpha, p.parameters.n, p.parameters.eta,
                p.parameters.phi_tilde) == (alpha, n, eta, phi_tilde)
        assert p.parameters.sigma_r == 100e3 == gs.units.reference_stress
    assert (gs.presets["gonzalez-hurtado-newson"].rho_f,
            gs.presets["gonzalez-hurtado-newson"].rho_a) == (2660.0, 2500.0)
    assert (gs.presets["ruan-et-al"].rho_f, gs.presets["ruan-et-al"].rho_a) == (2720.0, 2670.0)
    # With G_m in MPa and sigma_r in kPa, Table 2's dense DEM fines (e_m = 0.617, 100 kPa) have
    # tens of MPa (the paper's Fig. 3); A read as SI would give 92 kPa.
    G_m = gs.matrix_shear_modulus(0.617, 100e3, preset="dem-spherical")
    assert 80e6 < G_m < 100e6
    assert G_m == pytest.approx(0.14e3 * 100e3 * 0.617 ** -3.9, rel=1e-14)


def test_objects_have_readable_reprs_that_rebuild_them():
    p = gs.presets["ruan-et-al"]
    assert repr(p.parameters) == ("Parameters(A=910.0, alpha=1.3, n=0.54, eta=1.35, "
                                  "phi_tilde=0.6, sigma_r=100000.0)")
    names = {"Parameters": gs.Parameters, "Mixture": gs.Mixture}
    assert eval(repr(p.parameters), names) == p.parameters
    m = gs.Mixture(0.3, rho_f=2720.0, rho_a=2670.0, e_max_a=0.8)
    assert repr(m) == "Mixture(psi_a=0.3, rho_f=2720.0, rho_a=2670.0, e_max_a=0.8)"
    assert eval(repr(m), names) == m
    assert repr(p).startswith("Preset(key='ruan-et-al', source='Ruan et al. [46]', parameters=")
    v = gs.evaluate(0.517, 100e3, 0.289)
    assert repr(v).startswith("Evaluation(e=0.517, e_m=")
    assert copy.deepcopy(p.parameters) == p.parameters


def test_parameters_presets_and_densities_select_the_constants():
    q = gs.Parameters(A=500.0, alpha=2.0, n=0.5, eta=1.0, phi_tilde=0.7)
    assert q.sigma_r == 100e3
    e, s3, psi = 0.6, 150e3, 0.3
    G = gs.shear_modulus(e, s3, psi, parameters=q, rho_f=2600.0, rho_a=2700.0)
    assert G == pytest.approx(closed_form_G(q, e, s3, psi, 2600.0, 2700.0), rel=1e-13)
    # a preset by key or by object; its densities unless overridden; a Mixture instead
    ruan = gs.presets["ruan-et-al"]
    by_key = gs.shear_modulus(e, s3, psi, preset="ruan-et-al")
    assert by_key == gs.shear_modulus(e, s3, psi, preset=ruan)
    assert by_key == pytest.approx(closed_form_G(ruan.parameters, e, s3, psi, 2720.0, 2670.0),
                                   rel=1e-13)
    assert by_key == gs.shear_modulus(e, s3, mixture=gs.Mixture(psi, 2720.0, 2670.0),
                                      preset=ruan)
    # the default is gapstiff-evaluate's: dem-spherical
    assert gs.shear_modulus(e, s3, psi) == gs.shear_modulus(e, s3, psi, preset="dem-spherical")
    # mu_sigma scales the stress of the matrix, Eq. (12)
    assert gs.shear_modulus(e, s3, psi, 0.8) == pytest.approx(
        gs.shear_modulus(e, 0.8 * s3, psi), rel=4 * EPS)


def test_shear_modulus_on_arrays_equals_the_equations_written_out():
    rng = np.random.default_rng(17)
    n = 10_000
    for key, p in gs.presets.items():
        e = rng.uniform(0.4, 1.0, n)
        s3 = 10 ** rng.uniform(3, 7, n)
        mu = rng.uniform(0.5, 1.5, n)
        psi = rng.uniform(0.0, 0.4, n)
        want = closed_form_G(p.parameters, e, s3, psi, p.rho_f, p.rho_a, mu)
        got = gs.shear_modulus(e, s3, psi, mu, preset=key)
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=0)


def test_psi_a_zero_gives_the_matrix_modulus_exactly():
    """Eq. (15): xi(0) = 1, so G = G_m (e_m = e at psi_a = 0)."""
    for key in gs.presets:
        for e, s3 in [(0.5, 50e3), (0.8, 2e5), (1.1, 1e6)]:
            assert gs.shear_modulus(e, s3, 0.0, preset=key) == gs.matrix_shear_modulus(
                e, s3, preset=key)
    assert gs.structure_variable(0.0, preset="dem-natural") == 1.0


def test_structure_variable_rises_to_its_pole():
    """Eq. (16) corrected: xi = (phi_tilde / (phi_tilde - phi_a))^eta, increasing, infinite at
    phi_tilde."""
    phi = np.linspace(0.0, 0.7399, 500)
    xi = gs.structure_variable(phi, 2.8, 0.74)
    np.testing.assert_allclose(xi, (0.74 / (0.74 - phi)) ** 2.8, rtol=1e-13)
    assert np.all(np.diff(xi) > 0)
    assert xi[-1] > 1e10
    assert np.array_equal(xi, gs.structure_variable(phi, preset="dem-spherical"))


def test_gradient_is_the_derivative_of_G():
    """d ln G / d e = -alpha/e - eta phi_a / ((1 + e)(phi_tilde - phi_a)), d ln G / d sigma3 =
    n / sigma3 (psi_a fixed), and central differences of G agree."""
    p = gs.presets["gonzalez-hurtado-newson"]
    q = p.parameters
    e = np.linspace(0.45, 0.9, 31)
    s3 = np.linspace(50e3, 400e3, 31)
    psi = 0.35
    g = gs.shear_modulus_gradient(e, s3, psi, preset=p)
    phi = gs.coarse_volume_fraction(e, psi, p.rho_f, p.rho_a)
    np.testing.assert_allclose(
        g.dlnG_de, -q.alpha / e - q.eta * phi / ((1 + e) * (q.phi_tilde - phi)), rtol=1e-13)
    np.testing.assert_allclose(g.dlnG_dsigma3, q.n / s3, rtol=1e-15)
    np.testing.assert_allclose(g.G, gs.shear_modulus(e, s3, psi, preset=p), rtol=4 * EPS)
    h = 1e-6
    central_e = (gs.shear_modulus(e + h, s3, psi, preset=p)
                 - gs.shear_modulus(e - h, s3, psi, preset=p)) / (2 * h)
    np.testing.assert_allclose(g.dG_de, central_e, rtol=1e-7)
    central_s = (gs.shear_modulus(e, s3 * (1 + h), psi, preset=p)
                 - gs.shear_modulus(e, s3 * (1 - h), psi, preset=p)) / (2 * h * s3)
    np.testing.assert_allclose(g.dG_dsigma3, central_s, rtol=1e-7)
    one = gs.shear_modulus_gradient(float(e[3]), float(s3[3]), psi, preset=p)
    assert isinstance(one.G, float)
    assert one.dlnG_de == pytest.approx(g.dlnG_de[3], rel=4 * EPS)


def test_phase_relations_and_their_inverses():
    rng = np.random.default_rng(5)
    e = rng.uniform(0.3, 1.2, 1000)
    psi = rng.uniform(0.0, 0.6, 1000)
    rho_f, rho_a = 2720.0, 2670.0
    r = psi * rho_f / ((1 - psi) * rho_a)                                    # Eq. (3)
    e_m = gs.matrix_void_ratio(e, psi, rho_f, rho_a)
    np.testing.assert_allclose(e_m, (1 + r) * e, rtol=4 * EPS)
    np.testing.assert_allclose(gs.solid_volume_ratio(psi, rho_f, rho_a), r, rtol=4 * EPS)
    np.testing.assert_allclose(gs.aggregate_solid_share(psi, rho_f, rho_a), r / (1 + r),
                               rtol=4 * EPS)
    phi = gs.coarse_volume_fraction(e, psi, rho_f, rho_a)
    np.testing.assert_allclose(phi, (e_m - e) / (e_m * (1 + e)), rtol=1e-12, atol=1e-16)  # Eq. (2)
    np.testing.assert_allclose(gs.coarse_volume_fraction_from_void_ratios(e, e_m), phi,
                               rtol=1e-12, atol=1e-16)
    # the inverses return where they started
    np.testing.assert_allclose(gs.void_ratio_from_matrix(e_m, phi), e, rtol=1e-13)
    np.testing.assert_allclose(gs.matrix_void_ratio_from_fraction(e, phi), e_m, rtol=1e-13)
    np.testing.assert_allclose(gs.coarse_mass_fraction(phi, e, rho_f, rho_a), psi, rtol=1e-13,
                               atol=1e-16)
    # Eq. (1): volumes V_a, V_f, V_v of one unit of solids
    V_a = r / (1 + r)
    V_f = 1 / (1 + r)
    np.testing.assert_allclose(gs.coarse_volume_fraction_from_volumes(V_a, V_f, e), phi,
                               rtol=1e-13, atol=1e-16)
    # Eq. (4), small and large strains
    eps_v = np.array([1e-9, 1e-4, 0.05, -0.05])
    np.testing.assert_allclose(gs.void_ratio_after_volumetric_strain(0.6, eps_v),
                               1.6 * np.exp(-eps_v) - 1, rtol=1e-12)
    assert gs.void_ratio_after_volumetric_strain(0.6, 1e-12) == pytest.approx(
        0.6 - 1.6e-12, rel=EPS)
    # Eq. (14)
    np.testing.assert_allclose(gs.packing_fraction(e), 1 / (1 + e), rtol=2 * EPS)
    assert gs.matrix_sustained_limit(0.9) == gs.packing_fraction(0.9) == 1 / 1.9
    assert gs.densest_packing_fraction(0.35) == 1 / 1.35


def test_evaluate_flags_the_transitional_regime():
    """phi_a above phi_hat = 1 / (1 + e_max_a) (Eq. 14a) is flagged, not refused."""
    v = gs.evaluate(0.5, 100e3, 0.6, e_max_a=1.0)
    assert v.phi_hat == 0.5
    assert v.phi_a == pytest.approx(0.4)
    assert v.regime == "matrix-sustained"
    v = gs.evaluate(0.5, 100e3, 0.6, e_max_a=0.8)
    assert v.phi_hat == pytest.approx(1 / 1.8)
    assert v.regime == "matrix-sustained"
    v = gs.evaluate(0.3, 100e3, 0.6, e_max_a=1.5)
    assert v.phi_hat == pytest.approx(0.4)
    assert v.phi_a > v.phi_hat
    assert v.regime == "transitional"
    assert gs.evaluate(0.3, 100e3, 0.6).phi_hat is None
