"""gapstiff: the small-strain shear modulus of gap-graded granular soils.

The C++ library's model (Shi, Nie, Zhao & Gao, the homogenization equation, Eqs. 1-17) on
numbers and numpy arrays:

>>> import gapstiff
>>> gapstiff.shear_modulus(0.517, 100e3, psi_a=0.289, preset="dem-spherical")  # Pa

Arrays broadcast together like numpy's ufuncs; float64 goes through the library's vectorised
double kernel, float32 through its float path. Invalid input raises InvalidState (a ValueError)
with the library's message.
"""

import sys as _sys

from ._gapstiff import (
    A_printed_to_SI,
    Evaluation,
    HypoelasticUpdate,
    Fit,
    InputError,
    InvalidState,
    OutputError,
    RunError,
    Mixture,
    Parameters,
    Prediction,
    Preset,
    ShearModulusGradient,
    __version__,
    aggregate_solid_share,
    coarse_mass_fraction,
    coarse_volume_fraction,
    coarse_volume_fraction_from_void_ratios,
    coarse_volume_fraction_from_volumes,
    densest_packing_fraction,
    evaluate,
    hypoelastic_update,
    matrix_shear_modulus,
    matrix_sustained_limit,
    matrix_void_ratio,
    matrix_void_ratio_from_fraction,
    packing_fraction,
    presets,
    read_fit,
    shear_modulus,
    shear_modulus_gradient,
    solid_volume_ratio,
    structure_variable,
    units,
    void_ratio_after_volumetric_strain,
    void_ratio_from_matrix,
)

_sys.modules[__name__ + ".units"] = units

from . import dem  # noqa: E402  (the DEM probe: gapstiff.dem.probe)

try:  # the calibration (Ceres), when the library was built with it
    from ._calibration import Calibration, Comparison, calibrate, compare
except ImportError as _missing:  # pragma: no cover - a build without Ceres
    _calibration_missing = str(_missing)

    def calibrate(*args, **kwargs):
        raise ImportError("gapstiff.calibrate: this build has no calibration (" +
                          _calibration_missing + ")")

    compare = calibrate
    Calibration = Comparison = None

__all__ = [
    "A_printed_to_SI",
    "Calibration",
    "Comparison",
    "Evaluation",
    "HypoelasticUpdate",
    "Fit",
    "InputError",
    "InvalidState",
    "OutputError",
    "RunError",
    "calibrate",
    "compare",
    "dem",
    "Mixture",
    "Parameters",
    "Prediction",
    "Preset",
    "ShearModulusGradient",
    "aggregate_solid_share",
    "coarse_mass_fraction",
    "coarse_volume_fraction",
    "coarse_volume_fraction_from_void_ratios",
    "coarse_volume_fraction_from_volumes",
    "densest_packing_fraction",
    "evaluate",
    "hypoelastic_update",
    "matrix_shear_modulus",
    "matrix_sustained_limit",
    "matrix_void_ratio",
    "matrix_void_ratio_from_fraction",
    "packing_fraction",
    "presets",
    "read_fit",
    "shear_modulus",
    "shear_modulus_gradient",
    "solid_volume_ratio",
    "structure_variable",
    "units",
    "void_ratio_after_volumetric_strain",
    "void_ratio_from_matrix",
]
