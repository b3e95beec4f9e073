#!/usr/bin/python3
"""A calibration folder at fewer of its frequencies: what `ratchet calibrate` writes for
`calibration/frequencies` = those from the same run cache, without the cache.

Each frequency's runs and fit are its own (the runs' cache keys hold the frequency, the fit
pools nothing across N), and DEM runs are bit-reproducible on one machine, so the rows of
closures.csv, calibration.csv and runs.csv at a frequency do not depend on which other
frequencies were calibrated. (Check, 2026-12-17: `ratchet calibrate
cases/default/calibration-alpha45/parameters.prm --set calibration/frequencies=100,120` on
that calibration's cache gives its rows at 100 and 120 rpm byte for byte.) The run cost in
summary.json is the sum of the kept runs' recorded costs. calibration.h5 is not written.

    cases/default/subset_calibration.py SOURCE_FOLDER OUTPUT_FOLDER 80,90,100,110,120,130
"""
import csv
import json
import os
import re
import sys


def subset_rows(path, keep):
    """The lines of a CSV: '#' comments, the header and the rows whose first cell is kept
    (blank lines dropped); and the header with those rows alone, for csv.DictReader."""
    out, data = [], []
    for line in open(path).read().splitlines(True):
        if not line.strip():
            continue
        if line.startswith("#"):
            out.append(line)
        elif not data:  # the header
            out.append(line)
            data.append(line)
        elif float(line.split(",")[0]) in keep:
            out.append(line)
            data.append(line)
    return out, data


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    source, target = sys.argv[1], sys.argv[2]
    keep = sorted(float(x) for x in sys.argv[3].split(","))
    summary = json.load(open(os.path.join(source, "summary.json")))
    missing = [n for n in keep if n not in summary["frequencies"]]
    if missing:
        sys.exit(f"frequencies {missing} are not in {source} (it has {summary['frequencies']})")
    if os.path.abspath(source) == os.path.abspath(target):
        sys.exit("the output folder must not be the source")
    # Everything is made before anything is written: a failure leaves no half folder.
    prm = open(os.path.join(source, "parameters.prm")).read()
    listed = ",".join("%g" % n for n in keep)
    setting = re.compile(r"(?m)^(\s*set frequencies\s*=[ \t]*)[^#\n]*?([ \t]*(#.*)?)$")
    start = prm.find("subsection calibration")
    match = setting.search(prm, start) if start >= 0 else None
    if not match:
        sys.exit("calibration/frequencies not found in " + source + "/parameters.prm")
    prm = prm[: match.start()] + match.group(1) + listed + match.group(2) + prm[match.end():]
    files = {}
    for name in ("closures.csv", "calibration.csv"):
        files[name] = "".join(subset_rows(os.path.join(source, name), keep)[0])
    runs, runs_data = subset_rows(os.path.join(source, "runs.csv"), keep)
    files["runs.csv"] = "".join(runs)
    kept_runs = list(csv.DictReader(runs_data))
    cost = sum(float(r["cost"]) for r in kept_runs)
    summary["frequencies"] = keep
    summary["per_frequency"] = [p for p in summary["per_frequency"] if p["frequency"] in keep]
    summary["converged"] = sum(1 for p in summary["per_frequency"] if p["converged"])
    # Warnings that name a frequency ("... at 125 rpm ...") only where it is kept.
    def kept_warning(w):
        at = re.search(r" at ([0-9.]+) rpm", w)
        return not at or float(at.group(1)) in keep
    summary["warnings"] = [w for w in summary.get("warnings", []) if kept_warning(w)]
    # Fluidised from: the first kept frequency at or above the full table's threshold.
    for layer, n in dict(summary.get("fluidised_from_rpm", {})).items():
        if isinstance(n, (int, float)):
            above = [k for k in keep if k >= n]
            summary["fluidised_from_rpm"][layer] = above[0] if above else None
    summary["runs"] = {"total": len(kept_runs)}
    summary["wall_seconds"] = {"run_cost": cost}
    summary["files"] = ["closures.csv", "calibration.csv", "runs.csv"]
    summary["subset_of"] = {"folder": source, "command": " ".join(sys.argv)}
    files["summary.json"] = json.dumps(summary, indent=2) + "\n"
    files["parameters.prm"] = prm
    os.makedirs(target, exist_ok=True)
    for name, text in files.items():
        write_atomically(os.path.join(target, name), text)
    print(f"{target}: {len(keep)} frequencies, {len(kept_runs)} runs, {cost:.0f} s of run cost")


if __name__ == "__main__":
    main()
