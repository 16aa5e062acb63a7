"""The pictures of the analyses (matplotlib, Agg): the footing's G0 and displacement fields, its
load-settlement curves and the Newton residuals per increment; the column's first modes."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import os  # noqa: E402

import numpy as np  # noqa: E402


def _save(fig, path):
    """Writes the picture whole or not at all (a temporary file renamed over `path`)."""
    temporary = path.with_name(path.name + ".part")
    try:
        fig.savefig(temporary, dpi=90, format="png")
        os.replace(temporary, path)
    finally:
        plt.close(fig)
        if temporary.exists():
            temporary.unlink()


def _triangulation(model):
    """The mesh's triangles on the vertex nodes of the P2 space (basix numbers a triangle's
    three vertices first), with every node's coordinates (the edge nodes stay unused)."""
    xy = model.V.tabulate_dof_coordinates()[:, :2]
    cells = model.V.dofmap.list.array.reshape(len(model.rule.cells), -1)[:, :3]
    return mtri.Triangulation(xy[:, 0], xy[:, 1], cells)


def footing_picture(path, model, G0, displacement, linear, histories, pressure):
    """Four panels: G0 at every quadrature point (cell means), |u| under the full pressure with
    the displaced mesh (exaggerated), load against settlement (the law with both tangents and
    the linear G0 solution), the Newton residuals per increment (consistent against secant)."""
    tri = _triangulation(model)
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    a = ax[0, 0]
    cell_G = np.asarray(G0).reshape(len(model.rule.cells), -1).mean(axis=1)
    pc = a.tripcolor(tri, facecolors=cell_G / 1e6, cmap="viridis")
    fig.colorbar(pc, ax=a, label="G0 (MPa)")
    a.set_title("G0 at the quadrature points (geostatic state, Eq. 17 at p')")
    a.set_aspect("equal")
    a.set_xlabel("x (m)")
    a.set_ylabel("y (m)")

    a = ax[0, 1]
    uv = displacement.x.array.reshape(-1, 2)
    magnitude = np.hypot(uv[:, 0], uv[:, 1])
    scale = 0.1 * model.geometry.depth / max(magnitude.max(), 1e-30)
    moved = mtri.Triangulation(tri.x + scale * uv[:, 0], tri.y + scale * uv[:, 1], tri.triangles)
    pc = a.tripcolor(moved, magnitude * 1e3, shading="gouraud", cmap="magma")
    a.triplot(moved, lw=0.2, color="w", alpha=0.4)
    fig.colorbar(pc, ax=a, label="|u| (mm)")
    a.set_title(f"|u| at q = {pressure / 1e3:g} kPa (displacements x {scale:.0f})")
    a.set_aspect("equal")
    a.set_xlabel("x (m)")

    a = ax[1, 0]
    styles = {"consistent": dict(marker="o", ls="-"), "secant": dict(marker="x", ls="--")}
    for h in histories:
        a.plot(np.array(h.settlement) * 1e3, np.array(h.load) / 1e3, label=f"law, {h.tangent}",
               **styles[h.tangent])
    q = np.linspace(0.0, pressure, 5)
    a.plot(q / pressure * linear * 1e3, q / 1e3, ":", color="k", label="linear, G0")
    a.set_xlabel("settlement at the centre (mm)")
    a.set_ylabel("footing pressure q (kPa)")
    a.set_title("load-settlement")
    a.legend()
    a.grid(alpha=0.3)

    a = ax[1, 1]
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(h.increments) for h in histories)))
    for h in histories:
        for k, inc in enumerate(h.increments):
            a.semilogy(range(len(inc.residuals)), inc.residuals, color=colours[k],
                       label=f"{h.tangent}, increment {k + 1}", **styles[h.tangent])
    a.set_xlabel("Newton iteration")
    a.set_ylabel("|R| / |F_q|")
    a.set_title("Newton residuals per increment: consistent (o) against secant (x)")
    a.legend(fontsize=7, ncol=2)
    a.grid(alpha=0.3, which="both")
    fig.tight_layout()
    _save(fig, path)


def column_picture(path, uniform, geostatic, height):
    """The first modes of the column with uniform G and with the geostatic G0 against their
    closed forms (column.power_law_mode)."""
    from .column import power_law_mode

    fig, ax = plt.subplots(1, 2, figsize=(10, 5))
    z = np.linspace(0, height, 200)
    for a, r, title in ((ax[0], uniform, "uniform G"),
                        (ax[1], geostatic, f"geostatic G0 ~ z^{geostatic.exponent:g}")):
        a.plot(r.mode, r.depth, "o", ms=3, label=f"FE, f1 = {r.frequency:.4f} Hz")
        a.plot(power_law_mode(z, height, r.exponent), z, "-",
               label=f"closed form, f1 = {r.closed_form:.4f} Hz")
        a.set_title(f"soil column, {title}")
        a.invert_yaxis()
        a.set_xlabel("first mode (1 at the top)")
        a.set_ylabel("depth z (m)")
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    fig.tight_layout()
    _save(fig, path)
