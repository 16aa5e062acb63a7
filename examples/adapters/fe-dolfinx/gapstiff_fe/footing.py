"""A strip footing on the soil: the half-domain 0 <= x <= L, 0 <= y <= H (symmetry at x = 0),
plane strain, P2 triangles, a uniform pressure q on 0 <= x <= b of the top (the footing's half
width b), rollers on both sides, the base fixed. The footing is embedded: the soil above its
base, `embedment` deep, is a surcharge gamma D on the whole top (the geostatic stress starts from
it; it keeps p' > 0 at the surface beside the footing). The settlement is -u_y at (0, H), the
footing's centre.

Voigt strain of a plane-strain displacement, in the law's order 11, 22, 33, 12 with engineering
shear: (du_x/dx, du_y/dy, 0, du_x/dy + du_y/dx)."""

from dataclasses import dataclass

import numpy as np
import ufl
from dolfinx import fem, mesh
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx.fem.petsc  # noqa: F401  (assemble_matrix, assemble_vector, set_bc)

from .quadrature import QuadratureRule


@dataclass(frozen=True)
class Geometry:
    half_width: float = 1.0  #: b, m
    length: float = 10.0  #: L, m (the half-domain's width)
    depth: float = 10.0  #: H, m
    cells_per_metre: float = 2.0  #: triangle pairs per metre in each direction
    embedment: float = 1.0  #: D, m: the surcharge on the top is gamma D

    def refined(self, factor):
        return Geometry(self.half_width, self.length, self.depth, self.cells_per_metre * factor,
                        self.embedment)


def voigt_strain(u):
    """The plane-strain strain of u in the law's Voigt order (11, 22, 33, 12; gamma_12)."""
    return ufl.as_vector([u[0].dx(0), u[1].dx(1), 0.0, u[0].dx(1) + u[1].dx(0)])


class Model:
    """The mesh, the P2 displacement space, its boundary conditions, the footing's load vector
    and the quadrature rule of degree 2 (3 points per triangle, exact for the stiffness of
    P2 elements with G constant per point)."""

    def __init__(self, geometry, degree=2):
        g = geometry
        nx = int(round(g.length * g.cells_per_metre))
        ny = int(round(g.depth * g.cells_per_metre))
        if abs(g.half_width * g.cells_per_metre - round(g.half_width * g.cells_per_metre)) > 1e-9:
            raise ValueError("footing: the footing's edge x = b must be a mesh line "
                             f"(b * cells_per_metre = {g.half_width * g.cells_per_metre})")
        self.geometry = g
        self.mesh = mesh.create_rectangle(
            MPI.COMM_SELF, [np.array([0.0, 0.0]), np.array([g.length, g.depth])], [nx, ny],
            cell_type=mesh.CellType.triangle)
        self.V = fem.VectorFunctionSpace(self.mesh, ("Lagrange", degree))
        self.rule = QuadratureRule(self.mesh, 2 * (degree - 1))
        fdim = self.mesh.topology.dim - 1
        dofs = []
        for axis, where in ((0, lambda x: np.isclose(x[0], 0.0) | np.isclose(x[0], g.length)),
                            (1, lambda x: np.isclose(x[1], 0.0))):
            facets = mesh.locate_entities_boundary(self.mesh, fdim, where)
            dofs.append((axis, fem.locate_dofs_topological(self.V.sub(axis), fdim, facets)))
        base = mesh.locate_entities_boundary(self.mesh, fdim, lambda x: np.isclose(x[1], 0.0))
        dofs.append((0, fem.locate_dofs_topological(self.V.sub(0), fdim, base)))
        zero = PETSc.ScalarType(0)
        self.bcs = [fem.dirichletbc(zero, d, self.V.sub(axis)) for axis, d in dofs]
        loaded = mesh.locate_entities_boundary(
            self.mesh, fdim,
            lambda x: np.isclose(x[1], g.depth) & (x[0] <= g.half_width + 1e-9))
        top = mesh.locate_entities_boundary(self.mesh, fdim, lambda x: np.isclose(x[1], g.depth))
        marks = np.where(np.isin(top, loaded), 1, 2).astype(np.int32)
        order = np.argsort(top)
        tags = mesh.meshtags(self.mesh, fdim, top[order], marks[order])
        ds = ufl.Measure("ds", domain=self.mesh, subdomain_data=tags)
        self.ds_footing, self.ds_top = ds(1), ds(1) + ds(2)
        # the dof of u_y at the footing's centre (0, H)
        x = self.V.tabulate_dof_coordinates()
        centre = np.flatnonzero(np.isclose(x[:, 0], 0.0) & np.isclose(x[:, 1], g.depth))
        self.centre = int(centre[0]) * 2 + 1
        self.depth_of_points = g.depth - self.rule.coordinates()[:, 1]

        # the load vectors per unit load (downwards), with the boundary rows zeroed: the pressure
        # on the footing, the surcharge on the whole top, the weight (forms without Constants,
        # which FFCx would compile anew for each instance)
        v = ufl.TestFunction(self.V)
        self.unit_pressure = self._load_vector(-v[1] * self.ds_footing)
        self.unit_surcharge = self._load_vector(-v[1] * self.ds_top)
        self.unit_weight = self._load_vector(-v[1] * ufl.dx(domain=self.mesh))

    def _load_vector(self, form):
        b = fem.petsc.assemble_vector(fem.form(form))
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        fem.petsc.set_bc(b, self.bcs)
        return b

    def settlement(self, u):
        return -float(u.x.array[self.centre])


