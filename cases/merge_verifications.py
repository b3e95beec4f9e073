#!/usr/bin/python3
"""One DEM reference from the verification folders of one scene at other frequencies: their DEM
sides side by side, for `verification/dem reference` (a `ratchet verify` of a table spanning
them all then compares at every frequency, in seconds, and its folder is a reference in turn).

The folders must share the DEM settings in their summary.json "verification" (seeds, cycles,
k_n, dt, averaging, kernel, pressure); each frequency's rows of verification.csv,
verification_runs.csv, history.csv and profiles.csv are taken from the first folder that has
it. The model's columns are those of each folder's own model, so the merged folder is a DEM
side to read back, not a verification to read. verify checks each run's cache key against the
scene as it reads the reference.

    cases/merge_verifications.py OUTPUT_FOLDER VERIFICATION_FOLDER [VERIFICATION_FOLDER ...]
"""
import json
import os
import sys

SETTINGS = ("seeds", "cycles", "normal_stiffness", "steps_per_collision", "averaging_cycles",
            "profile_kernel_width", "pressure_averaging_cycles", "pressure")
TABLES = ("verification.csv", "verification_runs.csv", "history.csv", "profiles.csv")


def lines(path):
    """The header and the data lines of a CSV (blank lines dropped)."""
    body = [l for l in open(path).read().splitlines(True) if l.strip()]
    if not body:
        sys.exit(path + " is empty")
    return body[0], body[1:]


def frequency(line):
    return float(line.split(",")[0])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    target, sources = sys.argv[1], sys.argv[2:]
    if any(os.path.abspath(s) == os.path.abspath(target) for s in sources):
        sys.exit("the output folder must not be a source")
    summaries = []
    for s in sources:
        j = json.load(open(os.path.join(s, "summary.json")))
        if j.get("status") != "completed" or "verification" not in j:
            sys.exit(f"{s}: not the folder of a completed 'ratchet verify'")
        summaries.append(j)
    first = summaries[0]["verification"]
    for s, j in zip(sources[1:], summaries[1:]):
        differ = [k for k in SETTINGS if j["verification"].get(k) != first.get(k)]
        if differ:
            sys.exit(f"{s}: its DEM differs from {sources[0]}'s in {', '.join(differ)}")
    # Each frequency from the first source that has it.
    origin = {}
    for i, s in enumerate(sources):
        for line in lines(os.path.join(s, "verification.csv"))[1]:
            origin.setdefault(frequency(line), i)
    files = {}
    for name in TABLES:
        parts = [lines(os.path.join(s, name)) for s in sources]
        for s, (header, _) in zip(sources[1:], parts[1:]):
            if header != parts[0][0]:
                sys.exit(f"{s}/{name} has other columns than {sources[0]}/{name}")
        data = sorted((l for i, (_, body) in enumerate(parts) for l in body
                       if origin[frequency(l)] == i), key=frequency)
        files[name] = parts[0][0] + "".join(data)
    summary = dict(summaries[0])
    summary["verification"] = dict(first)
    summary["verification"]["frequencies"] = len(origin)
    summary["verification"]["dem_seconds"] = sum(
        j["verification"].get("dem_seconds", 0) for j in summaries)
    summary["merged_from"] = {"folders": sources, "command": " ".join(sys.argv)}
    files["summary.json"] = json.dumps(summary, indent=2) + "\n"
    files["parameters.prm"] = open(os.path.join(sources[0], "parameters.prm")).read()
    os.makedirs(target, exist_ok=True)
    for name, text in files.items():
        with open(os.path.join(target, name + ".tmp"), "w") as f:
            f.write(text)
        os.replace(os.path.join(target, name + ".tmp"), os.path.join(target, name))
    print(f"{target}: {len(origin)} frequencies from {len(sources)} verification(s)")


if __name__ == "__main__":
    main()
