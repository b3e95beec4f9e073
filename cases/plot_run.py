#!/usr/bin/python3
"""Plot a `ratchet dem` run: segregation measures against cycles, with their window means from
summary.json, and the interfacial pressure profile when present, into PNG files beside the
run's output. Whatever is missing or undefined (a file, a column, a null window mean, a run of
one row) is skipped with a line saying so; the rest is plotted.
Usage: cases/plot_run.py OUTPUT_DIR   (Debian python3 with python3-matplotlib)
Exit code 0 if at least one figure was written, 1 if there was nothing to plot."""
import argparse
import csv
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    """A cell as a float; NaN for an empty, null or unreadable cell."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path, skipped):
    """Columns of a CSV with a header line, or None (and a note in `skipped`)."""
    name = os.path.basename(path)
    if not os.path.exists(path):
        skipped.append(name + ": missing")
        return None
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if not reader.fieldnames:
            skipped.append(name + ": empty")
            return None
        rows = list(reader)
    if not rows:
        skipped.append(name + ": a header and no rows")
        return None
    return {k: [number(r.get(k)) for r in rows] for k in reader.fieldnames}


def read_window(out, skipped):
    """(from_cycle, to_cycle, window means) from summary.json, or None."""
    path = os.path.join(out, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
        window = summary["window"]
        return window["from_cycle"], window["to_cycle"], summary.get("window_mean") or {}
    except (OSError, ValueError, KeyError, TypeError) as e:
        skipped.append("window means: summary.json unreadable or incomplete (%s)" % e)
        return None


def defined(values):
    return any(not math.isnan(v) for v in values)


def plot_series(ax, ts, x, key, label, skipped):
    """One column against cycles; False if it is missing or has no defined value."""
    if key not in ts:
        skipped.append("time_series.csv: no column " + key)
        return False
    if not defined(ts[key]):
        skipped.append("time_series.csv: " + key + " has no defined value")
        return False
    # A marker shows a run of one row (a line needs two points).
    ax.plot(x, ts[key], marker="o" if len(x) < 20 else None, ms=3, label=label)
    return True


def draw_window_mean(ax, window, key, skipped):
    if window is None:
        return
    start, end, means = window
    mean = means.get(key)
    if mean is None:  # null: no finite value in the window
        skipped.append("summary.json: window mean of %s is %s" %
                       (key, "null" if key in means else "absent"))
        return
    ax.hlines(mean, start, end, colors="k", linestyles="--", lw=1,
              label="window mean %.4g" % mean)


def plot_segregation(out, ts, window, skipped):
    if "cycle" not in ts:
        skipped.append("time_series.csv: no column cycle: segregation.png not written")
        return False
    x = ts["cycle"]
    panels = [("sigma_s", "bulk segregation index $\\sigma_s$"), ("R_s", "$R_s$ [%]"),
              ("wall_push_small", "wall push [g]")]
    fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
    for ax, (key, label) in zip(axes, panels):
        if plot_series(ax, ts, x, key, key, skipped):
            draw_window_mean(ax, window, key, skipped)
        if key == "wall_push_small":
            plot_series(ax, ts, x, "wall_push_big", "wall_push_big", skipped)
        if ax.lines or ax.collections:
            ax.legend(fontsize=8)
        ax.set_xlabel("cycle")
        ax.set_ylabel(label)
    shifts = [k for k in ts if k.startswith("ybar_s_")]
    if not shifts:
        skipped.append("time_series.csv: no ybar_s_<psi> columns")
    for k in shifts:
        plot_series(axes[3], ts, x, k, "$\\psi$ = " + k[len("ybar_s_"):] + " %", skipped)
    if axes[3].lines:
        axes[3].legend(fontsize=8)
    axes[3].set_xlabel("cycle")
    axes[3].set_ylabel("scaled axial shift $\\bar y_s$")
    if not any(ax.lines for ax in axes):
        plt.close(fig)
        skipped.append("segregation.png: none of its columns has a value")
        return False
    fig.tight_layout()
    fig.savefig(os.path.join(out, "segregation.png"), dpi=120)
    plt.close(fig)
    return True


def plot_pressure(out, skipped):
    path = os.path.join(out, "pressure_profile.csv")
    if not os.path.exists(path):
        skipped.append("pressure_profile.csv: missing (diagnostics/pressure off)")
        return False
    p = read_csv(path, skipped)
    if p is None:
        return False
    missing = [k for k in ("y", "pressure") if k not in p]
    if missing:
        skipped.append("pressure_profile.csv: no column " + ", ".join(missing))
        return False
    if not defined(p["pressure"]):
        skipped.append("pressure_profile.csv: no defined pressure")
        return False
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.plot(p["y"], p["pressure"], "o-", ms=3)
    ax.set_xlabel("y [$d_s$]")
    ax.set_ylabel("interfacial pressure $P_t$")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_profile.png"), dpi=120)
    plt.close(fig)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output_dir")
    out = ap.parse_args().output_dir
    skipped, written = [], []
    ts = read_csv(os.path.join(out, "time_series.csv"), skipped)
    if ts is not None and plot_segregation(out, ts, read_window(out, skipped), skipped):
        written.append("segregation.png")
    if plot_pressure(out, skipped):
        written.append("pressure_profile.png")
    for s in skipped:
        print("skipped:", s)
    if not written:
        print("nothing to plot in", out)
        return 1
    print("written to %s: %s" % (out, ", ".join(written)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
