"""A soil column's first natural frequency: vertically propagating shear waves (the antiplane
displacement u_z(x, y), div(G grad u_z) = rho d2u_z/dt2) in a column of height H on a rigid
base with a free top, one column of quadrilaterals, by a generalised eigen-solve (SLEPc,
shift-and-invert about zero) with G at every quadrature point.

Closed forms it is checked against:
- uniform G: f1 = Vs / (4 H), Vs = sqrt(G / rho);
- G growing as a power of depth, G = G_H (z / H)^m (the geostatic field of a uniform void ratio:
  G ~ p'^n, p' ~ z, so m = n of Eq. 10): u = z^((1-m)/2) J_-nu(k z^((2-m)/2)) with
  nu = (1 - m) / (2 - m), and the base condition gives
  f1 = (2 - m) Vs_H j / (4 pi H), j the first zero of J_-nu, Vs_H = sqrt(G_H / rho)
  (m = 0: j = pi/2, f1 = Vs / (4 H))."""

from dataclasses import dataclass

import numpy as np
import ufl
from dolfinx import fem, mesh
from mpi4py import MPI
from petsc4py import PETSc
from scipy import optimize, special
from slepc4py import SLEPc

import dolfinx.fem.petsc  # noqa: F401  (assemble_matrix)

from .quadrature import QuadratureRule


@dataclass
class ColumnResult:
    frequency: float  #: Hz, the eigen-solve's first
    closed_form: float  #: Hz
    exponent: float  #: m of the closed form's G ~ z^m (0: uniform)
    cells: int  #: quadrilaterals over the height
    depth: np.ndarray  #: m, of the mode's nodes on the column's axis, from the top
    mode: np.ndarray  #: the first mode there, 1 at the top

    @property
    def relative_error(self):
        return self.frequency / self.closed_form - 1.0


def _first_zero(m):
    """The first zero of J_-nu, nu = (1 - m) / (2 - m): between those of J_-1/2 (pi/2, m = 0)
    and J_0 (2.405, m = 1)."""
    nu = (1.0 - m) / (2.0 - m)
    return optimize.brentq(lambda x: special.jv(-nu, x), 1.0, 2.6, xtol=1e-14)


def power_law_frequency(G_base, density, height, m):
    """f1 of a column with G = G_base (z / H)^m (closed form, see the module comment)."""
    return (2.0 - m) * np.sqrt(G_base / density) * _first_zero(m) / (4.0 * np.pi * height)


def power_law_mode(depth, height, m):
    """The first mode of that column, 1 at the top: (z/H)^((1-m)/2) J_-nu(j (z/H)^((2-m)/2)),
    divided by its limit (j/2)^-nu / Gamma(1 - nu) at z = 0 (m = 0: cos(pi z / 2H))."""
    nu = (1.0 - m) / (2.0 - m)
    j = _first_zero(m)
    s = np.maximum(np.asarray(depth, dtype=float) / height, 1e-300)
    u = s ** ((1.0 - m) / 2.0) * special.jv(-nu, j * s ** ((2.0 - m) / 2.0))
    return u * special.gamma(1.0 - nu) * (j / 2.0) ** nu


def column_frequency(shear_modulus, density, height, cells, closed_form, exponent, width=1.0,
                     degree=2):
    """The first natural frequency of the column: `shear_modulus(depth)` (Pa, an array function)
    at every quadrature point, P`degree` Lagrange elements on `cells` quadrilaterals."""
    msh = mesh.create_rectangle(MPI.COMM_SELF, [np.array([0.0, 0.0]), np.array([width, height])],
                                [1, cells], cell_type=mesh.CellType.quadrilateral)
    V = fem.FunctionSpace(msh, ("Lagrange", degree))
    rule = QuadratureRule(msh, 2 * degree)
    G = rule.function()
    rule.assign(G, shear_modulus(height - rule.coordinates()[:, 1]))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    stiffness = fem.form(G * ufl.inner(ufl.grad(u), ufl.grad(v)) * rule.dx)
    mass = fem.form(u * v * rule.dx)  # times the density below (no Constant: one compiled form)
    base = mesh.locate_entities_boundary(msh, 1, lambda x: np.isclose(x[1], 0.0))
    bc = fem.dirichletbc(PETSc.ScalarType(0), fem.locate_dofs_topological(V, 1, base), V)
    K = fem.petsc.assemble_matrix(stiffness, bcs=[bc])
    K.assemble()
    M = fem.petsc.assemble_matrix(mass, bcs=[bc], diagonal=0.0)
    M.assemble()
    M.scale(density)

    solver = SLEPc.EPS().create(MPI.COMM_SELF)
    solver.setOperators(K, M)
    solver.setProblemType(SLEPc.EPS.ProblemType.GHEP)
    solver.getST().setType(SLEPc.ST.Type.SINVERT)
    solver.setTarget(0.0)
    solver.setWhichEigenpairs(SLEPc.EPS.Which.TARGET_MAGNITUDE)
    solver.setDimensions(1)
    solver.setTolerances(1e-12, 200)
    solver.solve()
    if solver.getConverged() < 1:
        raise RuntimeError("column: the eigen-solve found no eigenpair")
    mode = K.createVecRight()
    omega2 = solver.getEigenpair(0, mode).real
    x = V.tabulate_dof_coordinates()
    axis = np.isclose(x[:, 0], 0.0)
    order = np.argsort(-x[axis, 1])
    depth = height - x[axis, 1][order]
    shape = mode.array[axis][order]
    for A in (K, M, mode):
        A.destroy()
    solver.destroy()
    return ColumnResult(float(np.sqrt(omega2) / (2.0 * np.pi)), closed_form, exponent, cells,
                        depth, shape / shape[0])


def uniform_column(G, density, height, cells, **kw):
    """The column with one G everywhere, against Vs / (4 H)."""
    return column_frequency(lambda z: np.full_like(z, G), density, height, cells,
                            np.sqrt(G / density) / (4.0 * height), 0.0, **kw)


def geostatic_column(soil, height, cells, **kw):
    """The column with the geostatic G0 of `soil` at every quadrature point, against the
    power-law closed form with m = n of the soil's constants."""
    import gapstiff

    n = gapstiff.presets[soil.preset].parameters.n
    closed = power_law_frequency(float(soil.small_strain_modulus(height)), soil.density, height, n)
    return column_frequency(soil.small_strain_modulus, soil.density, height, cells, closed, n,
                            **kw)
