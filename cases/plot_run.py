#!/usr/bin/python3
"""Plot a `ratchet dem` run: segregation measures against cycles (and the interfacial pressure
profile when present) into PNG files beside the run's output.
Usage: cases/plot_run.py OUTPUT_DIR   (Debian python3 with python3-matplotlib)"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows] for k in rows[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("output_dir")
    out = ap.parse_args().output_dir
    ts = read_csv(os.path.join(out, "time_series.csv"))
    panels = [("sigma_s", "bulk segregation index $\\sigma_s$"), ("R_s", "$R_s$ [%]"),
              ("wall_push_small", "wall push [g]")]
    shifts = [k for k in ts if k.startswith("ybar_s_")]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
    for ax, (key, label) in zip(axes, panels):
        if key in ts:
            ax.plot(ts["cycle"], ts[key], label=key)
            if key == "wall_push_small":
                ax.plot(ts["cycle"], ts["wall_push_big"], label="wall_push_big")
                ax.legend()
        ax.set_xlabel("cycle")
        ax.set_ylabel(label)
    for k in shifts:
        axes[3].plot(ts["cycle"], ts[k], label="$\\psi$ = " + k[len("ybar_s_"):] + " %")
    axes[3].set_xlabel("cycle")
    axes[3].set_ylabel("scaled axial shift $\\bar y_s$")
    if shifts:
        axes[3].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "segregation.png"), dpi=120)
    profile = os.path.join(out, "pressure_profile.csv")
    if os.path.exists(profile):
        p = read_csv(profile)
        fig, ax = plt.subplots(figsize=(7, 3.6))
        ax.plot(p["y"], p["pressure"], "o-", ms=3)
        ax.set_xlabel("y [$d_s$]")
        ax.set_ylabel("interfacial pressure $P_t$")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "pressure_profile.png"), dpi=120)
    print("plots written to", out)


if __name__ == "__main__":
    main()
