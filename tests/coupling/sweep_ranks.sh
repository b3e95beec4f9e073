#!/bin/sh
# One rank and two MPI ranks give the same design sweep (issue 12): the shipped calibration of
# the default scene over two section counts and three frequencies, compared byte for byte.
# Usage: sweep_ranks.sh RATCHET SOURCE_DIR WORKDIR
set -eu
ratchet=$1
source=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
set -- --quiet --force --closures "$source/cases/default/calibration/closures.csv" \
  --set "design sweep/sections=1, 2, 3" --set "sweep/frequencies=100, 115, 130"
"$ratchet" sweep "$@" --output-dir one >one.log 2>&1 || { cat one.log; exit 1; }
mpirun --allow-run-as-root --oversubscribe -np 2 "$ratchet" sweep "$@" --output-dir two \
  >two.log 2>&1 || { cat two.log; exit 1; }
grep -q '"ranks": 2' two/summary.json || { echo "two/summary.json does not say 2 ranks"; exit 1; }
cmp one/sweep.csv two/sweep.csv || { echo "1 and 2 ranks differ in sweep.csv"; exit 1; }
cmp one/designs.csv two/designs.csv || { echo "1 and 2 ranks differ in designs.csv"; exit 1; }
echo "1 and 2 ranks: the same sweep.csv and designs.csv"
