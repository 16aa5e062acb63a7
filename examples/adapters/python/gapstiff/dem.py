"""gapstiff.dem: the state and the small-strain stiffness of a packing (a LAMMPS data file or a
gapstiff checkpoint), as gapstiff-dem-probe gives them.

>>> probe = gapstiff.dem.probe("packing.data.gz")
>>> probe.G, probe.K, probe.C  # Pa; C the 6x6 tensor of the static probe (numpy)
"""

try:  # the DEM component, when the library was built with it
    from ._dem import Probe, probe
except ImportError as _missing:  # pragma: no cover - a build without the DEM
    _dem_missing = str(_missing)
    Probe = None

    def probe(*args, **kwargs):
        raise ImportError("gapstiff.dem.probe: this build has no DEM (" + _dem_missing + ")")

__all__ = ["Probe", "probe"]
