"""The footing loaded in increments with the hypoelastic law at every quadrature point.

State per point: the stress (4 components, law's Voigt order) and the void ratio, committed at
the end of each increment. Each Newton iteration of an increment evaluates the strain increment
since the committed state at every point (one compiled expression), updates every point from its
committed state in one call of gapstiff.hypoelastic_update (the UMAT's library call, as Abaqus
calls a UMAT: from the committed state with the whole increment), and assembles the residual
with the updated stress and the Jacobian with the points' tangents:
- "consistent": the consistent tangent d sigma_1 / d(d eps) of the update (not symmetric; LU);
- "secant": the increment's secant G_theta D_hat (the consistent tangent without its rank-one
  part, i.e. without the change of G with the stress and void ratio it produces).

A point whose update the law refuses (tension, phi_a >= phi_tilde, no root of the midpoint
equation), or a Newton loop that does not converge in `max_iterations`, cuts the increment:
the committed state is restored and the increment retried with the load step times 0.5 (the
UMAT's PNEWDT); after an increment that converges, the step grows by 1.5 up to the first one."""

from dataclasses import dataclass, field
from typing import List, Optional

import numpy as np
import ufl
from dolfinx import fem
from petsc4py import PETSc

import dolfinx.fem.petsc  # noqa: F401

from .footing import Model, solve_lu, voigt_strain

CUT_BACK = 0.5  # the UMAT's PNEWDT for a refused increment
GROWTH = 1.5


@dataclass
class Attempt:
    """One try of an increment: the load factors, the residual norms (relative to the full
    load's) per iteration and, when it was cut, why."""

    start: float
    end: float
    residuals: List[float] = field(default_factory=list)
    solves: int = 0  #: linear solves (Newton iterations) made
    converged: bool = False
    refusal: Optional[str] = None  #: the first refused point's message, when one was refused
    refused_points: int = 0


@dataclass
class History:
    tangent: str
    pressure: float
    attempts: List[Attempt] = field(default_factory=list)
    load: List[float] = field(default_factory=lambda: [0.0])  #: Pa, per committed increment
    settlement: List[float] = field(default_factory=lambda: [0.0])  #: m
    #: the strain increment and the stress of the tracked point per committed increment
    point_strain_increments: List[np.ndarray] = field(default_factory=list)
    point_stresses: List[np.ndarray] = field(default_factory=list)

    @property
    def increments(self):
        return [a for a in self.attempts if a.converged]

    @property
    def cuts(self):
        return [a for a in self.attempts if not a.converged]


