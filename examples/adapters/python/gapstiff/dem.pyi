"""Type stub of gapstiff.dem (the extension gapstiff._dem): the probe of a packing."""

import os
from typing import Any, Dict, List, Optional, Union

import numpy
import numpy.typing

class Probe:
    """A probed packing: its state and its stiffness (Eq. 7); report and to_dict() are
    gapstiff-dem-probe's table and --json."""

    @property
    def input(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def e(self) -> float: ...
    @property
    def phi_a(self) -> float: ...
    @property
    def p(self) -> float: ...
    @property
    def sigma3(self) -> float: ...
    @property
    def Z(self) -> float: ...
    @property
    def G(self) -> Optional[float]: ...
    @property
    def K(self) -> Optional[float]: ...
    @property
    def G_iso(self) -> Optional[float]: ...
    @property
    def C(self) -> Optional[numpy.typing.NDArray[numpy.float64]]: ...
    @property
    def notes(self) -> List[str]: ...
    @property
    def report(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...

def probe(
    path_or_checkpoint: Union[str, "os.PathLike[str]"],
    *,
    probe: Optional[str] = 'static',
    shear_modulus: float = 10000000000.0,
    poisson: float = 0.15,
    friction: float = 0.3,
    density_scale: float = 1.0,
    type_map: str = '',
    units: str = 'si',
    sigma3: Optional[float] = None,
    probe_strain: float = 1e-05,
    probe_steps: int = 4000,
    settle: bool = True,
    settle_max: int = 200000,
) -> Probe:
    """The probe of gapstiff-dem-probe: the state and G of Eq. (7) (static: K, G, the 6x6 C)."""
