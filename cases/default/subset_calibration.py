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


def subset_rows(path, out_path, keep):
    """Copies a CSV keeping '#' comments, the header and the rows whose first cell is kept."""
    lines, header_seen, out = open(path).read().splitlines(True), False, []
    for line in lines:
        if line.startswith("#") or not header_seen:
            header_seen = header_seen or not line.startswith("#")
            out.append(line)
        elif float(line.split(",")[0]) in keep:
            out.append(line)
    write_atomically(out_path, "".join(out))
    return out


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
    os.makedirs(target, exist_ok=True)
    for name in ("closures.csv", "calibration.csv"):
        subset_rows(os.path.join(source, name), os.path.join(target, name), keep)
    runs = subset_rows(os.path.join(source, "runs.csv"), os.path.join(target, "runs.csv"), keep)
    cost = sum(float(r["cost"]) for r in csv.DictReader(runs))
    summary["frequencies"] = keep
    summary["per_frequency"] = [p for p in summary["per_frequency"] if p["frequency"] in keep]
    summary["converged"] = sum(1 for p in summary["per_frequency"] if p["converged"])
    summary["runs"] = {"total": len(runs) - 1}
    summary["wall_seconds"] = {"run_cost": cost}
    summary["files"] = ["closures.csv", "calibration.csv", "runs.csv"]
    summary["subset_of"] = {"folder": source, "command": " ".join(sys.argv)}
    write_atomically(os.path.join(target, "summary.json"), json.dumps(summary, indent=2) + "\n")
    prm = open(os.path.join(source, "parameters.prm")).read()
    listed = ",".join("%g" % n for n in keep)
    prm, count = re.subn(r"(\n  set frequencies\s*=\s*)[^#\n]*?(\s*#)", r"\g<1>" + listed + r"\2", prm, 1)
    if count != 1:
        sys.exit("calibration/frequencies not found in " + source + "/parameters.prm")
    write_atomically(os.path.join(target, "parameters.prm"), prm)
    print(f"{target}: {len(keep)} frequencies, {len(runs) - 1} runs, {cost:.0f} s of run cost")


if __name__ == "__main__":
    main()
