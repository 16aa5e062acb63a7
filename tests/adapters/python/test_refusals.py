"""Every refusal of the library raises gapstiff.InvalidState (a ValueError) with the library's
message: for one state the message gapstiff-evaluate prints for the same input, for an array
element the same with the element's index, and for several refusals among many states the one
the library gives for the flattened states (all of e checked before sigma3, and so on)."""

import re

import numpy as np
import pytest

import gapstiff as gs

GOOD = {"e": 0.6, "psi_a": 0.3, "sigma3_kPa": 100.0}

# (what is wrong, the program's options, the Python call's arguments, a state quantity?)
CASES = [
    ("e <= 0", {"e": -0.5}, {"e": -0.5}, True),
    ("e = 0", {"e": 0.0}, {"e": 0.0}, True),
    ("e NaN", {"e": "nan"}, {"e": float("nan")}, True),
    ("e infinite", {"e": "inf"}, {"e": float("inf")}, True),
    ("sigma3 <= 0", {"sigma3_kPa": -100.0}, {"sigma3": -100e3}, True),
    ("sigma3 NaN", {"sigma3_kPa": "nan"}, {"sigma3": float("nan")}, True),
    ("mu_sigma <= 0", {"mu_sigma": -0.5}, {"mu_sigma": -0.5}, True),
    ("psi_a = 1", {"psi_a": 1.0}, {"psi_a": 1.0}, True),
    ("psi_a < 0", {"psi_a": -0.25}, {"psi_a": -0.25}, True),
    ("aggregate-sustained", {"psi_a": 0.9, "e": 0.2}, {"psi_a": 0.9, "e": 0.2}, True),
    ("rho_f <= 0", {"rho_f": -1.0}, {"rho_f": -1.0}, False),
    ("rho_a = 0", {"rho_a": 0.0}, {"rho_a": 0.0}, False),
    ("e_max_a <= 0", {"e_max_a": -0.5}, {"e_max_a": -0.5}, False),
    ("A <= 0", {"A": -1.0}, {"A": -1.0}, False),
    ("alpha < 0", {"alpha": -1.0}, {"alpha": -1.0}, False),
    ("n > 1", {"n": 1.5}, {"n": 1.5}, False),
    ("eta < 0", {"eta": -0.5}, {"eta": -0.5}, False),
    ("phi_tilde = 1", {"phi_tilde": 1.0}, {"phi_tilde": 1.0}, False),
    ("phi_tilde NaN", {"phi_tilde": "nan"}, {"phi_tilde": float("nan")}, False),
    # valid inputs whose G overflows while G_m and xi do not (G = xi G_m from logarithms)
    ("G overflows", {"A": 1e200, "eta": 120.0, "psi_a": 0.9, "e": 0.3},
     {"A": 1e200, "eta": 120.0, "psi_a": 0.9, "e": 0.3}, True),
]

PARAMETER_NAMES = ("A", "alpha", "n", "eta", "phi_tilde")


def program_options(options):
    state = dict(GOOD, **{k: v for k, v in options.items() if k in GOOD})
    args = ["--e", state["e"], "--psi-a", state["psi_a"], "--sigma3-kPa", state["sigma3_kPa"]]
    for key, value in options.items():
        if key not in GOOD:
            args += ["--" + key.replace("_", "-"), value]
    return args


def python_call(arguments):
    """The keyword arguments of gs.evaluate / gs.shear_modulus for the case."""
    kw = {"e": GOOD["e"], "sigma3": GOOD["sigma3_kPa"] * 1e3, "psi_a": GOOD["psi_a"]}
    p = gs.presets["dem-spherical"].parameters
    changed = {k: v for k, v in arguments.items() if k in PARAMETER_NAMES}
    if changed:
        values = {name: getattr(p, name) for name in PARAMETER_NAMES}
        values.update(changed)
        kw["parameters"] = gs.Parameters(**values)
    kw.update({k: v for k, v in arguments.items() if k not in PARAMETER_NAMES})
    return kw


def indexed(message, index):
    """The library's message for an array element: `quantity[index] = ...`."""
    return re.sub(r"^gapstiff: (\S+) = ", lambda m: f"gapstiff: {m.group(1)}[{index}] = ",
                  message, count=1)


