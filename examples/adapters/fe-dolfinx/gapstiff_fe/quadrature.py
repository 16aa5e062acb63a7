"""Fields at the quadrature points of a dolfinx 0.5 mesh: the points of one rule (basix's default
scheme, the one the forms integrate with), functions on a quadrature element that forms take as
coefficients, and UFL expressions evaluated at every point of every cell in one call."""

import basix
import numpy as np
import ufl
from dolfinx import fem

_basix_cells = {"triangle": basix.CellType.triangle,
                "quadrilateral": basix.CellType.quadrilateral}


class QuadratureRule:
    """The quadrature rule of `degree` on every cell of `mesh`; point values are arrays
    (cells * points, components) in cell order, then point order."""

    def __init__(self, mesh, degree):
        self.mesh = mesh
        self.degree = degree
        cell = mesh.ufl_cell().cellname()
        self.points, self.weights = basix.make_quadrature(_basix_cells[cell], degree)
        self.cells = np.arange(mesh.topology.index_map(mesh.topology.dim).size_local,
                               dtype=np.int32)
        self.dx = ufl.dx(domain=mesh,
                         metadata={"quadrature_degree": degree, "quadrature_scheme": "default"})

    @property
    def size(self):
        """Number of quadrature points on the mesh."""
        return len(self.cells) * len(self.weights)

    def function(self, components=1):
        """A function on the quadrature element (scalar, or a vector of `components`)."""
        cell = self.mesh.ufl_cell()
        if components == 1:
            element = ufl.FiniteElement("Quadrature", cell, self.degree, quad_scheme="default")
        else:
            element = ufl.VectorElement("Quadrature", cell, self.degree, dim=components,
                                        quad_scheme="default")
        return fem.Function(fem.FunctionSpace(self.mesh, element))

    def expression(self, expr):
        """A compiled UFL expression at the rule's points (evaluate it with `evaluate`)."""
        return fem.Expression(expr, self.points)

    def evaluate(self, expression):
        """The values (points, components) of a compiled expression at every point."""
        values = expression.eval(self.cells)
        return values.reshape(self.size, -1)

    def assign(self, function, values):
        """Writes point values (points, components) into a quadrature function."""
        space = function.function_space
        bs = space.dofmap.bs
        dofs = space.dofmap.list.array.reshape(len(self.cells), -1)
        function.x.array.reshape(-1, bs)[dofs.ravel()] = np.asarray(values).reshape(-1, bs)
        function.x.scatter_forward()

    def coordinates(self):
        """The (x, y) of every point."""
        return self.evaluate(self.expression(ufl.SpatialCoordinate(self.mesh)))
