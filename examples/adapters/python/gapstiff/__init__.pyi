"""Type stub of the gapstiff package (the extensions gapstiff._gapstiff, gapstiff._calibration):
the model of Shi, Nie, Zhao & Gao on numbers and numpy arrays, and its calibration. Quantities in SI: stresses and moduli in Pa, densities
in kg/m^3."""

from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import os

import numpy
import numpy.typing

from . import dem as dem
from . import units as units

__version__: str

#: A number or anything numpy makes an array of numbers of (float64, float32, integers).
_Values = Union[float, numpy.typing.ArrayLike]
#: A float for numbers; a numpy array (or numpy scalar for 0-d arrays) otherwise.
_Result = Union[float, numpy.floating[Any], numpy.typing.NDArray[numpy.floating[Any]]]
_Out = Optional[numpy.typing.NDArray[numpy.floating[Any]]]
_PresetLike = Union["Preset", str, None]
#: A CSV file's path, or its columns: a dict of numpy arrays (or sequences), a pandas DataFrame.
_Data = Union[str, "os.PathLike[str]", Mapping[str, Any], Any]

class InvalidState(ValueError):
    """The model's refusal of an input (gapstiff::invalid_state), with the library's message."""

    status: str
    quantity: str
    index: Optional[int]
    value: float
    allowed: str

class InputError(ValueError):
    """An input refused before any work (gapstiff::input_error), with the library's message."""

    source: str
    line: Optional[int]
    column: Optional[int]
    reason: str

class OutputError(OSError):
    """An output that cannot be written (gapstiff::output_error)."""

class RunError(RuntimeError):
    """A computation that failed while it ran (gapstiff::run_error)."""

class Parameters:
    """The constants of the model, in SI (Eqs. 10, 11, 16); A dimensionless (1000 x Table 2's)."""

    A: float
    alpha: float
    n: float
    eta: float
    phi_tilde: float
    sigma_r: float
    def __init__(
        self,
        A: float,
        alpha: float,
        n: float,
        eta: float,
        phi_tilde: float,
        sigma_r: float = 100000.0,
    ) -> None: ...
    def __eq__(self, other: object) -> bool: ...
    def __copy__(self) -> "Parameters": ...
    def __deepcopy__(self, memo: Any) -> "Parameters": ...

class Mixture:
    """The coarse mass fraction, the particle densities and optionally e_max_a (Eq. 14a)."""

    psi_a: float
    rho_f: float
    rho_a: float
    e_max_a: Optional[float]
    def __init__(
        self,
        psi_a: float = 0.0,
        rho_f: float = 2650.0,
        rho_a: float = 2650.0,
        e_max_a: Optional[float] = None,
    ) -> None: ...
    def __eq__(self, other: object) -> bool: ...

