#!/usr/bin/env python3
"""The full stress grid of the continuum model, one factor at a time around the paper's
60-degree channel with constant illustrative closures, plus hard combinations. Each case must
finish with its invariants intact (volume error <= 1e-12, min h >= -1e-14, energy rise <=
rtol |E|, finite numbers). A case listed in EXPECTED_TO_STOP must instead stop with a clear
message (exit code 1 and one 'ratchet:' line); any other stop is a failure, so a case that
finishes today cannot quietly start to stop. Prints a Markdown table.

Usage: continuum_stress.py [path/to/ratchet] > table.md
"""
import json
import os
import subprocess
import sys
import tempfile
import time

ratchet = sys.argv[1] if len(sys.argv) > 1 else "build/ratchet"
# The paper's 60-degree channel: L_t = 125.575, H0 = (V_s + V_b) / area = 1.464, so
# K g H0 / L_t = 0.01166.
paper = ["grains/small count=5000", "grains/big count=1825", "channel/sections=5",
         "channel/section length=25.115", "channel/lower width=14",
         "model/geometry=homogenised"]  # the numerics on the constant width; one case resolves it
EXPECTED_TO_STOP = set()  # names of cases that must stop with a clear message
push_scale = 0.01166

def push(b):  # f_b = 2 f_s, f_s = B K g H0 / L_t
    return [f"closures/wall force small={b * push_scale:.6g}",
            f"closures/wall force big={2 * b * push_scale:.6g}"]

cases = [("default", [])]
cases += [(f"push B = {b}", push(b)) for b in (0, 1, 10, 100)]
cases += [(f"diffusion D = {d:g}", [f"closures/diffusion big={d}", f"closures/diffusion small={d}"])
          for d in (0, 1e-2, 1, 1e2, 1e4)]
cases += [(f"r = {r}", [f"closures/pressure factor={r}"]) for r in (0, 0.5, 0.9, 0.999)]
cases += [(f"initial {s}", [f"model/initial layers={s}"]) for s in ("left half", "jump")]
cases += [("no big grains", ["grains/big count=0"]), ("no small grains", ["grains/small count=0"])]
cases += [(f"{5 * n} cells", [f"model/cells per section={n}"]) for n in (2, 400, 2000)]
# Loose tolerances on a fine mesh (docs/continuum.md: stage derivatives), and atol = rtol.
cases += [("2000 cells, rtol 1e-3", ["model/cells per section=400", "time/relative tolerance=1e-3",
                                     "time/absolute tolerance=1e-6", "time/steady tolerance=1e-2"]),
          ("2000 cells, rtol = atol = 1e-3", ["model/cells per section=400",
                                              "time/relative tolerance=1e-3",
                                              "time/absolute tolerance=1e-3",
                                              "time/steady tolerance=1e-2"])]
cases += [("end time 1e9", ["time/end time=1e9", "time/output interval=1e6", "time/steady tolerance=0"])]
cases += [("B = 100, left half, D = 0", push(100) + ["model/initial layers=left half",
                                                     "closures/diffusion big=0", "closures/diffusion small=0"]),
          ("r = 0.999, D = 0, jump", ["closures/pressure factor=0.999", "model/initial layers=jump",
                                      "closures/diffusion big=0", "closures/diffusion small=0"]),
          ("B = 100, D = 1e4", push(100) + ["closures/diffusion big=1e4", "closures/diffusion small=1e4"]),
          ("width resolved, B = 10", push(10) + ["model/geometry=width resolved"])]

print("| case | outcome | sigma_s | steps | wall s | max volume error | min h | energy rise / (rtol E) |")
print("|---|---|---|---|---|---|---|---|")
failures = 0
for name, sets in cases:
    out = tempfile.mkdtemp(prefix="stress_")
    os.rmdir(out)
    args = [ratchet, "continuum", "--quiet", "--output-dir", out, "--set", "output/fields=false"]
    for s in paper + sets:
        args += ["--set", s]
    t0 = time.time()
    p = subprocess.run(args, capture_output=True, text=True, timeout=1800)
    wall = time.time() - t0
    if p.returncode not in (0, 3):  # 3: finished, but an invariant broke (summary.json says which)
        msg = [l for l in p.stderr.splitlines() if l.startswith("ratchet:")]
        clear = p.returncode in (1, 2) and len(msg) == 1
        expected = clear and name in EXPECTED_TO_STOP
        failures += not expected
        verdict = "stopped: " if expected else ("STOPPED: " if clear else "UNCLEAR FAILURE: ")
        print(f"| {name} | {verdict}{(msg or [p.stderr.strip()])[-1]} | | | {wall:.2f} | | | |")
        continue
    s = json.load(open(os.path.join(out, "summary.json")))
    inv = s["invariants"]
    vol = max(inv["max_volume_error_big"], inv["max_volume_error_small"])
    # The integrated energy may rise by what the time error allows: rtol |E| (see the tests).
    rise = inv["max_energy_rise"] / (inv["relative_tolerance"] * max(abs(inv["final_energy"]), 1e-300))
    ok = inv["all_hold"] and name not in EXPECTED_TO_STOP  # continuum::invariant_violations
    failures += not ok
    print(f"| {name} | {'ok' if ok else 'INVARIANT BROKEN'}{'' if s['steady'] else ' (not steady)'} | "
          f"{s['segregation_index']:.4f} | {s['steps']} | {wall:.2f} | {vol:.1e} | "
          f"{inv['min_thickness']:.1e} | {rise:.1e} |")
    sys.stdout.flush()
print(f"\n{len(cases)} cases, {failures} failures")
sys.exit(1 if failures else 0)