class IncrementalFooting:
    """The footing of `model` on `soil` under `pressure` (Pa) in `steps` equal load steps."""

    def __init__(self, soil, model: Model, pressure, steps=4, tangent="consistent",
                 tolerance=1e-10, max_iterations=25, min_step=1.0 / 1024, tracked_point=None):
        if tangent not in ("consistent", "secant"):
            raise ValueError(f"tangent = {tangent!r}; allowed: 'consistent', 'secant'")
        self.soil, self.model, self.pressure = soil, model, pressure
        self.step, self.tangent = 1.0 / steps, tangent
        self.tolerance, self.max_iterations, self.min_step = tolerance, max_iterations, min_step
        m, rule = model, model.rule
        self.u = fem.Function(m.V, name="u")  # committed displacement
        self.du = fem.Function(m.V, name="du")  # the increment's displacement so far
        self.correction = fem.Function(m.V)
        self.sigma = rule.function(4)
        self.D = rule.function(16)
        # the committed state at every quadrature point
        surcharge = soil.unit_weight * m.geometry.embedment
        self.stress = soil.geostatic_stress(m.depth_of_points, surcharge)
        self.e = np.full(rule.size, soil.e0)
        self.strain_increment = rule.expression(voigt_strain(self.du))
        v, w = ufl.TestFunction(m.V), ufl.TrialFunction(m.V)
        D = ufl.as_matrix([[self.D[4 * i + j] for j in range(4)] for i in range(4)])
        self.internal_force = fem.form(ufl.inner(self.sigma, voigt_strain(v)) * rule.dx)
        self.jacobian = fem.form(
            ufl.inner(ufl.dot(D, voigt_strain(w)), voigt_strain(v)) * rule.dx)
        # the weight and the surcharge, which the geostatic stress carries
        self.dead_load = m.unit_weight.copy()
        self.dead_load.scale(soil.unit_weight)
        self.dead_load.axpy(surcharge, m.unit_surcharge)
        self.load_factor = 0.0
        # the norm of the full footing load's vector, the residuals' scale
        self.reference = pressure * m.unit_pressure.norm()
        self.tracked = tracked_point if tracked_point is not None else self._shallow_point()

    def _shallow_point(self):
        """The quadrature point nearest (b, H): beside the footing's edge, where the law is
        most nonlinear."""
        xy = self.model.rule.coordinates()
        g = self.model.geometry
        return int(np.argmin(np.hypot(xy[:, 0] - g.half_width, xy[:, 1] - g.depth)))

    def _update(self):
        deps = self.model.rule.evaluate(self.strain_increment)
        return self.soil.update(self.stress, self.e, deps), deps

    def _residual_vector(self):
        """R = internal force - weight and surcharge - the footing's pressure, boundary rows 0."""
        b = fem.petsc.assemble_vector(self.internal_force)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fem.petsc.set_bc(b, self.model.bcs)
        b.axpy(-1.0, self.dead_load)
        b.axpy(-self.load_factor * self.pressure, self.model.unit_pressure)
        return b

    def residual_norm(self, load_factor):
        """|R| / |F_q| of the committed state under `load_factor` times the pressure (the
        geostatic state at 0 is in equilibrium with the weight and the surcharge)."""
        self.model.rule.assign(self.sigma, self.stress)
        self.load_factor = load_factor
        b = self._residual_vector()
        norm = b.norm() / self.reference
        b.destroy()
        return norm

    def _try(self, start, end):
        """Newton from the committed state to load factor `end`; the updated points on success,
        None when cut (the attempt says why)."""
        attempt = Attempt(start, end)
        self.du.x.array[:] = 0.0
        self.load_factor = end
        rule = self.model.rule
        for _ in range(self.max_iterations + 1):
            r, deps = self._update()
            if r.refused.any():
                first = min(r.reasons)
                attempt.refusal = f"point {first}: {r.reasons[first]}"
                attempt.refused_points = int(r.refused.sum())
                return attempt, None
            rule.assign(self.sigma, r.stress)
            b = self._residual_vector()
            attempt.residuals.append(b.norm() / self.reference)
            if attempt.residuals[-1] <= self.tolerance:
                b.destroy()
                attempt.converged = True
                return attempt, (r, deps)
            if len(attempt.residuals) > self.max_iterations or not np.isfinite(
                    attempt.residuals[-1]):
                b.destroy()
                break
            rule.assign(self.D, (r.tangent if self.tangent == "consistent" else r.secant)
                        .reshape(-1, 16))
            A = fem.petsc.assemble_matrix(self.jacobian, bcs=self.model.bcs)
            A.assemble()
            b.scale(-1.0)
            solve_lu(A, b, self.correction.vector)
            A.destroy()
            b.destroy()
            self.correction.x.scatter_forward()
            self.du.x.array[:] += self.correction.x.array
            attempt.solves += 1
        return attempt, None

    def run(self):
        """Loads the footing to the full pressure; returns the History."""
        h = History(self.tangent, self.pressure)
        lam, step = 0.0, self.step
        while lam < 1.0 - 1e-12:
            step = min(step, 1.0 - lam)
            attempt, done = self._try(lam, lam + step)
            h.attempts.append(attempt)
            if done is None:
                step *= CUT_BACK
                if step < self.min_step:
                    raise RuntimeError(f"footing: load step {step} below {self.min_step} at "
                                       f"load factor {lam}; last refusal: {attempt.refusal}")
                continue
            r, deps = done
            self.stress = r.stress.copy()
            self.e = r.e.copy()
            self.u.x.array[:] += self.du.x.array
            lam += step
            step = min(step * GROWTH, self.step)
            h.load.append(lam * self.pressure)
            h.settlement.append(self.model.settlement(self.u))
            h.point_strain_increments.append(deps[self.tracked].copy())
            h.point_stresses.append(self.stress[self.tracked].copy())
        return h


def convergence_orders(residuals, floor=1e-13):
    """The observed orders ln(r[k+1] / r[k]) / ln(r[k] / r[k-1]) of a Newton sequence, over the
    residuals above `floor` (rounding) and after the first iteration (whose step can raise the
    residual): about 2 for quadratic convergence, 1 for linear."""
    r = [x for x in residuals[1:] if x > floor]
    return [np.log(r[k + 1] / r[k]) / np.log(r[k] / r[k - 1]) for k in range(1, len(r) - 1)]


def contraction_rates(residuals, floor=1e-13):
    """r[k+1] / r[k] over the residuals above `floor` after the first iteration: a constant
    below 1 for linear convergence, falling towards 0 for quadratic."""
    r = [x for x in residuals[1:] if x > floor]
    return [r[k + 1] / r[k] for k in range(len(r) - 1)]
