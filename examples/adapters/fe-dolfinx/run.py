#!/usr/bin/python3
"""gapstiff in dolfinx 0.5: a soil column's first natural frequency and a strip footing's
settlement with the small-strain stiffness G0 of the geostatic state at every quadrature point,
then the footing loaded in increments with the hypoelastic law of gapstiff/elasticity.hpp in the
Newton loop (consistent tangent against secant). Prints Markdown tables and writes the pictures
column.png and footing.png into --out.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/adapters/fe-dolfinx/run.py --out fe
"""

import argparse
import logging
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from gapstiff_fe import column, footing, incremental, pictures  # noqa: E402
from gapstiff_fe.soil import Soil  # noqa: E402


def positive(text):
    x = float(text)
    if not np.isfinite(x) or x <= 0:
        raise argparse.ArgumentTypeError(f"{text} is not a finite number > 0")
    return x


def positive_int(text):
    try:
        k = int(text)
    except ValueError:
        k = 0
    if k <= 0:
        raise argparse.ArgumentTypeError(f"{text} is not an integer > 0")
    return k


def small_strain_modulus(soil, geometry):
    """G0(depth) of the geostatic state under the footing's surcharge gamma D."""
    surcharge = soil.unit_weight * geometry.embedment
    return lambda depth: soil.small_strain_modulus(depth, surcharge)


