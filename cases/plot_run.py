#!/usr/bin/python3
"""Plot a `ratchet dem` run: segregation measures against cycles with their window means from
summary.json (segregation.png), P' and kappa against cycles (pressure_series.png), the
layerwise index sigma_s^l against cycles (layerwise.png), and the interfacial pressure profile
with the section means and boundaries, the paper's Fig. 12 (pressure_profile.png), into PNG
files beside the run's output. With --sweep and several run folders (one frequency each, as
cases/paper/sweep.sh makes): sigma_s, kappa and ybar_s(psi) against N from their window means,
the paper's Figs. 9-11 (sweep.png in the first folder's parent, or --output). Whatever is
missing or undefined (a file, a column, a null window mean, a run of one row) is skipped with a
line saying so; the rest is plotted.
Usage: cases/plot_run.py OUTPUT_DIR
       cases/plot_run.py --sweep RUN_DIR... [--output FILE.png]
(Debian python3 with python3-matplotlib.) Exit code 0 if at least one figure was written, 1 if
there was nothing to plot."""
import argparse
import csv
import json
import math
import os

from plot_support import number, plt, save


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
    save(fig, os.path.join(out, "segregation.png"))
    return True


def plot_columns(out, ts, window, keys, labels, name, skipped):
    """Columns against cycles, one panel each, with their window means; False if none has a
    value."""
    if ts is None or "cycle" not in ts:
        return False
    present = [(k, l) for k, l in zip(keys, labels) if k in ts and defined(ts[k])]
    for k in keys:
        if k not in ts:
            skipped.append("time_series.csv: no column %s (%s not complete)" % (k, name))
    if not present:
        skipped.append(name + ": none of its columns has a value")
        return False
    fig, axes = plt.subplots(1, len(present), figsize=(5 * len(present), 3.6), squeeze=False)
    for ax, (key, label) in zip(axes[0], present):
        plot_series(ax, ts, ts["cycle"], key, key, skipped)
        if key == "kappa" and window is not None:
            # kappa's window mean is that of the scaled gradient, inverted (a mean of the
            # inverse diverges where P' crosses 0).
            scaled = window[2].get("scaled_pressure_gradient")
            if scaled:
                ax.hlines(1 / scaled, window[0], window[1], colors="k", linestyles="--", lw=1,
                          label="1 / window mean of P$'$/$\\rho A \\omega^2$: %.4g" % (1 / scaled))
        else:
            draw_window_mean(ax, window, key, skipped)
        if key == "kappa":
            # kappa diverges where P' crosses 0: the axis shows the bulk of the values.
            v = sorted(x for x in ts[key] if not math.isnan(x))
            lo, hi = v[int(0.1 * (len(v) - 1))], v[int(0.9 * (len(v) - 1))]
            if hi > lo:
                ax.set_ylim(lo - (hi - lo), hi + (hi - lo))
        ax.legend(fontsize=8)
        ax.set_xlabel("cycle")
        ax.set_ylabel(label)
    fig.tight_layout()
    save(fig, os.path.join(out, name))
    return True


def plot_layerwise(out, ts, skipped):
    """sigma_s^l of every layer k <= z < k+1 against cycles."""
    if ts is None or "cycle" not in ts:
        return False
    layers = sorted((k for k in ts if k.startswith("sigma_layer_")),
                    key=lambda k: int(k[len("sigma_layer_"):]))
    layers = [k for k in layers if defined(ts[k])]
    if not layers:
        skipped.append("layerwise.png: no sigma_layer_<k> column with a value "
                       "(diagnostics/layerwise off)")
        return False
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for k in layers:
        ax.plot(ts["cycle"], ts[k], label="z in [%s, %d)" % (k[len("sigma_layer_"):],
                                                           int(k[len("sigma_layer_"):]) + 1))
    ax.set_xlabel("cycle")
    ax.set_ylabel("layerwise index $\\sigma_s^l$")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    save(fig, os.path.join(out, "layerwise.png"))
    return True