def isotropic_tangent(G, k_over_g):
    """G D_hat in the law's plane-strain Voigt order (11, 22, 33, 12) as a UFL matrix."""
    lam = G * (k_over_g - 2.0 / 3.0)
    return ufl.as_matrix([[lam + 2 * G, lam, lam, 0], [lam, lam + 2 * G, lam, 0],
                          [lam, lam, lam + 2 * G, 0], [0, 0, 0, G]])


@dataclass
class LinearResult:
    settlement: float  #: m, at the footing's centre
    model: Model
    displacement: fem.Function
    G: np.ndarray  #: Pa, at every quadrature point


def linear_settlement(geometry, shear_modulus, k_over_g, pressure):
    """The footing's settlement under `pressure` (Pa) with the small-strain stiffness
    `shear_modulus(depth)` (Pa, at every quadrature point) and K = k_over_g G: one linear
    solve (the geostatic stress is in equilibrium with the weight and needs no solve)."""
    model = Model(geometry)
    G = model.rule.function()
    G_values = shear_modulus(model.depth_of_points)
    model.rule.assign(G, G_values)
    u, v = ufl.TrialFunction(model.V), ufl.TestFunction(model.V)
    D = isotropic_tangent(G, k_over_g)
    a = fem.form(ufl.inner(ufl.dot(D, voigt_strain(u)), voigt_strain(v)) * model.rule.dx)
    A = fem.petsc.assemble_matrix(a, bcs=model.bcs)
    A.assemble()
    b = model.unit_pressure.copy()
    b.scale(pressure)
    displacement = fem.Function(model.V)
    solve_lu(A, b, displacement.vector)
    displacement.x.scatter_forward()
    A.destroy()
    b.destroy()
    return LinearResult(model.settlement(displacement), model, displacement, G_values)


def solve_lu(A, b, x):
    """x = A^-1 b by a direct solve (PETSc's LU; A need not be symmetric)."""
    ksp = PETSc.KSP().create(MPI.COMM_SELF)
    ksp.setOperators(A)
    ksp.setType(PETSc.KSP.Type.PREONLY)
    ksp.getPC().setType(PETSc.PC.Type.LU)
    ksp.solve(b, x)
    ksp.destroy()


def observed_order(settlements, factor=2.0):
    """The convergence order of three settlements on meshes refined by `factor` each time
    (Richardson): p = ln((s1 - s2) / (s2 - s3)) / ln(factor), and the extrapolated settlement."""
    s1, s2, s3 = settlements[-3:]
    p = np.log((s1 - s2) / (s2 - s3)) / np.log(factor)
    return p, s3 + (s3 - s2) / (factor ** p - 1.0)
