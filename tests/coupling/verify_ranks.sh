#!/bin/sh
# One rank and two MPI ranks give the same verification (issue 12): calibrate_ranks.sh's tiny
# calibration, then the same tiny verification with separate caches, compared byte for byte.
# Usage: verify_ranks.sh RATCHET WORKDIR
set -eu
ratchet=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# The calibration: that of calibrate_ranks.sh (its tiny scene, checked there too).
"$(dirname "$0")/calibrate_ranks.sh" "$ratchet" "$work/calibrate" >calibration.log 2>&1 ||
  { cat calibration.log; exit 1; }
set -- --quiet --force \
  --set "grains/small count=120" --set "grains/big count=44" --set "channel/sections=1" \
  --closures calibrate/one/closures.csv --set "prediction/resamples=0" \
  --set "prediction/observation cycles=1" --set "verification/averaging cycles=0.5"
"$ratchet" verify "$@" --output-dir one --set "verification/cache directory=cache-one" \
  >one.log 2>&1 || { cat one.log; exit 1; }
mpirun --allow-run-as-root --oversubscribe -np 2 \
  "$ratchet" verify "$@" --output-dir two --set "verification/cache directory=cache-two" \
  >two.log 2>&1 || { cat two.log; exit 1; }
grep -q '"ranks": 2' two/summary.json || { echo "two/summary.json does not say 2 ranks"; exit 1; }
cmp one/verification.csv two/verification.csv || { echo "1 and 2 ranks differ"; exit 1; }
cmp one/history.csv two/history.csv || { echo "1 and 2 ranks differ in history.csv"; exit 1; }
echo "1 and 2 ranks: the same verification.csv and history.csv"
