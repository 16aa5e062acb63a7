"""SI conversions at the edges (gapstiff works in SI: Pa, kg/m^3)."""

Pa: float
kPa: float
MPa: float
GPa: float
#: The paper's reference stress sigma_r of Eq. (10), Pa.
reference_stress: float
#: The density of quartz, the paper's particle density (kg/m^3).
quartz_density: float