class Preset:
    """A row of the paper's Table 2."""

    @property
    def key(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def parameters(self) -> Parameters: ...
    @property
    def A_printed(self) -> float: ...
    @property
    def rho_f(self) -> float: ...
    @property
    def rho_a(self) -> float: ...

#: Table 2 by key, in the table's order.
presets: dict[str, Preset]
#: A_SI = A_printed x A_printed_to_SI (1 MPa / 1 kPa).
A_printed_to_SI: float

class Evaluation:
    """The whole picture of one state (gapstiff-evaluate's columns)."""

    @property
    def e(self) -> float: ...
    @property
    def e_m(self) -> float: ...
    @property
    def phi_a(self) -> float: ...
    @property
    def psi_a(self) -> float: ...
    @property
    def sigma3(self) -> float: ...
    @property
    def G_m(self) -> float: ...
    @property
    def xi(self) -> float: ...
    @property
    def G(self) -> float: ...
    @property
    def phi_hat(self) -> Optional[float]: ...
    @property
    def regime(self) -> str: ...

class ShearModulusGradient:
    """G and its derivatives with respect to e and sigma3 at a fixed mixture."""

    @property
    def G(self) -> _Result: ...
    @property
    def dG_de(self) -> _Result: ...
    @property
    def dG_dsigma3(self) -> _Result: ...
    @property
    def dlnG_de(self) -> _Result: ...
    @property
    def dlnG_dsigma3(self) -> _Result: ...

def shear_modulus(
    e: _Values,
    sigma3: _Values,
    psi_a: Optional[_Values] = None,
    mu_sigma: _Values = 1.0,
    *,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    e_max_a: Optional[float] = None,
    mixture: Optional[Mixture] = None,
    out: _Out = None,
) -> _Result:
    """G (Pa), Eq. (12) + Eq. (17)."""

def shear_modulus_gradient(
    e: _Values,
    sigma3: _Values,
    psi_a: Optional[_Values] = None,
    mu_sigma: _Values = 1.0,
    *,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    e_max_a: Optional[float] = None,
    mixture: Optional[Mixture] = None,
) -> ShearModulusGradient:
    """G and dG/de, dG/dsigma3 (and of ln G) at a fixed mixture."""

def evaluate(
    e: float,
    sigma3: float,
    psi_a: Optional[float] = None,
    mu_sigma: float = 1.0,
    *,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    e_max_a: Optional[float] = None,
    mixture: Optional[Mixture] = None,
) -> Evaluation:
    """The whole picture of one state: e_m, phi_a, G_m, xi, G, phi_hat, the regime."""

def matrix_shear_modulus(
    e_m: _Values,
    sigma3: _Values,
    mu_sigma: _Values = 1.0,
    *,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    out: _Out = None,
) -> _Result:
    """G_m (Pa), Eqs. (10)-(12)."""

def structure_variable(
    phi_a: _Values,
    eta: Optional[float] = None,
    phi_tilde: Optional[float] = None,
    *,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    out: _Out = None,
) -> _Result:
    """xi, Eq. (16) corrected."""

def matrix_void_ratio(
    e: _Values, psi_a: _Values, rho_f: float = 2650.0, rho_a: float = 2650.0, *, out: _Out = None
) -> _Result:
    """e_m, Eq. (3)."""

def coarse_volume_fraction(
    e: _Values, psi_a: _Values, rho_f: float = 2650.0, rho_a: float = 2650.0, *, out: _Out = None
) -> _Result:
    """phi_a from e and psi_a, Eqs. (2)-(3)."""

def aggregate_solid_share(
    psi_a: _Values, rho_f: float = 2650.0, rho_a: float = 2650.0, *, out: _Out = None
) -> _Result:
    """The aggregates' share of the solid volume (Eqs. 2-3)."""

def solid_volume_ratio(
    psi_a: _Values, rho_f: float = 2650.0, rho_a: float = 2650.0, *, out: _Out = None
) -> _Result:
    """r = V_a / V_f of Eq. (3)."""

def coarse_mass_fraction(
    phi_a: _Values, e: _Values, rho_f: float = 2650.0, rho_a: float = 2650.0, *, out: _Out = None
) -> _Result:
    """psi_a from phi_a and e, the inverse of Eqs. (2)-(3)."""

def coarse_volume_fraction_from_volumes(
    V_a: _Values, V_f: _Values, V_v: _Values, *, out: _Out = None
) -> _Result:
    """phi_a from the partial volumes, Eq. (1)."""

def coarse_volume_fraction_from_void_ratios(
    e: _Values, e_m: _Values, *, out: _Out = None
) -> _Result:
    """phi_a from e and e_m, Eq. (2) as printed."""

def void_ratio_from_matrix(e_m: _Values, phi_a: _Values, *, out: _Out = None) -> _Result:
    """e from e_m and phi_a, the inverse of Eq. (2)."""

def matrix_void_ratio_from_fraction(e: _Values, phi_a: _Values, *, out: _Out = None) -> _Result:
    """e_m from e and phi_a, the inverse of Eq. (2)."""

def void_ratio_after_volumetric_strain(
    e0: _Values, eps_v: _Values, *, out: _Out = None
) -> _Result:
    """e after a volumetric strain, Eq. (4)."""

def packing_fraction(e_a: _Values, *, out: _Out = None) -> _Result:
    """1 / (1 + e_a), Eq. (14)."""

def matrix_sustained_limit(e_max_a: _Values, *, out: _Out = None) -> _Result:
    """phi_hat, Eq. (14a)."""

def densest_packing_fraction(e_min_a: _Values, *, out: _Out = None) -> _Result:
    """phi_tilde, Eq. (14b)."""

class HypoelasticUpdate:
    """The result of hypoelastic_update: per point, arrays shaped like the input's points."""

    @property
    def stress(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def e(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def tangent(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def secant(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def G(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def G_theta(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def p_mean(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def phi_a(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def iterations(self) -> numpy.typing.NDArray[numpy.int32]: ...
    @property
    def refused(self) -> numpy.typing.NDArray[numpy.bool_]: ...
    @property
    def reasons(self) -> Dict[int, str]: ...
    @property
    def quantities(self) -> Dict[int, str]: ...

def hypoelastic_update(
    stress: numpy.typing.ArrayLike,
    e: _Values,
    dstrain: numpy.typing.ArrayLike,
    *,
    psi_a: Optional[float] = None,
    preset: _PresetLike = None,
    parameters: Optional[Parameters] = None,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    mixture: Optional[Mixture] = None,
    nu: float = 0.2,
    rule: str = "midpoint",
) -> HypoelasticUpdate:
    """One hypoelastic increment at every Gauss point (gapstiff/elasticity.hpp, the UMAT's call):
    G of Eq. (12) + Eq. (17) at sigma3 = p', e by Eq. (4), the consistent tangent and a refusal
    per point."""

class Prediction:
    """G (Pa) with its 95 % intervals at states (Eq. 12 + Eq. 17 with a fit's constants): arrays
    of the states' broadcast shape (numpy scalars for scalar states)."""

    @property
    def G(self) -> _Result: ...
    @property
    def se_ln_G(self) -> _Result: ...
    @property
    def confidence_lower(self) -> _Result: ...
    @property
    def confidence_upper(self) -> _Result: ...
    @property
    def prediction_lower(self) -> _Result: ...
    @property
    def prediction_upper(self) -> _Result: ...

class Fit:
    """A fit file of gapstiff-calibrate --json (Eqs. 10-17): its constants, the covariance of
    theta = (ln A, alpha, n, eta, phi_tilde), the residual variance of ln G and its degrees of
    freedom; predict() gives G with its intervals (the library's prediction.hpp)."""

    @property
    def source(self) -> str: ...
    @property
    def input(self) -> str: ...
    @property
    def stage(self) -> str: ...
    @property
    def n_rows(self) -> int: ...
    @property
    def confidence(self) -> float: ...
    @property
    def parameters(self) -> Parameters: ...
    @property
    def status(self) -> Dict[str, str]: ...
    @property
    def theta_names(self) -> Tuple[str, ...]: ...
    @property
    def covariance(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def residual_variance(self) -> float: ...
    @property
    def dof(self) -> int: ...
    @property
    def rho_f(self) -> Optional[float]: ...
    @property
    def rho_a(self) -> Optional[float]: ...
    @property
    def notes(self) -> List[str]: ...
    def predict(
        self,
        e: _Values,
        sigma3: _Values,
        psi_a: Optional[_Values] = None,
        mu_sigma: _Values = 1.0,
        *,
        rho_f: Optional[float] = None,
        rho_a: Optional[float] = None,
    ) -> Prediction: ...

def read_fit(path: Union[str, "os.PathLike[str]"]) -> Fit:
    """The fit file of gapstiff-calibrate --json (Eqs. 10-17); InputError names a refused file."""

class Calibration:
    """A fit of the model's constants (Eqs. 10-17); report and to_dict() are gapstiff-calibrate's
    text and --json."""

    @property
    def source(self) -> str: ...
    @property
    def n_rows(self) -> int: ...
    @property
    def stage(self) -> str: ...
    @property
    def loss(self) -> str: ...
    @property
    def converged(self) -> bool: ...
    @property
    def confidence(self) -> float: ...
    @property
    def preset(self) -> Optional[str]: ...
    @property
    def names(self) -> Tuple[str, ...]: ...
    @property
    def estimates(self) -> Dict[str, float]: ...
    @property
    def std_errors(self) -> Dict[str, float]: ...
    @property
    def intervals(self) -> Dict[str, Tuple[float, float]]: ...
    @property
    def status(self) -> Dict[str, str]: ...
    @property
    def notes(self) -> Dict[str, str]: ...
    @property
    def unidentifiable(self) -> List[str]: ...
    @property
    def parameters(self) -> Parameters: ...
    @property
    def theta_names(self) -> Tuple[str, ...]: ...
    @property
    def covariance(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def correlation(self) -> numpy.typing.NDArray[numpy.float64]: ...
    @property
    def goodness(self) -> Dict[str, Any]: ...
    @property
    def residuals(self) -> Dict[str, Any]: ...
    @property
    def stages(self) -> List[Dict[str, Any]]: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def report(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def picture_data(self) -> Dict[str, Any]: ...

class Comparison:
    """The model comparison of gapstiff-calibrate --compare, best first."""

    @property
    def source(self) -> str: ...
    @property
    def rows(self) -> List[Dict[str, Any]]: ...
    @property
    def phi_tilde(self) -> Optional[float]: ...
    @property
    def report(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def __len__(self) -> int: ...

def calibrate(
    data: _Data,
    *,
    stage: str = 'two-stage',
    loss: str = 'none',
    loss_scale: Optional[float] = None,
    fix: Optional[Mapping[str, float]] = None,
    preset: _PresetLike = None,
    fit_phi_tilde: bool = False,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    columns: Optional[List[str]] = None,
    max_iterations: int = 200,
) -> Calibration:
    """The fit of gapstiff-calibrate: A, alpha, n (Eqs. 10-12), then eta (Eq. 16), on ln G (Eq. 17)."""

def compare(
    data: _Data,
    *,
    phi_tilde: Optional[float] = None,
    nu_m: float = 0.25,
    preset: _PresetLike = None,
    rho_f: Optional[float] = None,
    rho_a: Optional[float] = None,
    columns: Optional[List[str]] = None,
    max_iterations: int = 200,
) -> Comparison:
    """The ranking of gapstiff-calibrate --compare: Eqs. 10-17 among the alternative models."""
