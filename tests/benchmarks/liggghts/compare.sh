#!/usr/bin/env bash
# Ratchet against LIGGGHTS 3.8 on the same scene, same cores, same run (the machine is noisy):
# the settled 60-degree bed (6825 grains), k_n = 1e6, dt = t_c/50, 105 rpm, STEPS steps.
# Usage (from a build directory with the benchmark built): compare.sh [steps]
# Installs the Debian packages liggghts and openmpi-bin (two ranks) if they are missing.
set -euo pipefail
missing=()
for p in liggghts openmpi-bin; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "compare.sh: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
steps="${1:-20000}"
here="$(cd "$(dirname "$0")" && pwd)"
bench="${BENCH:-$PWD/tests/dem_benchmark}"
work="${WORK:-$PWD/liggghts-compare}"
mkdir -p "$work" && cd "$work"
"$bench" throughput "$steps" | tee ratchet.txt     # also writes bench_settled_60.csv
python3 "$here/make_scene.py" bench_settled_60.csv lig "$steps" > /dev/null
cd lig
liggghts -in in.bench > log.1 2>&1
mpirun --allow-run-as-root --oversubscribe -np 2 liggghts -in in.bench > log.2 2>&1
cd ..
python3 - "$steps" <<'PY'
import re, sys
steps = int(sys.argv[1])
def loop(path):
    t = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", open(path).read())
    sec, procs, n, atoms = t[-1]
    return float(atoms) * int(n) / float(sec)
lig = {1: loop("lig/log.1"), 2: loop("lig/log.2")}
rat = {}
for line in open("ratchet.txt"):
    m = re.match(r"threads (\d): .* ([0-9.e+]+) particle-steps/s", line)
    if m: rat[int(m.group(1))] = float(m.group(2))
for p in (1, 2):
    print(f"{p} core(s): LIGGGHTS {lig[p]:.3g} particle-steps/s (baseline), Ratchet {rat[p]:.3g}, ratio {rat[p] / lig[p]:.2f}")
PY
