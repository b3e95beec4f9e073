#!/usr/bin/python3
"""Plot a `ratchet predict` result in the style of the paper's Figs. 9-11: sigma_s against N at
steady state and at the observation time, each with the 16-84 % band of the resampled closure
tables, the optimal frequency marked, and kappa against N below. Writes prediction.png beside
prediction.csv.
Usage: cases/plot_prediction.py OUTPUT_DIR   (Debian python3 with python3-matplotlib)
Exit code 0 when the figure was written, 1 when there is nothing to plot."""
import argparse
import json
import math
import os
import sys

from plot_support import number, plt, read_rows, save


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    args = parser.parse_args()
    path = os.path.join(args.output_dir, "prediction.csv")
    rows = read_rows(path)
    if rows is None:
        print(f"{path}: missing, nothing to plot")
        return 1
    if not rows:
        print(f"{path}: no rows, nothing to plot")
        return 1
    col = {k: [number(r[k]) for r in rows] for k in rows[0]}
    summary = {}
    try:
        with open(os.path.join(args.output_dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        print("summary.json: unreadable, N_opt not marked")
    cycles = summary.get("observation_cycles", "t_obs")
    n = col["frequency"]

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6, 6.5), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
    for key, label, colour in (("sigma_steady", "steady state", "C0"),
                               ("sigma_observed", f"after {cycles:g} cycles"
                                if isinstance(cycles, (int, float)) else "observed", "C1")):
        top.plot(n, col[key], "o-", color=colour, label=label)
        lo, hi = col[key + "_p16"], col[key + "_p84"]
        if any(math.isfinite(v) for v in lo):
            top.fill_between(n, lo, hi, color=colour, alpha=0.2, linewidth=0)
        best = summary.get("optimal_frequency_" + key.split("_")[1], {})
        if isinstance(best.get("nominal"), (int, float)):
            sd = best.get("resampled_sd")
            text = f"N_opt = {best['nominal']:.1f}" + (f" ± {sd:.1f}" if sd else "") + " rpm"
            top.axvline(best["nominal"], color=colour, linestyle="--", linewidth=1)
            # steady at the foot of the line, observed at its head: both may be one N
            steady = key == "sigma_steady"
            top.annotate(text, (best["nominal"], 0.02 if steady else 0.98),
                         xycoords=("data", "axes fraction"), color=colour, rotation=90,
                         ha="right", va="bottom" if steady else "top", fontsize=8)
    top.set_ylabel("bulk segregation index σ_s")
    top.legend(loc="best", fontsize=8)
    top.set_title("calibrated continuum model (band: 16-84 % of resampled closures)",
                  fontsize=9)
    bottom.plot(n, col["kappa"], "s-", color="C2")
    bottom.set_ylabel("κ = ρ A ω² / P′")
    bottom.set_xlabel("shaking frequency N [rpm]")
    fig.tight_layout()
    out = os.path.join(args.output_dir, "prediction.png")
    print(f"wrote {save(fig, out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