def plot_pressure(out, skipped, ts=None, window=None):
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
    ax.plot(p["y"], p["pressure"], "o-", ms=3, label="$P_t$ (window mean per bin)")
    # The sections: equal lengths over the bins' span; their means over the averaging window.
    sections = sorted(k for k in (ts or {}) if k.startswith("pressure_section_"))
    y = p["y"]
    if sections and len(y) > 1:
        length = y[-1] + 0.5 * (y[1] - y[0])
        ls = length / len(sections)
        start, end = (window[0], window[1]) if window else (-math.inf, math.inf)
        for i, k in enumerate(sections):
            values = [v for c, v in zip(ts["cycle"], ts[k])
                      if start - 1e-9 <= c <= end + 1e-9 and not math.isnan(v)]
            if values:
                ax.hlines(sum(values) / len(values), i * ls, (i + 1) * ls, colors="C3",
                          label="section means" if i == 0 else None)
        for i in range(len(sections) + 1):
            ax.axvline(i * ls, color="0.6", lw=0.8, ls=":")
    else:
        skipped.append("pressure_profile.png: no pressure_section_<k> columns: no section means")
    ax.legend(fontsize=8)
    ax.set_xlabel("y [$d_s$]")
    ax.set_ylabel("interfacial pressure $P_t$")
    fig.tight_layout()
    save(fig, os.path.join(out, "pressure_profile.png"))
    return True


def plot_sweep(dirs, target, skipped):
    """sigma_s, kappa = 1 / scaled P' and ybar_s(psi) against N from each run's window means."""
    points = []
    for d in dirs:
        try:
            with open(os.path.join(d, "summary.json")) as f:
                summary = json.load(f)
            points.append((float(summary["frequency_rpm"]), summary.get("window_mean") or {}))
        except (OSError, ValueError, KeyError, TypeError) as e:
            skipped.append("%s: summary.json unreadable or incomplete (%s)" % (d, e))
    if not points:
        skipped.append("sweep.png: no run with a summary")
        return False
    points.sort(key=lambda p: p[0])
    n = [p[0] for p in points]

    def column(key):
        return [number(p[1].get(key)) for p in points]

    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8))
    axes[0].plot(n, column("sigma_s"), "o-")
    axes[0].set_ylabel("bulk segregation index $\\sigma_s$")
    scaled = column("scaled_pressure_gradient")
    axes[1].plot(n, [1 / v if v and not math.isnan(v) else math.nan for v in scaled], "s-")
    axes[1].set_ylabel("$\\kappa$ = 1 / (P$'$ / $\\rho A \\omega^2$)")
    shifts = sorted({k for p in points for k in p[1] if k.startswith("ybar_s_")},
                    key=lambda k: float(k[len("ybar_s_"):]))
    for k in shifts:
        axes[2].plot(n, column(k), "o-", label="$\\psi$ = " + k[len("ybar_s_"):] + " %")
    if shifts:
        axes[2].legend(fontsize=8)
    axes[2].set_ylabel("scaled axial shift $\\bar y_s$")
    for ax in axes:
        ax.set_xlabel("shaking frequency N [rpm]")
    if not any(defined(line.get_ydata()) for ax in axes for line in ax.lines):
        plt.close(fig)
        skipped.append("sweep.png: no window mean has a value")
        return False
    fig.tight_layout()
    save(fig, target)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("output_dir", nargs="+")
    ap.add_argument("--sweep", action="store_true",
                    help="the folders are one run each of a frequency sweep")
    ap.add_argument("--output", help="sweep figure (default: sweep.png beside the folders)")
    args = ap.parse_args()
    skipped, written = [], []
    if args.sweep:
        target = args.output or os.path.join(
            os.path.dirname(os.path.abspath(args.output_dir[0])), "sweep.png")
        if plot_sweep(args.output_dir, target, skipped):
            written.append(target)
        for s in skipped:
            print("skipped:", s)
        if not written:
            print("nothing to plot")
            return 1
        print("written:", ", ".join(written))
        return 0
    if len(args.output_dir) > 1:
        ap.error("several folders need --sweep")
    out = args.output_dir[0]
    ts = read_csv(os.path.join(out, "time_series.csv"), skipped)
    window = read_window(out, skipped) if ts is not None else None
    if ts is not None and plot_segregation(out, ts, window, skipped):
        written.append("segregation.png")
    if plot_columns(out, ts, window, ["pressure_gradient", "kappa"],
                    ["pressure gradient P$'$", "$\\kappa$ = $\\rho A \\omega^2$ / P$'$"],
                    "pressure_series.png", skipped):
        written.append("pressure_series.png")
    if plot_layerwise(out, ts, skipped):
        written.append("layerwise.png")
    if plot_pressure(out, skipped, ts, window):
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
