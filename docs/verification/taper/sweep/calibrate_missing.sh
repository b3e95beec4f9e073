#!/bin/sh
# Calibrations that would cover the design points this sweep could not run (sweep.csv, covered = 0):
# the first table's calibration settings with each missing design's scene, at the
# frequencies it lacks. Each is an hour or more of DEM on two cores. Run from anywhere:
# the calibrations land beside this script.
set -e
ratchet=${RATCHET:-ratchet}
cd "$(dirname "$0")"

# alpha = 45 deg, l_o = 0, 2 sections, fill 1, s_r = 1.4
"$ratchet" calibrate "/work/main/cases/default/calibration/parameters.prm" --output-dir calibration-1 \
  --set "calibration/frequencies=80,85,90,95" \
  --set "channel/length unit=d_s" \
  --set "channel/layout=regular" \
  --set "channel/taper angle=45" \
  --set "channel/offset=0" \
  --set "channel/sections=2" \
  --set "channel/section length=12.5575" \
  --set "channel/lower width=7" \
  --set "channel/wall height=40" \
  --set "grains/size ratio=1.4" \
  --set "grains/density ratio=1" \
  --set "grains/small count=686" \
  --set "grains/big count=250" \
  --set "shaking/amplitude=14" \
  --set "shaking/small grain diameter=5" \
  --set "shaking/small axial body force=0" \
  --set "shaking/big axial body force=0"

# alpha = 52.5 deg, l_o = 0, 2 sections, fill 1, s_r = 1.4
"$ratchet" calibrate "/work/main/cases/default/calibration/parameters.prm" --output-dir calibration-2 \
  --set "calibration/frequencies=80,85,90,95" \
  --set "channel/length unit=d_s" \
  --set "channel/layout=regular" \
  --set "channel/taper angle=52.5" \
  --set "channel/offset=0" \
  --set "channel/sections=2" \
  --set "channel/section length=12.5575" \
  --set "channel/lower width=7" \
  --set "channel/wall height=40" \
  --set "grains/size ratio=1.4" \
  --set "grains/density ratio=1" \
  --set "grains/small count=584" \
  --set "grains/big count=212" \
  --set "shaking/amplitude=14" \
  --set "shaking/small grain diameter=5" \
  --set "shaking/small axial body force=0" \
  --set "shaking/big axial body force=0"

# alpha = 67.5 deg, l_o = 0, 2 sections, fill 1, s_r = 1.4
"$ratchet" calibrate "/work/main/cases/default/calibration/parameters.prm" --output-dir calibration-3 \
  --set "calibration/frequencies=80,85,90,95" \
  --set "channel/length unit=d_s" \
  --set "channel/layout=regular" \
  --set "channel/taper angle=67.5" \
  --set "channel/offset=0" \
  --set "channel/sections=2" \
  --set "channel/section length=12.5575" \
  --set "channel/lower width=7" \
  --set "channel/wall height=40" \
  --set "grains/size ratio=1.4" \
  --set "grains/density ratio=1" \
  --set "grains/small count=428" \
  --set "grains/big count=156" \
  --set "shaking/amplitude=14" \
  --set "shaking/small grain diameter=5" \
  --set "shaking/small axial body force=0" \
  --set "shaking/big axial body force=0"

# alpha = 75 deg, l_o = 0, 2 sections, fill 1, s_r = 1.4
"$ratchet" calibrate "/work/main/cases/default/calibration/parameters.prm" --output-dir calibration-4 \
  --set "calibration/frequencies=80,85,90,95" \
  --set "channel/length unit=d_s" \
  --set "channel/layout=regular" \
  --set "channel/taper angle=75" \
  --set "channel/offset=0" \
  --set "channel/sections=2" \
  --set "channel/section length=12.5575" \
  --set "channel/lower width=7" \
  --set "channel/wall height=40" \
  --set "grains/size ratio=1.4" \
  --set "grains/density ratio=1" \
  --set "grains/small count=364" \
  --set "grains/big count=132" \
  --set "shaking/amplitude=14" \
  --set "shaking/small grain diameter=5" \
  --set "shaking/small axial body force=0" \
  --set "shaking/big axial body force=0"

# Then the same sweep with --set "design sweep/closure tables=/tmp/regen/taper/sweep/calibration-1/closures.csv,/tmp/regen/taper/sweep/calibration-2/closures.csv,/tmp/regen/taper/sweep/calibration-3/closures.csv,/tmp/regen/taper/sweep/calibration-4/closures.csv"
