#!/usr/bin/python3
"""A calibration folder whose remixing D_l is each layer's at stall (zero drift) instead of
its unforced run's: a diagnosis of the model's remixing, not a calibration.

In the closed channel the layers stall as the plateau forms (no net flux), while the
calibration's D_l is the drift-corrected mean-square displacement of the unforced cell, whose
layers drift at m_l f_l. The scene cell's runs forced on one layer (the other's force zero)
give D_l against that layer's drift u_l; a quadratic in u_l fitted by weighted least squares
(weights 1 / error^2) gives D_l at u_l = 0 and its standard error. The folder is the source's
with the diffusion columns of closures.csv and calibration.csv (values and errors) replaced; the rest
(parameters.prm, summary.json, runs.csv) is copied, so `ratchet verify` checks it as the same
scene.

    cases/default/stall_remixing.py SOURCE_FOLDER OUTPUT_FOLDER
"""
import csv
import json
import os
import shutil
import sys

import numpy as np


def data_rows(path):
    return list(csv.DictReader(l for l in open(path) if l.strip() and not l.startswith("#")))


def stall_diffusion(runs, rpm, layer):
    other = "force_small" if layer == "big" else "force_big"
    rows = [r for r in runs if float(r["frequency"]) == rpm and float(r["big_fill"]) == 1
            and float(r[other]) == 0]
    if len(rows) < 4:
        sys.exit(f"{rpm:g} rpm: {len(rows)} scene-cell runs forced on the {layer} layer, need 4")
    u = np.array([float(r["drift_" + layer]) for r in rows])
    d = np.array([float(r["diffusion_" + layer]) for r in rows])
    w = 1 / np.array([float(r["diffusion_" + layer + "_error"]) for r in rows]) ** 2
    a = np.vstack([np.ones_like(u), u, u * u]).T
    normal = (a * w[:, None]).T @ a
    if not (np.all(np.isfinite(w)) and np.all(np.isfinite(d)) and np.all(np.isfinite(u))):
        sys.exit(f"{rpm:g} rpm, {layer} layer: a run's drift, D or D error is not a finite "
                 "positive number")
    try:
        coefficients = np.linalg.solve(normal, (a * w[:, None]).T @ d)
        error = np.sqrt(np.linalg.inv(normal)[0, 0])
    except np.linalg.LinAlgError:
        sys.exit(f"{rpm:g} rpm, {layer} layer: the drifts do not determine a quadratic")
    if not coefficients[0] > 0:
        sys.exit(f"{rpm:g} rpm, {layer} layer: D at stall = {coefficients[0]:.3g}, not positive")
    return coefficients[0], error


def replaced(path, columns):
    """The CSV's lines with columns[name](frequency) in place of the named cells."""
    out, header = [], None
    for line in open(path).read().splitlines(True):
        if not line.strip() or line.startswith("#"):
            out.append(line)
            continue
        cells = line.rstrip("\n").split(",")
        if header is None:
            header = cells
            missing = [name for name in columns if name not in header]
            if missing:
                sys.exit(f"{path} has no column {', '.join(missing)}")
        else:
            for name, value in columns.items():
                cells[header.index(name)] = "%.10g" % value(float(cells[0]))
        out.append(",".join(cells) + "\n")
    return "".join(out)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    source, target = sys.argv[1:]
    if os.path.abspath(source) == os.path.abspath(target):
        sys.exit("the output folder must not be the source")
    runs = data_rows(os.path.join(source, "runs.csv"))
    rpms = sorted({float(r["frequency"]) for r in data_rows(os.path.join(source, "closures.csv"))})
    stall = {(n, l): stall_diffusion(runs, n, l) for n in rpms for l in ("big", "small")}
    files = {
        "closures.csv": replaced(os.path.join(source, "closures.csv"), {
            "diffusion_big": lambda n: stall[n, "big"][0],
            "diffusion_small": lambda n: stall[n, "small"][0]}),
        "calibration.csv": replaced(os.path.join(source, "calibration.csv"), {
            "diffusion_big": lambda n: stall[n, "big"][0],
            "diffusion_small": lambda n: stall[n, "small"][0],
            "diffusion_big_error": lambda n: stall[n, "big"][1],
            "diffusion_small_error": lambda n: stall[n, "small"][1]}),
    }
    summary = json.load(open(os.path.join(source, "summary.json")))
    summary["stall_diffusion"] = {
        "from": source, "command": " ".join(sys.argv),
        "note": "diffusion_big and diffusion_small are each layer's D at zero drift "
                "(a diagnosis, not a calibration)"}
    files["summary.json"] = json.dumps(summary, indent=2) + "\n"
    os.makedirs(target, exist_ok=True)
    for name in ("parameters.prm", "runs.csv"):
        shutil.copyfile(os.path.join(source, name), os.path.join(target, name + ".tmp"))
        os.replace(os.path.join(target, name + ".tmp"), os.path.join(target, name))
    for name, text in files.items():
        with open(os.path.join(target, name + ".tmp"), "w") as f:
            f.write(text)
        os.replace(os.path.join(target, name + ".tmp"), os.path.join(target, name))
    print("N [rpm]   D_b unforced  at stall          D_s unforced  at stall")
    unforced = {float(r["frequency"]): r for r in data_rows(os.path.join(source, "closures.csv"))}
    for n in rpms:
        print("%6g    %.4f       %.4f +- %.4f   %.4f       %.4f +- %.4f" % (
            n, float(unforced[n]["diffusion_big"]), *stall[n, "big"],
            float(unforced[n]["diffusion_small"]), *stall[n, "small"]))


if __name__ == "__main__":
    main()
