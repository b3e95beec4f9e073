#!/usr/bin/env python3
"""Plot the continuum run-time/error table (continuum_benchmark's CSV): sigma_s error and
profile error against wall time, one line per mesh, one marker per tolerance; and wall time
against cells, one line per tolerance, with a slope-1 guide (linear cost).
Usage: plot_continuum_benchmark.py continuum_benchmark.csv [out.png]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
out = sys.argv[2] if len(sys.argv) > 2 else "continuum_benchmark.png"
fig, axes = plt.subplots(1, 3, figsize=(16, 4.5))
for ax, key, label in ((axes[0], "sigma_error", "|sigma_s - reference|"),
                       (axes[1], "profile_error", "relative L1 error of h_b, h_s")):
    for cells in sorted({int(r["cells"]) for r in rows}):
        sel = [r for r in rows if int(r["cells"]) == cells]
        ax.loglog([float(r["wall_seconds"]) for r in sel],
                  [max(float(r[key]), 1e-12) for r in sel], "o-", label=f"{cells} cells")
    ax.set_xlabel("wall time to steady state [s]")
    ax.set_ylabel(label)
    ax.grid(True, which="both", alpha=0.3)
ax = axes[2]
for rtol in sorted({float(r["rtol"]) for r in rows}, reverse=True):
    sel = sorted((r for r in rows if float(r["rtol"]) == rtol), key=lambda r: int(r["cells"]))
    ax.loglog([int(r["cells"]) for r in sel], [float(r["wall_seconds"]) for r in sel], "o-",
              label=f"rtol {rtol:g}")
n = sorted({int(r["cells"]) for r in rows})
t0 = min(float(r["wall_seconds"]) for r in rows if int(r["cells"]) == n[0])
ax.loglog(n, [t0 * c / n[0] for c in n], "k--", lw=0.8, label="slope 1")
ax.set_xlabel("cells")
ax.set_ylabel("wall time to steady state [s]")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=7, ncol=2)
axes[0].axhline(1e-3, color="k", lw=0.8, ls="--")
axes[0].legend(fontsize=7, ncol=2)
fig.suptitle("Continuum model, 60-degree channel at 105 rpm: error against run time "
             "(markers: rtol 1e-3 at the top, tighter below); run time against cells")
fig.tight_layout()
fig.savefig(out, dpi=120)
print("wrote", out)
