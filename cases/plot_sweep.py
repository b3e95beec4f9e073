#!/usr/bin/python3
"""Plot a `ratchet sweep` result: for each slice of the design space (offset, sections, fill,
size ratio) a heat map of sigma_s over (N, taper angle), points no calibration covers hatched
grey and each angle's optimum and the best design marked; a slice with one angle is drawn as
sigma_s against N. Writes sweep.png beside sweep.csv.
Usage: cases/plot_sweep.py OUTPUT_DIR   (Debian python3 with python3-matplotlib)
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
    path = os.path.join(args.output_dir, "sweep.csv")
    rows = read_rows(path)
    if not rows:
        print(f"{path}: {'missing' if rows is None else 'no rows'}, nothing to plot")
        return 1
    summary = {}
    summary_path = os.path.join(args.output_dir, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    objective = summary.get("objective", "observed")
    key = "sigma_steady" if objective == "steady" else "sigma_observed"
    slices = {}
    for r in rows:
        s = (number(r["offset"]), int(number(r["sections"])), number(r["fill"]),
             number(r["size_ratio"]))
        slices.setdefault(s, []).append(r)
    best = summary.get("best_design", {})
    covered = [number(r[key]) for r in rows if r["covered"] == "1"]
    covered = [v for v in covered if not math.isnan(v)]
    scale = dict(vmin=min(covered), vmax=max(covered)) if covered else {}  # one colour scale
    fig, axes = plt.subplots(1, len(slices), figsize=(5.2 * len(slices), 4.2), squeeze=False)
    for ax, (s, rs) in zip(axes[0], sorted(slices.items())):
        angles = sorted({number(r["taper_angle"]) for r in rs})
        rpm = sorted({number(r["frequency"]) for r in rs})
        value = {(number(r["taper_angle"]), number(r["frequency"])):
                 number(r[key]) if r["covered"] == "1" else math.nan for r in rs}
        title = f"l_o = {s[0]:g}, {s[1]} sections, fill {s[2]:g}, s_r = {s[3]:g}"
        if len(angles) == 1:
            y = [value[(angles[0], n)] for n in rpm]
            ax.plot(rpm, y, "o-", color="C0", label=f"alpha = {angles[0]:g} deg")
            ax.set_ylabel(f"sigma_s ({objective})")
            ax.legend(fontsize=8)
        else:
            def edges(v):  # cell edges half-way between the sampled values
                mid = [(a + b) / 2 for a, b in zip(v, v[1:])]
                first = v[0] - (mid[0] - v[0]) if mid else v[0] - 1
                last = v[-1] + (v[-1] - mid[-1]) if mid else v[-1] + 1
                return [first] + mid + [last]
            grid = [[value.get((a, n), math.nan) for n in rpm] for a in angles]
            ax.set_facecolor("0.85")
            ax.fill_between(edges(rpm), edges(angles)[0], edges(angles)[-1], color="none",
                            hatch="//", edgecolor="0.6", zorder=0)
            mesh = ax.pcolormesh(edges(rpm), edges(angles), grid, cmap="viridis", zorder=1,
                                 shading="flat", **scale)
            fig.colorbar(mesh, ax=ax, label=f"sigma_s ({objective})")
            for a, line in zip(angles, grid):
                finite = [(v, n) for v, n in zip(line, rpm) if not math.isnan(v)]
                if finite:
                    ax.plot(max(finite)[1], a, "w^", markersize=6, zorder=2)
            ax.set_ylabel("taper angle alpha [deg]")
        if best and (best.get("offset"), best.get("sections"), best.get("fill"),
                     best.get("size_ratio")) == s:
            yb = best["taper_angle"] if len(angles) > 1 else best["sigma"]
            ax.plot(best["optimal_frequency"], yb, "r*", markersize=14, zorder=3,
                    label="best design")
        ax.set_xlabel("N [rpm]")
        ax.set_title(title, fontsize=9)
    fig.suptitle("ratchet sweep: the calibrated model's sigma_s (grey hatched: not calibrated; "
                 "triangles: each angle's best N)", fontsize=9)
    fig.tight_layout()
    print(save(fig, os.path.join(args.output_dir, "sweep.png")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
