"""The soil: the model's constants and mixture, the geostatic state and the law at a quadrature
point, all through the gapstiff module (gapstiff.shear_modulus, gapstiff.hypoelastic_update).

Conventions (those of gapstiff/elasticity.hpp and the UMAT): stresses tension-positive in Pa,
Voigt order 11, 22, 33, 12 for plane strain (x horizontal = 1, y vertical = 2, the out-of-plane
direction 3), engineering shear strain; p' = -(s11 + s22 + s33) / 3 is the model's sigma3."""

from dataclasses import dataclass

import numpy as np

import gapstiff


@dataclass(frozen=True)
class Soil:
    """A dry, uniform gap-graded soil under its own weight."""

    preset: str = "dem-spherical"  #: Table 2's constants and densities
    psi_a: float = 0.20  #: coarse mass fraction
    e0: float = 0.55  #: void ratio of the geostatic state (uniform with depth)
    nu: float = 0.25  #: Poisson's ratio of the law (K = 2(1 + nu) / (3(1 - 2 nu)) G)
    K0: float = 0.5  #: horizontal over vertical effective stress at rest
    unit_weight: float = 18e3  #: N/m^3
    gravity: float = 9.81  #: m/s^2
    rule: str = "midpoint"  #: the update's integration rule

    @property
    def density(self):
        """Mass density, kg/m^3."""
        return self.unit_weight / self.gravity

    @property
    def k_over_g(self):
        return 2.0 * (1.0 + self.nu) / (3.0 * (1.0 - 2.0 * self.nu))

    def geostatic_stress(self, depth, surcharge=0.0):
        """The at-rest stress (..., 4) at `depth` (m) below a surface carrying `surcharge` (Pa):
        sigma_v = -(surcharge + gamma z), sigma_h = K0 sigma_v in both horizontal directions
        (plane strain: 11 and 33), no shear."""
        depth = np.asarray(depth, dtype=float)
        sv = -(surcharge + self.unit_weight * depth)
        return np.stack([self.K0 * sv, sv, self.K0 * sv, np.zeros_like(sv)], axis=-1)

    def mean_stress(self, depth, surcharge=0.0):
        """p' of the geostatic state, Pa."""
        sv = surcharge + self.unit_weight * np.asarray(depth, dtype=float)
        return sv * (1.0 + 2.0 * self.K0) / 3.0

    def shear_modulus(self, e, p_mean):
        """G of Eq. (12) + Eq. (17) at (e, sigma3 = p'), Pa."""
        return gapstiff.shear_modulus(e, p_mean, psi_a=self.psi_a, preset=self.preset)

    def small_strain_modulus(self, depth, surcharge=0.0):
        """G0 of the geostatic state at `depth`, Pa."""
        return self.shear_modulus(self.e0, self.mean_stress(depth, surcharge))

    def update(self, stress, e, dstrain):
        """One hypoelastic increment at every point (gapstiff.hypoelastic_update, the UMAT's
        call): stress, dstrain (n, 4); e (n,)."""
        return gapstiff.hypoelastic_update(stress, e, dstrain, psi_a=self.psi_a,
                                           preset=self.preset, nu=self.nu, rule=self.rule)

    def umat_props(self):
        """The UMAT's PROPS for this soil (examples/adapters/abaqus/gapstiff_umat.h)."""
        p = gapstiff.presets[self.preset]
        c = p.parameters
        rule = {"forward-euler": 0.0, "midpoint": 1.0, "backward-euler": 2.0}[self.rule]
        return [c.A, c.alpha, c.n, c.eta, c.phi_tilde, self.psi_a, p.rho_f, p.rho_a, self.nu,
                self.e0, c.sigma_r, rule]