def raised(call):
    with pytest.raises(gs.InvalidState) as info:
        call()
    assert isinstance(info.value, ValueError)
    return info.value


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_refusal_has_the_library_message(case, evaluate_program):
    _, options, arguments, state_quantity = case
    kw = python_call(arguments)
    if any(isinstance(v, str) for v in options.values()):
        # the programs refuse a non-finite option value while parsing it (one option parser for
        # every program), before the library sees it: the library's own message is checked for
        # its form, then followed through every path below
        message = str(raised(lambda: gs.evaluate(**kw)))
        assert re.match(r"^gapstiff: \S+ = (nan|inf)\b.*finite", message), message
    else:
        message = evaluate_program.refusal(*program_options(options))
    # one state: the program's message, from evaluate (the program's call) and shear_modulus
    ex = raised(lambda: gs.evaluate(**kw))
    assert str(ex) == message
    assert ex.index is None
    ex = raised(lambda: gs.shear_modulus(**kw))
    assert str(ex) == message
    assert message.startswith(f"gapstiff: {ex.quantity} = ")
    assert ex.status in ("not finite", "out of range", "aggregate-sustained", "overflow")
    # the state at index 4 of 7 valid ones (its state quantities as arrays)
    n, at = 7, 4
    arrays = {}
    for name in ("e", "sigma3", "psi_a", "mu_sigma"):
        good = {"e": 0.6, "sigma3": 1e5, "psi_a": 0.3, "mu_sigma": 1.0}[name]
        column = np.full(n, good)
        column[at] = kw.get(name, good)
        arrays[name] = column
    array_kw = dict(kw, **arrays)
    ex = raised(lambda: gs.shear_modulus(**array_kw))
    assert str(ex) == (indexed(message, at) if state_quantity else message)
    assert ex.index == (at if state_quantity else None)
    # the same through the strided (gathered) path and the gradient
    strided = {k: np.repeat(v, 3)[::3] for k, v in arrays.items()}
    assert str(raised(lambda: gs.shear_modulus(**dict(kw, **strided)))) == str(ex)
    assert str(raised(lambda: gs.shear_modulus_gradient(**array_kw))) == str(ex)
    # float32 states: the same message (the bad values here are floats exactly; phi_a and G
    # are formed in float, and the constants rounded to float, so those cases differ)
    name = case[0]
    if state_quantity and name not in ("aggregate-sustained", "G overflows"):
        single = dict(array_kw, **{k: arrays[k].astype(np.float32)
                                   for k in ("e", "sigma3", "mu_sigma")})
        assert str(raised(lambda: gs.shear_modulus(**single))) == str(ex)


def test_an_argument_given_as_a_number_is_named_without_index(evaluate_program):
    message = evaluate_program.refusal("--e", 0.6, "--psi-a", 0.3, "--sigma3-kPa", -2)
    ex = raised(lambda: gs.shear_modulus(np.full(10, 0.6), -2000.0, 0.3))
    assert str(ex) == message and ex.index is None
    ex = raised(lambda: gs.shear_modulus(np.full(10, 0.6), np.array(-2000.0), 0.3))
    assert str(ex) == message
    # a 0-d result names no index either
    ex = raised(lambda: gs.shear_modulus(np.array(0.6), np.array(-2000.0), np.array(0.3)))
    assert str(ex) == message


def test_the_refusal_among_many_is_the_library_one_for_the_flattened_states(evaluate_program):
    """The library checks e for every state, then sigma3, ...: a bad e late in a large array is
    named before a bad sigma3 early in it, whatever the layout (in place, gathered, 2-D)."""
    n = 20_000
    e = np.full(n, 0.6)
    s3 = np.full(n, 1e5)
    s3[5] = -1.0
    e[15_000] = -0.5
    e_message = evaluate_program.refusal("--e", -0.5, "--psi-a", 0.3, "--sigma3-kPa", 100)
    want = indexed(e_message, 15_000)
    assert str(raised(lambda: gs.shear_modulus(e, s3, 0.3))) == want
    assert str(raised(lambda: gs.shear_modulus(np.repeat(e, 2)[::2], s3, 0.3))) == want
    assert str(raised(lambda: gs.shear_modulus(e.reshape(200, 100).T.copy().T,
                                               s3.reshape(200, 100), 0.3))) == want
    assert str(raised(lambda: gs.shear_modulus_gradient(e, s3, 0.3))) == want
    # an element of psi_a is named by its place among the states
    psi = np.full(n, 0.3)
    psi[7] = 1.5
    psi_message = evaluate_program.refusal("--e", 0.6, "--psi-a", 1.5, "--sigma3-kPa", 100)
    assert str(raised(lambda: gs.shear_modulus(np.full(n, 0.6), 1e5, psi))) == \
        indexed(psi_message, 7)
    # in a broadcast result: the flat (C-order) position
    ex = raised(lambda: gs.shear_modulus(np.full((3, 1), 0.6), np.array([1e5, 1e5, -1.0]), 0.3))
    assert ex.index == 2
    ex = raised(lambda: gs.shear_modulus(np.array([[0.6], [0.6], [-0.5]]), np.full(3, 1e5), 0.3))
    assert ex.index == 6 and str(ex) == indexed(e_message, 6)


