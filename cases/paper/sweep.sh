#!/usr/bin/env bash
# The paper's frequency sweep: N = 95 ... 130 rpm in steps of 5 for one case.
# Usage: cases/paper/sweep.sh cases/paper/alpha60.prm [extra ratchet options]
# Each N runs into run-<case>-<N>rpm/; collect the results from the summary.json files.
set -euo pipefail
case_file="$1"; shift
name="$(basename "$case_file" .prm)"
ratchet="${RATCHET:-build/ratchet}"
for N in 95 100 105 110 115 120 125 130; do
  "$ratchet" dem "$case_file" --set "shaking/frequency=$N" --output-dir "run-$name-${N}rpm" "$@"
done
