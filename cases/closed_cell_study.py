#!/usr/bin/python3
"""The closed one-section cell: DEM against the calibrated model, with the pile's head weighted
by one K or by each layer's own K_l (model/earth pressure).

DEM: the default scene cut to one section (250 + 91 grains, the calibration cell's fill) with
its end walls, the calibration's contact setting (k_n = 1e5), started from the layered state
(small under big) as the calibration cell is, `--seeds` runs per frequency (`ratchet dem`,
reused when its summary.json says completed). sigma_s is averaged over the last `--average`
cycles up to `--cycles` (a longer run is cut there): the mean over the seeds, the standard
deviation of all samples and the spread of the seeds' means.
Model: `ratchet continuum` on the same cell from flat layers, to the same cycle, with the
calibration's closures.csv and, for each exponent p of `--exponents`, per-layer K
K_l' = K (K_l / K)^p (K, K_b, K_s: calibration.csv's earth_pressure, earth_pressure_big,
earth_pressure_small): p = 0 is the common K, p = 1 the measured K_l.
Writes OUT/closed_cell.csv (one row per frequency) and closed_cell.png, and prints
rms(model - DEM) per p.
Usage: cases/closed_cell_study.py [--out DIR] [--frequencies 80,...] [--cycles 60] [--jobs 2]
(from the repository root, after building; Debian python3 with python3-matplotlib)."""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import statistics
import subprocess
import sys

CELL = ["grains/small count=250", "grains/big count=91", "channel/sections=1"]


def completed(run_dir):
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            return json.load(f).get("status") == "completed"
    except (OSError, ValueError):
        return False


def run_dem(args, rpm, seed):
    out = os.path.join(args.out, f"dem-{rpm:g}" + (f"-seed{seed}" if seed != 1 else ""))
    if completed(out):
        return out
    sets = CELL + [f"shaking/frequency={rpm:g}", "contact/normal stiffness=100000",
                   "initial state/source=layered", f"run/cycles={args.cycles:g}",
                   "integration/threads=1", "output/snapshots=false",
                   "run/checkpoint interval=10", f"initial state/seed={seed}"]
    cmd = [args.ratchet, "dem", args.case, "--output-dir", out, "--force", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    with open(out + ".log", "w") as log:
        subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, check=True)
    return out


def dem_sigma(run_dir, cycles, last_cycles):
    """sigma_s over cycles [cycles - last_cycles, cycles] (a longer run is cut there)."""
    with open(os.path.join(run_dir, "time_series.csv")) as f:
        rows = list(csv.DictReader(f))
    if float(rows[-1]["cycle"]) < cycles - 1e-3:
        raise SystemExit(f"{run_dir}: ends at cycle {rows[-1]['cycle']}, before {cycles:g}")
    values = [float(r["sigma_s"]) for r in rows
              if cycles - last_cycles - 1e-3 <= float(r["cycle"]) <= cycles + 1e-3]
    with open(os.path.join(run_dir, "summary.json")) as f:
        omega = json.load(f)["omega"]
    return values, 2 * math.pi / omega


def table_with_layer_k(args, p):
    """closures.csv with earth_pressure_big/small = K (K_l/K)^p from calibration.csv (replacing
    those columns where the table has them)."""
    cal = {}
    with open(os.path.join(args.calibration, "calibration.csv")) as f:
        for r in csv.DictReader(f):
            cal[float(r["frequency"])] = r
    with open(os.path.join(args.calibration, "closures.csv")) as f:
        lines = f.read().splitlines()
    out = [l for l in lines if l.startswith("#")]
    rows = [l.split(",") for l in lines if not l.startswith("#")]
    header = [c for c in rows[0] if c not in ("earth_pressure_big", "earth_pressure_small")]
    keep = [k for k, c in enumerate(rows[0]) if c in header]
    out.append(f"# earth_pressure_big, earth_pressure_small: K (K_l/K)^{p:g} from calibration.csv")
    out.append(",".join(header + ["earth_pressure_big", "earth_pressure_small"]))
    for cells in rows[1:]:
        c = cal[float(cells[0])]
        k = float(c["earth_pressure"])
        layer = [k * (float(c[f"earth_pressure_{l}"]) / k) ** p for l in ("big", "small")]
        out.append(",".join([cells[i] for i in keep] + [f"{v:.9g}" for v in layer]))
    path = os.path.join(args.out, f"closures_p{p:g}.csv")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(path + ".tmp", path)
    return path


