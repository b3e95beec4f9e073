#!/usr/bin/python3
"""A calibration folder at some of the frequencies of one or more calibrations of one scene:
what `ratchet calibrate` writes for `calibration/frequencies` = those from the runs' caches,
without the caches.

Each frequency's runs and fit are its own (the runs' cache keys hold the frequency, the fit
pools nothing across N), and DEM runs are bit-reproducible on one machine, so the rows of
closures.csv, calibration.csv and runs.csv at a frequency do not depend on which other
frequencies were calibrated. (Check, 2026-12-17: `ratchet calibrate
cases/default/calibration-alpha45/parameters.prm --set calibration/frequencies=100,120` on
that calibration's cache gives its rows at 100 and 120 rpm byte for byte.) So a table can be
thinned (one source) or extended by a calibration at further frequencies (more sources, whose
parameters.prm must agree but for calibration/frequencies and the cache directory; each
frequency is taken from the first source that has it). The run cost in summary.json is the
sum of the kept runs' recorded costs. calibration.h5 is not written, and parameters.prm
is the first source's, with its cache directory: a `ratchet calibrate` rerun of a merged
folder finds that source's runs only.

    cases/default/subset_calibration.py SOURCE_FOLDER OUTPUT_FOLDER 80,90,100,110,120,130 [MORE_SOURCES ...]
"""
import csv
import json
import os
import re
import sys

FREQUENCIES = re.compile(r"(?m)^(\s*set frequencies\s*=[ \t]*)[^#\n]*?([ \t]*(#.*)?)$")
CACHE = re.compile(r"(?m)^(\s*set cache directory\s*=[ \t]*)[^#\n]*?([ \t]*(#.*)?)$")


def rows(path):
    """The '#' comment lines, the header line and the data lines of a CSV (blank lines dropped)."""
    comments, header, data = [], None, []
    for line in open(path).read().splitlines(True):
        if not line.strip():
            continue
        if line.startswith("#"):
            comments.append(line)
        elif header is None:
            header = line
        else:
            data.append(line)
    if header is None:
        sys.exit(path + " has no header line")
    return comments, header, data


def frequency_of(line):
    return float(line.split(",")[0])


def write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def calibration_section_setting(prm, pattern, source, name):
    start = prm.find("subsection calibration")
    match = pattern.search(prm, start) if start >= 0 else None
    if not match:
        sys.exit("calibration/" + name + " not found in " + source + "/parameters.prm")
    return match


def scene_of(prm, source):
    """The subsection and set lines of a parameters.prm (values without their comments), with
    calibration/frequencies and its cache directory blanked: what two sources of one table must
    share (the documentation comments may differ between versions)."""
    for pattern, name in ((FREQUENCIES, "frequencies"), (CACHE, "cache directory")):
        m = calibration_section_setting(prm, pattern, source, name)
        prm = prm[: m.start()] + m.group(1) + prm[m.end():]
    lines = (l.split("#")[0].strip() for l in prm.splitlines())
    return [re.sub(r"\s+", " ", l) for l in lines if l]


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    sources, target = [sys.argv[1]] + sys.argv[4:], sys.argv[2]
    try:
        keep = sorted({float(x) for x in sys.argv[3].split(",")})
    except ValueError:
        sys.exit(f"frequencies '{sys.argv[3]}': not a comma-separated list of numbers [rpm]")
    if any(os.path.abspath(s) == os.path.abspath(target) for s in sources):
        sys.exit("the output folder must not be a source")
    summaries = [json.load(open(os.path.join(s, "summary.json"))) for s in sources]
    # Each kept frequency from the first source that has it.
    origin = {}
    for n in keep:
        having = [i for i, s in enumerate(summaries) if n in s["frequencies"]]
        if not having:
            sys.exit(f"frequency {n:g} is in none of {', '.join(sources)}")
        origin[n] = having[0]
    prms = [open(os.path.join(s, "parameters.prm")).read() for s in sources]
    for s, prm in zip(sources[1:], prms[1:]):
        if scene_of(prm, s) != scene_of(prms[0], sources[0]):
            sys.exit(f"{s}/parameters.prm differs from {sources[0]}/parameters.prm in more than "
                     "calibration/frequencies and its cache directory: not one scene's table")
    # Everything is made before anything is written: a failure leaves no half folder.
    prm = prms[0]
    m = calibration_section_setting(prm, FREQUENCIES, sources[0], "frequencies")
    listed = ",".join("%g" % n for n in keep)
    prm = prm[: m.start()] + m.group(1) + listed + m.group(2) + prm[m.end():]
    files, kept_runs = {}, []
    for name in ("closures.csv", "calibration.csv", "runs.csv"):
        parts = [rows(os.path.join(s, name)) for s in sources]
        for s, part in zip(sources[1:], parts[1:]):
            if part[1] != parts[0][1]:
                sys.exit(f"{s}/{name} has other columns than {sources[0]}/{name}")
        data = sorted((line for i, part in enumerate(parts) for line in part[2]
                       if origin.get(frequency_of(line)) == i), key=frequency_of)
        files[name] = "".join(parts[0][0]) + parts[0][1] + "".join(data)
        if name == "runs.csv":
            kept_runs = list(csv.DictReader([parts[0][1]] + data))
    cost = sum(float(r["cost"]) for r in kept_runs)
    summary = dict(summaries[0])
    summary["frequencies"] = keep
    summary["per_frequency"] = [p for n in keep for p in summaries[origin[n]]["per_frequency"]
                                if p["frequency"] == n]
    summary["converged"] = sum(1 for p in summary["per_frequency"] if p["converged"])
    def warned_at(w):
        at = re.search(r" at ([0-9.]+) rpm", w)
        return float(at.group(1)) if at else float("inf")

    # Warnings that name a frequency ("... at 125 rpm ...") only from the source it is kept from.
    def kept_warning(w, i):
        at = warned_at(w)
        return origin.get(at) == i if at != float("inf") else True
    warnings = []
    for i, s in enumerate(summaries):
        warnings += [w for w in s.get("warnings", []) if kept_warning(w, i) and w not in warnings]
    # In frequency order, as calibrate lists them; the others after.
    summary["warnings"] = sorted(warnings, key=warned_at)
    # Fluidised from: the lowest kept frequency at or above the threshold of the source it is
    # kept from.
    fluidised = {}
    for i, s in enumerate(summaries):
        for layer, n in s.get("fluidised_from_rpm", {}).items():
            fluidised.setdefault(layer, None)
            if isinstance(n, (int, float)):
                above = [k for k in keep if origin[k] == i and k >= n]
                if above and (fluidised[layer] is None or above[0] < fluidised[layer]):
                    fluidised[layer] = above[0]
    if fluidised:
        summary["fluidised_from_rpm"] = fluidised
    summary["runs"] = {"total": len(kept_runs)}
    summary["wall_seconds"] = {"run_cost": cost}
    summary["files"] = ["closures.csv", "calibration.csv", "runs.csv"]
    summary["subset_of"] = {"folder": sources[0] if len(sources) == 1 else sources,
                            "command": " ".join(sys.argv)}
    files["summary.json"] = json.dumps(summary, indent=2) + "\n"
    files["parameters.prm"] = prm
    os.makedirs(target, exist_ok=True)
    for name, text in files.items():
        write_atomically(os.path.join(target, name), text)
    print(f"{target}: {len(keep)} frequencies, {len(kept_runs)} runs, {cost:.0f} s of run cost")


if __name__ == "__main__":
    main()
