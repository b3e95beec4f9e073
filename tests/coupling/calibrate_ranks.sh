#!/bin/sh
# One rank and two MPI ranks give the same closure table (issue 12): the same tiny calibration
# with separate caches, byte for byte. Usage: calibrate_ranks.sh RATCHET WORKDIR
set -eu
ratchet=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
set -- --quiet --force \
  --set "grains/small count=120" --set "grains/big count=44" --set "channel/sections=1" \
  --set "integration/threads=1" --set "initial state/settle max time=10" \
  --set "calibration/frequencies=100, 110" --set "calibration/body forces=0.1" \
  --set "calibration/normal stiffness=1e4" --set "calibration/steps per collision=20" \
  --set "calibration/transient cycles=0.25" --set "calibration/window cycles=1" \
  --set "calibration/max window cycles=1" --set "calibration/block cycles=0.5"
"$ratchet" calibrate "$@" --output-dir one --set "calibration/cache directory=cache-one" \
  >one.log 2>&1 || { cat one.log; exit 1; }
# Root in a container needs --allow-run-as-root; two slots may exceed what Open MPI detects.
mpirun --allow-run-as-root --oversubscribe -np 2 \
  "$ratchet" calibrate "$@" --output-dir two --set "calibration/cache directory=cache-two" \
  >two.log 2>&1 || { cat two.log; exit 1; }
grep -q '"ranks": 2' two/summary.json || { echo "two/summary.json does not say 2 ranks"; exit 1; }
cmp one/closures.csv two/closures.csv || { echo "1 and 2 ranks differ"; diff one/calibration.csv two/calibration.csv; exit 1; }
echo "1 and 2 ranks: the same closures.csv"