def test_relations_refuse_by_name():
    cases = [
        (lambda: gs.matrix_void_ratio(-0.5, 0.2),
         "gapstiff: e = -0.5 is out of range; allowed: finite and > 0"),
        (lambda: gs.matrix_void_ratio(np.array([0.5, 0.6]), np.array([0.2, 1.0])),
         "gapstiff: psi_a[1] = 1 is out of range; allowed: [0, 1)"),
        (lambda: gs.matrix_void_ratio(0.5, 0.2, rho_a=-2.0),
         "gapstiff: rho_a = -2 is out of range; allowed: finite and > 0"),
        (lambda: gs.coarse_mass_fraction(np.array([0.1, 0.6]), 1.0),
         "gapstiff: phi_a (1 + e)[1] = 1.2 is out of range; allowed: [0, 1) (the aggregates' "
         "share of the solid volume)"),
        (lambda: gs.coarse_volume_fraction_from_void_ratios(0.75, 0.5),
         "gapstiff: e_m - e = -0.25 is out of range; allowed: >= 0 (the matrix void ratio is "
         "never below the overall one)"),
        (lambda: gs.void_ratio_after_volumetric_strain(0.5, np.array([0.1, 2.0])),
         "gapstiff: e[1] = -0.796997075145081 is out of range; allowed: > 0 (the volumetric "
         "strain would close every void: eps_v < ln(1 + e0))"),
        (lambda: gs.structure_variable(np.array([0.1, 0.74]), 2.8, 0.74),
         "gapstiff: phi_a[1] = 0.74 is aggregate-sustained; allowed: [0, phi_tilde) "
         "(aggregate-sustained at and beyond phi_tilde) with phi_tilde = 0.74"),
        (lambda: gs.structure_variable(0.1, -1.0, 0.74),
         "gapstiff: eta = -1 is out of range; allowed: finite and >= 0"),
        (lambda: gs.matrix_shear_modulus(np.array([0.5, float("nan")]), 1e5),
         "gapstiff: e_m[1] = nan is not finite; allowed: finite and > 0"),
        (lambda: gs.packing_fraction(np.array([[0.5, 0.6], [0.7, -1.0]])),
         "gapstiff: e_a[3] = -1 is out of range; allowed: finite and > 0"),
        (lambda: gs.coarse_volume_fraction_from_volumes(1.0, 0.0, 1.0),
         "gapstiff: V_f = 0 is out of range; allowed: finite and > 0"),
    ]
    for call, message in cases:
        assert str(raised(call)) == message


def test_calls_refuse_wrong_arguments_by_name():
    with pytest.raises(ValueError, match=r"unknown preset 'ruan' \(known: dem-spherical, "
                                         r"dem-natural, gonzalez-hurtado-newson, ruan-et-al\)"):
        gs.shear_modulus(0.5, 1e5, preset="ruan")
    with pytest.raises(TypeError, match="either as mixture=Mixture"):
        gs.shear_modulus(0.5, 1e5, 0.2, mixture=gs.Mixture(0.2))
    with pytest.raises(TypeError, match="unexpected keyword argument 'sigma'"):
        gs.shear_modulus(0.5, sigma=1e5)
    with pytest.raises(TypeError, match="missing required argument 'sigma3'"):
        gs.shear_modulus(0.5)
    with pytest.raises(TypeError, match="multiple values for argument 'e'"):
        gs.shear_modulus(0.5, 1e5, e=0.5)
    with pytest.raises(TypeError, match="at most 4 positional arguments"):
        gs.shear_modulus(0.5, 1e5, 0.2, 1.0, "dem-spherical")
    with pytest.raises(TypeError, match="parameters must be a Parameters"):
        gs.shear_modulus(0.5, 1e5, parameters={"A": 1.0})
    with pytest.raises(TypeError, match="rho_f must be a number"):
        gs.shear_modulus(0.5, 1e5, rho_f="2650")
    with pytest.raises(TypeError, match="give eta and phi_tilde together"):
        gs.structure_variable(0.2, 2.8)
    with pytest.raises(TypeError, match="evaluate takes one state"):
        gs.evaluate(np.array([0.5, 0.6]), 1e5)
