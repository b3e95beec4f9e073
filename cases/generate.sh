#!/usr/bin/env bash
# Regenerate the shipped case files: the documented parameter file of `ratchet dem` with each
# case's values applied, so every case lists every parameter with its unit, default and range.
# Usage: cases/generate.sh [path/to/ratchet]
set -euo pipefail
cd "$(dirname "$0")"
ratchet="${1:-../build/ratchet}"
gen() { # gen FILE --set ... : write FILE from the defaults plus the overrides
  local out="$1"; shift
  mkdir -p "$(dirname "$out")"
  # Skin 0.3, not the default 0.15: the shipped calibration, verification and benchmark runs
  # were made with it, and it is part of every run's cache key (a rerun finds those runs).
  "$ratchet" parameters --set "integration/skin=0.3" "$@" > "$out.tmp" && mv "$out.tmp" "$out"
}
gen default/default.prm --set "output/directory=run-default"
# The default scene's taper variants, as the paper varies alpha (appendix A): section length,
# lower width and fill per unit area fixed, grains scaled with the section area (l_w + u_w).
gen default/alpha45.prm --set "channel/taper angle=45" --set "grains/small count=686" \
    --set "grains/big count=250" --set "output/directory=run-default-alpha45"
gen default/alpha75.prm --set "channel/taper angle=75" --set "grains/small count=364" \
    --set "grains/big count=132" --set "output/directory=run-default-alpha75"

# The paper's channels (appendix A): l_w = 14, L_s = 25.115, 5 sections, [u_w, n_s, n_b].
paper=(--set "channel/section length=25.115" --set "channel/lower width=14"
       --set "channel/sections=5" --set "run/cycles=2150"
       --set "diagnostics/pressure=true" --set "diagnostics/layerwise=true"
       --set "diagnostics/average from cycle=2100" --set "diagnostics/samples per cycle=4"
       --set "run/snapshot interval=50" --set "run/checkpoint interval=5")
gen paper/alpha45.prm "${paper[@]}" --set "channel/taper angle=45" \
    --set "grains/small count=6865" --set "grains/big count=2505" --set "output/directory=run-alpha45"
gen paper/alpha60.prm "${paper[@]}" --set "channel/taper angle=60" \
    --set "grains/small count=5000" --set "grains/big count=1825" --set "output/directory=run-alpha60"
gen paper/alpha75.prm "${paper[@]}" --set "channel/taper angle=75" \
    --set "grains/small count=3640" --set "grains/big count=1330" --set "output/directory=run-alpha75"
# Section 4: the 45-degree channel with nine sections (grains scaled with the length).
gen paper/alpha45_nine_sections.prm "${paper[@]}" --set "channel/taper angle=45" \
    --set "channel/sections=9" --set "grains/small count=12357" --set "grains/big count=4509" \
    --set "output/directory=run-alpha45-nine"
# A staggered 60-degree channel, l_o = L_s/2 (experiments of section 3.3).
gen paper/alpha60_staggered.prm "${paper[@]}" --set "channel/taper angle=60" \
    --set "channel/layout=staggered" --set "channel/offset=12.5575" \
    --set "grains/small count=5000" --set "grains/big count=1825" \
    --set "output/directory=run-alpha60-staggered"
# The single 75-degree trapezium (grains scaled to one section).
gen paper/alpha75_single.prm "${paper[@]}" --set "channel/taper angle=75" \
    --set "channel/sections=1" --set "grains/small count=728" --set "grains/big count=266" \
    --set "output/directory=run-alpha75-single"
# The benchmark scene of issue 2: the 60-degree case, a few cycles at 105 rpm.
gen benchmark/alpha60_105rpm.prm "${paper[@]}" --set "channel/taper angle=60" \
    --set "grains/small count=5000" --set "grains/big count=1825" --set "run/cycles=0.05" \
    --set "diagnostics/pressure=false" --set "diagnostics/layerwise=false" \
    --set "diagnostics/average from cycle=0" --set "run/checkpoint interval=0" \
    --set "run/snapshot interval=0" --set "output/directory=run-benchmark"
echo "cases regenerated"
