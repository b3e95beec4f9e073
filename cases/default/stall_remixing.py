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
import os
import shutil
import sys

import numpy as np


def data_rows(path):
    return list(csv.DictReader(l for l in open(path) if l.strip() and not l.startswith("#")))


def stall_diffusion(runs, rpm, layer):
    force, other = ("force_big", "force_small") if layer == "big" else ("force_small", "force_big")
    rows = [r for r in runs if float(r["frequency"]) == rpm and float(r["big_fill"]) == 1
            and float(r[other]) == 0]
    if len(rows) < 4:
        sys.exit(f"{rpm:g} rpm: {len(rows)} scene-cell runs forced on the {layer} layer, need 4")
    u = np.array([float(r["drift_" + layer]) for r in rows])
    d = np.array([float(r["diffusion_" + layer]) for r in rows])
    w = 1 / np.array([float(r["diffusion_" + layer + "_error"]) for r in rows]) ** 2
    a = np.vstack([np.ones_like(u), u, u * u]).T
    normal = (a * w[:, None]).T @ a
    coefficients = np.linalg.solve(normal, (a * w[:, None]).T @ d)
    return coefficients[0], np.sqrt(np.linalg.inv(normal)[0, 0])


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
    os.makedirs(target, exist_ok=True)
    for name in ("parameters.prm", "summary.json", "runs.csv"):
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
