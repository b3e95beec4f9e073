#!/usr/bin/env bash
# Rewrite the stored regression references from the current build, with the reason.
# Usage: tests/regression/regenerate.sh "why the results change" [build-dir]
set -euo pipefail
cd "$(dirname "$0")/../.."
reason="${1:?usage: tests/regression/regenerate.sh \"why the results change\" [build-dir]}"
build="${2:-build}"
cmake --build "$build" --target regression_tests -j "$(nproc)"
RATCHET_REGENERATE_REFERENCES=1 "$build/tests/regression/regression_tests"
git diff --stat -- tests/regression
echo "references rewritten; commit them with the reason: git commit -m \"Regression references: $reason\" tests/regression"