def model_sigma(args, table, rpm, end_time, tag):
    out = os.path.join(args.out, f"model-{tag}-{rpm:g}")
    sets = CELL + ["closures/source=table", f"closures/table file={os.path.abspath(table)}",
                   f"shaking/frequency={rpm:g}", f"time/end time={end_time:.9g}",
                   "model/earth pressure=per layer", "model/geometry=homogenised",
                   "output/fields=false"]  # the study's numbers (docs/coupling.md) are homogenised
    cmd = [args.ratchet, "continuum", "--output-dir", out, "--force"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)["segregation_index"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="run-closed-cell")
    parser.add_argument("--case", default="cases/default/default.prm")
    parser.add_argument("--calibration", default="cases/default/calibration")
    parser.add_argument("--ratchet", default="build/ratchet")
    parser.add_argument("--frequencies", default="80,85,90,95,100,105,110,115,120,125,130")
    parser.add_argument("--cycles", type=float, default=60)
    parser.add_argument("--average", type=float, default=20, help="cycles averaged at the end")
    parser.add_argument("--exponents", default="0,0.25,0.5,0.75,1")
    parser.add_argument("--seeds", default="1", help="DEM runs per frequency (initial state/seed)")
    parser.add_argument("--jobs", type=int, default=2, help="DEM runs at a time (1 thread each)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rpms = [float(x) for x in args.frequencies.split(",")]
    exponents = [float(x) for x in args.exponents.split(",")]
    seeds = [int(x) for x in args.seeds.split(",")]
    runs = [(n, s) for n in rpms for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        dirs = dict(zip(runs, pool.map(lambda run: run_dem(args, *run), runs)))
    tables = {p: table_with_layer_k(args, p) for p in exponents}
    rows = []
    for rpm in rpms:
        samples = [dem_sigma(dirs[(rpm, s)], args.cycles, args.average) for s in seeds]
        period = samples[0][1]
        means = [statistics.mean(v) for v, _ in samples]
        pooled = [x for v, _ in samples for x in v]
        row = {"frequency": rpm, "seeds": len(seeds), "dem_sigma_mean": statistics.mean(means),
               "dem_sigma_sd": statistics.stdev(pooled),
               "dem_seed_spread": max(means) - min(means)}
        for p in exponents:
            row[f"model_sigma_p{p:g}"] = model_sigma(args, tables[p], rpm, args.cycles * period,
                                                     f"p{p:g}")
        rows.append(row)
    path = os.path.join(args.out, "closed_cell.csv")
    with open(path + ".tmp", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: f"{v:.6g}" for k, v in r.items()})
    os.replace(path + ".tmp", path)
    print("N [rpm]  DEM (mean +- sd)  " + "  ".join(f"p={p:g}" for p in exponents))
    for r in rows:
        print(f"{r['frequency']:5g}  {r['dem_sigma_mean']:.3f} +- {r['dem_sigma_sd']:.3f}  " +
              "  ".join(f"{r[f'model_sigma_p{p:g}']:.3f}" for p in exponents))
    for p in exponents:
        rms = math.sqrt(statistics.mean((r[f"model_sigma_p{p:g}"] - r["dem_sigma_mean"]) ** 2
                                        for r in rows))
        print(f"p = {p:g}: rms(model - DEM) = {rms:.3f}")
    print(f"written: {path}")
    plot(rows, exponents, args)
    return 0


def plot(rows, exponents, args):
    """sigma_s against N: DEM (mean +- sd) and the model for each p (closed_cell.png)."""
    from plot_support import plt, save
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    n = [r["frequency"] for r in rows]
    ax.errorbar(n, [r["dem_sigma_mean"] for r in rows], yerr=[r["dem_sigma_sd"] for r in rows],
                fmt="ko", capsize=3, label="DEM (mean over seeds, sd of the samples)")
    for p in exponents:
        ax.plot(n, [r[f"model_sigma_p{p:g}"] for r in rows], "-o", markersize=3,
                label=f"model, K_l = K (K_l/K)^{p:g}" + (" (common K)" if p == 0 else ""))
    ax.set_xlabel("N [rpm]")
    ax.set_ylabel(f"sigma_s at {args.cycles:g} cycles")
    ax.set_title("Closed one-section cell from the layered start")
    ax.legend(fontsize=7)
    fig.tight_layout()
    print("plot:", save(fig, os.path.join(args.out, "closed_cell.png")))


if __name__ == "__main__":
    sys.exit(main())