def column_table(soil, height, cells_list):
    print(f"\n## Soil column, H = {height:g} m: first natural frequency (Hz)\n")
    print("| cells | uniform G: FE | Vs/(4H) | error | geostatic G0: FE | closed form | error |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    G_mid = float(soil.small_strain_modulus(height / 2))
    rows = []
    for cells in cells_list:
        u = column.uniform_column(G_mid, soil.density, height, cells)
        g = column.geostatic_column(soil, height, cells)
        rows.append((u, g))
        print(f"| {cells} | {u.frequency:.6f} | {u.closed_form:.6f} | {u.relative_error:.1e} | "
              f"{g.frequency:.6f} | {g.closed_form:.6f} | {g.relative_error:.1e} |")
    return rows[-1]


def settlement_table(soil, geometry, pressure):
    print(f"\n## Strip footing, b = {geometry.half_width:g} m, q = {pressure / 1e3:g} kPa: "
          "linear settlement at the centre (mm)\n")
    print("| cells per metre | uniform G | G0 field |")
    print("|---:|---:|---:|")
    G_mid = float(soil.small_strain_modulus(geometry.depth / 2))
    results = {"uniform": [], "G0": []}
    for factor in (1, 2, 4):
        g = geometry.refined(factor)
        u = footing.linear_settlement(g, lambda z: np.full_like(z, G_mid), soil.k_over_g, pressure)
        f = footing.linear_settlement(g, small_strain_modulus(soil, g), soil.k_over_g, pressure)
        results["uniform"].append(u.settlement)
        results["G0"].append(f.settlement)
        print(f"| {g.cells_per_metre:g} | {u.settlement * 1e3:.6f} | {f.settlement * 1e3:.6f} |")
    orders = {k: footing.observed_order(v) for k, v in results.items()}
    print("| observed order | " + " | ".join(f"{orders[k][0]:.2f}" for k in ("uniform", "G0")) +
          " |")
    print("| extrapolated | " + " | ".join(f"{orders[k][1] * 1e3:.6f}"
                                          for k in ("uniform", "G0")) + " |")
    print(f"\nuniform G = G0 at mid-depth, {G_mid / 1e6:.2f} MPa")


def residual_text(residuals):
    return " ".join(f"{r:.1e}" for r in residuals)


def newton_table(histories):
    by = {h.tangent: h for h in histories}
    c, s = by["consistent"], by["secant"]
    print("\n## Newton iterations per load step: |R| / |F_q| (consistent against secant)\n")
    print("| step | q (kPa) | consistent: solves | consistent: residuals | order | "
          "secant: solves | secant: residuals | rate |")
    print("|---:|---:|---:|---|---:|---:|---|---:|")
    for k, (a, b) in enumerate(zip(c.increments, s.increments)):
        orders = incremental.convergence_orders(a.residuals)
        rates = incremental.contraction_rates(b.residuals)
        r = b.residuals
        secant = residual_text(r) if len(r) <= 7 else f"{residual_text(r[:6])} ... {r[-1]:.1e}"
        order = np.median(orders) if orders else float("nan")
        rate = np.median(rates) if rates else float("nan")
        print(f"| {k + 1} | {a.end * c.pressure / 1e3:g} | {a.solves} | "
              f"{residual_text(a.residuals)} | {order:.2f} | {b.solves} | {secant} | {rate:.2f} |")
    for h in histories:
        for a in h.cuts:
            print(f"\n{h.tangent}: increment to q = {a.end * h.pressure / 1e3:g} kPa cut "
                  f"({a.refused_points} points refused; {a.refusal})")
    print("\norder: median of ln(r[k+1]/r[k]) / ln(r[k]/r[k-1]); rate: median r[k+1]/r[k]")


def cut_and_retry(soil, pressure):
    """A surface footing (no surcharge) loaded in one step: the first Newton iterate pulls points
    of the top row beside the footing's edge through p' = 0 and compresses those under it more
    than the midpoint rule solves at their p'; the law refuses them, the increment is cut and
    retried."""
    model = footing.Model(footing.Geometry(cells_per_metre=1.0, embedment=0.0))
    h = incremental.IncrementalFooting(soil, model, pressure, steps=1).run()
    print(f"\n## A surface footing loaded to {pressure / 1e3:g} kPa in one step\n")
    print("| attempt | load factor | solves | outcome |")
    print("|---:|---|---:|---|")
    for k, a in enumerate(h.attempts):
        outcome = ("converged" if a.converged else
                   f"cut: {a.refused_points} points refused, {a.refusal}")
        print(f"| {k + 1} | {a.start:g} -> {a.end:g} | {a.solves} | {outcome} |")
    print(f"\nsettlement {h.settlement[-1] * 1e3:.4f} mm")


def main(argv=None):
    try:
        return run(argv)
    except OSError as ex:  # an --out that cannot be written
        print(f"run.py: {ex}", file=sys.stderr)
        return 2
    except RuntimeError as ex:  # the analysis failed (a load step cut below its minimum)
        print(f"run.py: {ex}", file=sys.stderr)
        return 1


def run(argv):
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("--out", default="fe-dolfinx", help="folder for the pictures")
    parser.add_argument("--pressure", type=positive, default=100e3,
                        help="footing pressure, Pa (default 100e3)")
    parser.add_argument("--steps", type=positive_int, default=4,
                        help="load steps of the incremental analysis (default 4)")
    parser.add_argument("--cells-per-metre", type=positive_int, default=2,
                        help="mesh density of the incremental analysis (default 2; an integer, "
                             "so that the footing's edge is a mesh line)")
    parser.add_argument("--quick", action="store_true",
                        help="a small setting (the tests'): the column on 5 to 20 cells, the "
                             "settlement on a 5 m x 5 m half-domain, the incremental analysis on "
                             "1 cell per metre in 2 steps")
    args = parser.parse_args(argv)
    logging.getLogger().setLevel(logging.WARNING)  # FFCx's JIT messages
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    soil = Soil()
    print(f"soil: {soil}")
    if args.quick:
        args.cells_per_metre, args.steps = 1, 2
    geometry = footing.Geometry(cells_per_metre=args.cells_per_metre)

    uniform, geostatic = column_table(soil, 10.0, (5, 10, 20) if args.quick else (5, 10, 20, 40))
    pictures.column_picture(out / "column.png", uniform, geostatic, 10.0)
    size = 5.0 if args.quick else 10.0
    settlement_table(soil, footing.Geometry(length=size, depth=size, cells_per_metre=2.0), 10e3)

    histories = []
    for tangent in ("consistent", "secant"):
        model = footing.Model(geometry)
        analysis = incremental.IncrementalFooting(soil, model, args.pressure, steps=args.steps,
                                                  tangent=tangent, max_iterations=60)
        histories.append(analysis.run())
        if tangent == "consistent":
            final, final_model = analysis.u, model
    newton_table(histories)
    linear = footing.linear_settlement(geometry, small_strain_modulus(soil, geometry),
                                       soil.k_over_g, args.pressure)
    print(f"\nsettlement at q = {args.pressure / 1e3:g} kPa: law "
          f"{histories[0].settlement[-1] * 1e3:.4f} mm (consistent), "
          f"{histories[1].settlement[-1] * 1e3:.4f} mm (secant); linear G0 "
          f"{linear.settlement * 1e3:.4f} mm")
    pictures.footing_picture(out / "footing.png", final_model, linear.G, final,
                             linear.settlement, histories, args.pressure)
    cut_and_retry(soil, 100e3)
    print(f"\npictures: {out / 'column.png'}, {out / 'footing.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
