#!/usr/bin/python3
"""Plot a `ratchet verify` result: sigma_s against N at the observation time, full DEM (each
seed, and the seeds' mean with its standard error) against the calibrated model (nominal, with
the 16-84 % band of the resampled closure tables), both optimal frequencies marked
(verification.png); and sigma_s against cycle at each frequency, DEM against model
(history.png, from history.csv); and the layer thicknesses h_b(y), h_s(y) at the observation
time, DEM against model (profiles.png, from profiles.csv); and the species' separation
y_b^c - y_s^c split between and within the sections against N, DEM against model
(separation.png, where verification.csv has the split). Writes them beside verification.csv.
Usage: cases/plot_verification.py OUTPUT_DIR   (Debian python3 with python3-matplotlib)
Exit code 0 when the figure was written, 1 when there is nothing to plot."""
import argparse
import json
import math
import os
import sys

from plot_support import number, plt, read_rows
import plot_support


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output_dir")
    args = parser.parse_args()
    rows = read_rows(os.path.join(args.output_dir, "verification.csv"))
    if not rows:
        print(f"{args.output_dir}/verification.csv: missing or empty, nothing to plot")
        return 1
    runs = read_rows(os.path.join(args.output_dir, "verification_runs.csv")) or []
    col = {k: [number(r[k]) for r in rows] for k in rows[0]}
    summary = {}
    try:
        with open(os.path.join(args.output_dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        print("summary.json: unreadable, N_opt not marked")
    v = summary.get("verification", {})
    n = col["frequency"]

    fig, ax = plt.subplots(figsize=(6, 4.5))
    if any(math.isfinite(number(r["sigma_s"])) for r in runs):
        ax.plot([number(r["frequency"]) for r in runs], [number(r["sigma_s"]) for r in runs],
                ".", color="0.6", label="DEM, each seed")
    ax.errorbar(n, col["dem_sigma_mean"],
                yerr=[e if math.isfinite(e) else 0 for e in col["dem_sigma_error"]],
                fmt="s-", color="k", capsize=3, label="DEM, mean ± standard error")
    ax.plot(n, col["model_sigma"], "o-", color="C1", label="calibrated model")
    lo, hi = col["model_sigma_p16"], col["model_sigma_p84"]
    if any(math.isfinite(x) for x in lo):
        ax.fill_between(n, lo, hi, color="C1", alpha=0.2, linewidth=0)
    for key, colour in (("optimal_frequency_dem", "k"), ("optimal_frequency_model", "C1")):
        if isinstance(v.get(key), (int, float)):
            ax.axvline(v[key], color=colour, linestyle="--", linewidth=1)
    cycles = v.get("cycles", summary.get("observation_cycles"))
    ax.set_xlabel("shaking frequency N [rpm]")
    ax.set_ylabel(f"σ_s after {cycles:g} cycles" if isinstance(cycles, (int, float))
                  else "σ_s")
    k_n = v.get("normal_stiffness")
    ax.set_title("model vs full DEM" + (f" (k_n = {k_n:g}, {v.get('seeds')} seeds)"
                                         if isinstance(k_n, (int, float)) else ""), fontsize=9)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save(fig, os.path.join(args.output_dir, "verification.png"))

    if "dem_between_sections" in col:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        # A DEM side read at an earlier cycle of a longer reference has no split: model only.
        dem_known = any(math.isfinite(x) for x in col["dem_between_sections"])
        for part, colour in (("between", "C0"), ("within", "C2")):
            dem = col[f"dem_{part}_sections"]
            err = [e if math.isfinite(e) else 0 for e in col[f"dem_{part}_sections_error"]]
            if dem_known:
                ax.errorbar(n, dem, yerr=err, fmt="s-", color=colour, capsize=3,
                            label=f"{part} sections, DEM")
            ax.plot(n, col[f"model_{part}_sections"], "o--", color=colour,
                    label=f"{part} sections, model")
        ax.axhline(0, color="0.7", linewidth=0.8)
        ax.set_xlabel("shaking frequency N [rpm]")
        ax.set_ylabel("y_b^c - y_s^c [d_s]")
        ax.set_title("separation between and within sections"
                     + ("" if dem_known else " (DEM's not known at this cycle)"), fontsize=9)
        ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        save(fig, os.path.join(args.output_dir, "separation.png"))

    history = by_frequency(read_rows(os.path.join(args.output_dir, "history.csv")))
    if history:
        fig, axes = panel_grid(len(history))
        for ax, (f, mine) in zip(axes.flat, history):
            cycle = [number(r["cycle"]) for r in mine]
            dem = [number(r["dem_sigma_mean"]) for r in mine]
            err = [number(r["dem_sigma_error"]) for r in mine]
            ax.plot(cycle, [number(r["model_sigma"]) for r in mine], "-", color="C1",
                    label="model")
            ax.plot(cycle, dem, "-", color="k", label="DEM mean")
            error_band(ax, cycle, dem, err, "0.5", 0.3)
            ax.set_title(f"N = {f:g} rpm", fontsize=8)
        finish_grid(fig, axes, len(history), "cycle", "σ_s", 7,
                    os.path.join(args.output_dir, "history.png"))

    profiles = by_frequency(read_rows(os.path.join(args.output_dir, "profiles.csv")))
    if profiles:
        fig, axes = panel_grid(len(profiles))
        for ax, (f, mine) in zip(axes.flat, profiles):
            y = [number(r["y"]) for r in mine]
            for layer, colour, name in (("big", "C0", "h_b"), ("small", "C3", "h_s")):
                ax.plot(y, [number(r[f"model_h_{layer}"]) for r in mine], "-", color=colour,
                        label=f"{name} model")
                dem = [number(r[f"dem_h_{layer}"]) for r in mine]
                err = [number(r[f"dem_h_{layer}_error"]) for r in mine]
                if any(math.isfinite(x) for x in dem):
                    ax.plot(y, dem, "--", color=colour, label=f"{name} DEM")
                    error_band(ax, y, dem, err, colour, 0.2)
            ax.set_title(f"N = {f:g} rpm", fontsize=8)
        finish_grid(fig, axes, len(profiles), "y [d_s]", "h [d_s]", 6,
                    os.path.join(args.output_dir, "profiles.png"))
    return 0


def by_frequency(rows):
    """[(N, the rows at N)] in increasing N, the rows in file order (none: [])."""
    rows = rows or []
    return [(f, [r for r in rows if number(r["frequency"]) == f])
            for f in sorted({number(r["frequency"]) for r in rows})]


def error_band(ax, x, values, errors, colour, alpha):
    """values +- errors shaded, where an error is known."""
    if any(math.isfinite(e) for e in errors):
        lo = [d - e if math.isfinite(e) else d for d, e in zip(values, errors)]
        hi = [d + e if math.isfinite(e) else d for d, e in zip(values, errors)]
        ax.fill_between(x, lo, hi, color=colour, alpha=alpha, linewidth=0)


def panel_grid(count):
    """One small panel per frequency, three to a row, shared axes."""
    columns = min(3, count)
    rows_n = (count + columns - 1) // columns
    return plt.subplots(rows_n, columns, figsize=(3.2 * columns, 2.4 * rows_n), sharex=True,
                        sharey=True, squeeze=False)


def finish_grid(fig, axes, count, xlabel, ylabel, legend_size, out):
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel(xlabel)
    for ax in axes[:, 0]:
        ax.set_ylabel(ylabel)
    axes.flat[0].legend(fontsize=legend_size)
    fig.tight_layout()
    save(fig, out)


def save(fig, out):
    print(f"wrote {plot_support.save(fig, out)}")


if __name__ == "__main__":
    sys.exit(main())
