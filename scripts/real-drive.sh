#!/usr/bin/env bash
# The Kingston drive's figures (fixtures/drives/kingston-2008, docs/navigation.md "A real drive"):
# import, alignment and pure INS, GPS/INS/odometer navigation, the odometer's calibration, dead
# reckoning with it, GPS outages of 60 s and 120 s at ten points of the drive, and our GPS-free
# navigation from 600 s on beside the independent INS_mech.py's (third_party/), all against the
# SPAN reference; prints the tables and writes OUT/summary.json and OUT/kingston.png (the track
# and the errors). Needs a release build (scripts/main.sh makes one; LDVRIG=path names another).
# About ten seconds.
# Usage: scripts/real-drive.sh [OUT]   (default out/real-drive)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/real-drive}"
ldvrig="${LDVRIG:-./build/release/rig/ldvrig}"
fixture=fixtures/drives/kingston-2008
mkdir -p "$out"
run() { "$ldvrig" -q "$@" > "$out/last.log" 2>&1 || { cat "$out/last.log"; exit 1; }; }
# The car's OBD-II speed comes in steps of 1 km/h once a second, late by a fraction of a second
# (0.1 m/s of noise, 0.1 m/s/sqrt(Hz) of what the model misses), and downtown the GPS-only fixes
# err beyond their own sigmas at times (a gate at 6 sigma, not 3.7).
odometer_model=(--odometer-noise-mps 0.1 --odometer-model-mps-rthz 0.1 --gate-sigma 6)

run import matlab "$fixture/mapping.toml" --imu-spec "$fixture/imu.json" --out "$out/drive"
run ins "$out/drive" --out "$out/ins.json"
run navigate "$out/drive" --velocity-sensor odometer "${odometer_model[@]}" --out "$out/nav.json"
# The odometer calibrated from the whole drive's GPS (the span the GPS-free runs are judged on:
# the favourable case, and said so in docs/navigation.md).
run calibrate "$out/drive" --velocity-sensor odometer "${odometer_model[@]}" --out "$out/odo.json"
run dr "$out/drive" --calib "$out/odo.json" --out "$out/dr.json"
run dr "$out/drive" --calib "$out/odo.json" --imu-biases --out "$out/dr_imu_biases.json"
# Ten points, evenly through the driving (from 60 s after the alignment to 200 s before the end).
read -r first last static <<< "$(/usr/bin/python3 -c "
import json; j = json.load(open('$out/drive/drive.json'))
s = j['generator']['import']['imu_span_s']; print(s['from_t'], s['to_t'], j['static_s'])")"
points=$(/usr/bin/python3 -c "
a, b = $first + $static + 60, $last - 200
print(' '.join('%.0f' % (a + k * (b - a) / 9) for k in range(10)))")
for length in 60 120; do
  args=()
  for p in $points; do args+=(--outage "$p:$length"); done
  run navigate "$out/drive" --calib "$out/odo.json" "${odometer_model[@]}" "${args[@]}" --out "$out/outages_$length.json"
done
# GPS-free from 600 s after the first IMU sample (INS_mech.py's start) to the end: one outage.
gps_free_from=$(/usr/bin/python3 -c "print('%.0f' % ($first + 600))")
run navigate "$out/drive" --calib "$out/odo.json" "${odometer_model[@]}" --outage "$gps_free_from:$(/usr/bin/python3 -c "print('%.0f' % ($last - $first - 600 + 10))")" --out "$out/gps_free.json"
/usr/bin/python3 scripts/ins_mech_kingston.py --errors-csv "$out/ins_mech_errors.csv" > "$out/ins_mech.txt"
/usr/bin/python3 scripts/real_drive_figures.py "$out" "$gps_free_from"
