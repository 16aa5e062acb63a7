"""The README's main job from Python: calibrate the model (A, alpha, n, eta with 95 % intervals,
the layout of the paper's Table 2) on examples/data/dem-spherical.csv and draw the fit with
matplotlib, the two panels of gapstiff-calibrate --plot: (a) measured against predicted G,
(b) G normalised to the reference matrix void ratio against phi_a per stress level, with the
fitted curves of Eq. (12) + Eq. (17) inside their 95 % confidence bands.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/main_job.py [DATA.csv] [OUT.png]
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import gapstiff  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent


def main():
    data = sys.argv[1] if len(sys.argv) > 1 else str(HERE.parent / "data" / "dem-spherical.csv")
    out = sys.argv[2] if len(sys.argv) > 2 else "main-job-fit.png"
    fit = gapstiff.calibrate(data)
    print(fit.report)

    d = fit.picture_data()
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.6))
    lo, hi = (x / 1e6 for x in d["range_Pa"])
    a.plot([lo, hi], [lo, hi], color="0.5", lw=1, label="1:1")
    for level, sigma3 in enumerate(d["levels_Pa"]):
        rows = d["level"] == level
        color = colors[level % len(colors)]
        label = f"sigma3 = {sigma3 / 1e3:g} kPa"
        a.scatter(d["G_model_Pa"][rows] / 1e6, d["G_Pa"][rows] / 1e6, color=color, s=18,
                  label=label)
        b.scatter(d["x"][rows], d["G_normalised_Pa"][rows] / 1e6, color=color, s=18, label=label)
        curve = d["curves"][level]
        b.plot(curve["x"], curve["G_Pa"] / 1e6, color=color, lw=1.2)
        b.fill_between(curve["x"], curve["G_lower_Pa"] / 1e6, curve["G_upper_Pa"] / 1e6,
                       color=color, alpha=0.2, lw=0)
    a.set(xlabel="G predicted (MPa)", ylabel="G measured (MPa)", xlim=(lo, hi), ylim=(lo, hi),
          title="(a) measured against predicted")
    against = "phi_a" if d["against"] == "phi_a" else "e_m"
    b.set(xlabel=against, ylabel=f"G at e_m = {d['e_ref']:.3g} (MPa)",
          title="(b) G against " + against + " per stress level")
    a.legend(fontsize=8)
    b.legend(fontsize=8)
    e = fit.estimates
    fig.suptitle(f"{pathlib.Path(fit.source).name}: A = {e['A']:.4g}, alpha = {e['alpha']:.4g}, "
                 f"n = {e['n']:.4g}, eta = {e['eta']:.4g}")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("picture:", out)


if __name__ == "__main__":
    main()
